#include "tools/pagc/view_assets.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tools/pagc/exit_codes.h"

namespace fs = std::filesystem;

namespace pagc::cli {
namespace {

std::string read_asset(const fs::path& path, const char* provided_by) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw CliError(kBadInput, "viewer file '" + path.string() + "' is missing (" + provided_by +
                                  "; docs/VIEWER.md; PAGC_VIEWER_DIR overrides the directory)");
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  if (!f && !f.eof()) throw CliError(kBadInput, "viewer file '" + path.string() + "' cannot be read");
  return ss.str();
}

}  // namespace

std::string viewer_dir() {
  if (const char* env = std::getenv("PAGC_VIEWER_DIR"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "share/pagc/viewer";
  return (exe.parent_path().parent_path() / "share" / "pagc" / "viewer").string();
}

ViewerAssets load_viewer_assets() {
  static const char* kOwn = "copied there by the build from tools/view/";
  static const char* kNpm = "three.js from npm: the build runs 'npm ci' when npm is installed; install npm and rebuild";
  ViewerAssets a;
  a.dir = viewer_dir();
  const fs::path dir = a.dir;
  a.page_template = read_asset(dir / "viewer.html.in", kOwn);
  // three.module.js imports './three.core.js'; OrbitControls and viewer.js import 'three'.
  a.modules = {{"three.core.js", "", false, read_asset(dir / "three" / "three.core.js", kNpm)},
               {"three.module.js", "three", false, read_asset(dir / "three" / "three.module.js", kNpm)},
               {"OrbitControls.js", "three/addons/controls/OrbitControls.js", false,
                read_asset(dir / "three" / "OrbitControls.js", kNpm)},
               {"viewer.js", "", true, read_asset(dir / "viewer.js", kOwn)}};
  return a;
}

}  // namespace pagc::cli
