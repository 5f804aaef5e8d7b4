// `pagc view OUT_DIR [--stem NAME] [-o FILE]`: one self-contained HTML page for one result of
// `pagc infer` (docs/VIEWER.md): panorama, depth preview and layout overlay, and the point cloud
// and room mesh in 3D (three.js, inlined; orbit and zoom). No server and no network: the page
// holds the data and the JavaScript. Default output: OUT_DIR/<stem>.view.html.
#include <cstdio>
#include <filesystem>

#include "base/atomic_file.h"
#include "tools/pagc/cli_common.h"
#include "tools/pagc/view_assets.h"
#include "tools/pagc/view_page.h"
#include "tools/pagc/view_scene.h"
#include "tools/pagc/view_stems.h"

namespace fs = std::filesystem;

namespace pagc::cli {
namespace {

struct ViewOptions {
  std::string dir;
  std::string stem;
  std::string output;
  std::int64_t max_points = 250000;
};

int run_view(const ViewOptions& o) {
  const std::string stem = choose_stem(o.dir, o.stem);
  // The assets first: a build without three.js fails before any work, naming the missing file.
  const ViewerAssets assets = load_viewer_assets();
  ViewSceneOptions so;
  so.max_points = o.max_points;
  const ViewScene scene = make_view_scene(o.dir, stem, so);
  const std::string page = make_view_page(assets, stem, scene.json);
  const std::string out = o.output.empty() ? (fs::path(o.dir) / (stem + ".view.html")).string() : o.output;
  const fs::path parent = fs::path(out).parent_path();
  if (!parent.empty()) prepare_output_dir(parent.string());
  write_output([&] { write_file_atomic(out, page); });
  const std::string room = scene.room_walls ? "room mesh with " + std::to_string(scene.room_walls) + " walls"
                                            : "no room mesh: " + scene.room_missing;
  std::printf("%s: %lld points (stride %d), %s, %.1f MB\n", out.c_str(), static_cast<long long>(scene.points),
              scene.stride, room.c_str(), page.size() / 1e6);
  return kOk;
}

}  // namespace

Command add_view_command(CLI::App& app) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* sub = app.add_subcommand("view", "a self-contained HTML page of one result: images, point cloud, room in 3D");
  sub->add_option("OUT_DIR", o->dir, "an output directory of 'pagc infer'")->required();
  sub->add_option("--stem", o->stem, "which result (<stem>.summary.json); default: the only one");
  sub->add_option("-o,--output", o->output, "the page to write (default: OUT_DIR/<stem>.view.html)");
  sub->add_option("--max-points", o->max_points, "subsample the depth to at most this many points")
      ->check(positive_number())
      ->capture_default_str();
  sub->footer(
      "The page needs no server: open it with any browser with WebGL. Reads <stem>.summary.json and\n"
      "<stem>.depth.npy, and when present the panorama, .preview.png, .layout.json and .layout.png.\n"
      "three.js comes from the viewer directory ($PAGC_VIEWER_DIR, else <pagc>/../share/pagc/viewer).\n\n" +
      std::string(exit_code_help()));
  return {sub, [o] { return run_view(*o); }};
}

}  // namespace pagc::cli
