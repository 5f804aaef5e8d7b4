#pragma once
// The files the `pagc view` page is made of, found at run time in the viewer directory:
// $PAGC_VIEWER_DIR when set, else <directory of the pagc binary>/../share/pagc/viewer, which is
// build/share/pagc/viewer for build/bin/pagc and <prefix>/share/pagc/viewer when installed
// (tools/view/CMakeLists.txt puts them there):
//   viewer.html.in, viewer.js                 the page template and the viewer (tools/view/)
//   three/three.core.js, three/three.module.js, three/OrbitControls.js
//                                             three.js, fetched from npm by the build
#include <string>
#include <vector>

namespace pagc::cli {

// One ES module to inline. `file` is the name relative imports use ('./three.core.js'); a
// non-empty `specifier` is its name in the page's import map ('three'); the entry is imported
// first. Modules are listed so that each one's imports come before it.
struct ViewerModule {
  std::string file;
  std::string specifier;
  bool entry = false;
  std::string source;
};

struct ViewerAssets {
  std::string dir;
  std::string page_template;
  std::vector<ViewerModule> modules;
};

std::string viewer_dir();

// CliError(kBadInput) naming the first missing or unreadable file, and what provides it.
ViewerAssets load_viewer_assets();

}  // namespace pagc::cli
