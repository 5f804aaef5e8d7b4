// pagc-synth: synthetic indoor panoramas with exact ground truth (docs/SYNTH.md).
//   pagc-synth --out DIR [--seed S] [--count N] [--height H] [--rgb-samples K] [--style plain|realistic]
//              [--camera none|phone] [--quiet]
// Sample i of a run has seed S + i and goes to DIR/<seed, 8 digits>/, so runs with disjoint seed
// ranges can share DIR. Exit codes: 0 ok, 2 bad command line, 3 a sample could not be made or
// written (the message names it).
#include <CLI/CLI.hpp>

#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <string>

#include "base/error.h"
#include "synth/sample_files.h"
#include "synth/synth_sample.h"

namespace {

std::string sample_dir(const std::string& out, uint64_t seed) {
  char name[32];
  std::snprintf(name, sizeof name, "%08" PRIu64, seed);
  return out + "/" + name;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pagc;
  CLI::App app{"pagc-synth: random synthetic indoor panoramas with depth, masks and layout ground truth"};
  std::string out;
  uint64_t seed = 0;
  int64_t count = 1;
  int height = 512;
  int rgb_samples = 2;
  std::string camera_mode = "phone";
  bool quiet = false;
  std::string style = "realistic";
  app.add_option("--out", out, "output directory (one subdirectory per sample)")->required();
  app.add_option("--seed", seed, "seed of the first sample; sample i uses seed + i");
  app.add_option("--count", count, "number of samples")->check(CLI::Range(int64_t(1), int64_t(1) << 40));
  app.add_option("--height", height, "panorama height H (width 2H)")->check(CLI::Range(4, 8192));
  app.add_option("--rgb-samples", rgb_samples, "colour rays per pixel and axis (1..8)")->check(CLI::Range(1, 8));
  app.add_option("--camera", camera_mode,
                 "simulated camera for rgb.png: phone (exposure, white balance, tone curve, lens stitching, tripod "
                 "patch, noise, blur, JPEG) or none (the renderer's gamma 1/2.2)")
      ->check(CLI::IsMember({"none", "phone"}));
  app.add_option("--style", style, "plain: the pagc-synth/1 rooms; realistic: pagc-synth/2 (lights, windows, props)")
      ->check(CLI::IsMember({"plain", "realistic"}));
  app.add_flag("--quiet", quiet, "print only the summary");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  synth::CameraOptions camera;
  synth::parse_camera_mode(camera_mode, &camera.mode);  // checked by CLI::IsMember
  synth::RenderOptions render;
  render.height = height;
  render.width = 2 * height;
  render.rgb_samples = rgb_samples;
  synth::RoomGeneratorOptions generator;
  generator.style = style == "plain" ? synth::SynthStyle::Plain : synth::SynthStyle::Realistic;
  double total_ms = 0.0;
  for (int64_t i = 0; i < count; ++i) {
    const uint64_t s = seed + static_cast<uint64_t>(i);
    const std::string dir = sample_dir(out, s);
    try {
      const auto t0 = std::chrono::steady_clock::now();
      const synth::SynthSample sample = synth::make_synth_sample(s, render, generator, camera);
      const auto t1 = std::chrono::steady_clock::now();
      synth::write_synth_sample(dir, sample);
      const auto t2 = std::chrono::steady_clock::now();
      const double make_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
      const double write_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
      total_ms += make_ms + write_ms;
      if (!quiet)
        std::printf("%s: %s room, %zu corners, %zu openings, %zu furniture; render %.0f ms, write %.0f ms\n",
                    dir.c_str(), synth::to_string(sample.scene.shape), sample.scene.plan.size(),
                    sample.scene.openings.size(), sample.scene.furniture.size(), make_ms, write_ms);
    } catch (const Error& e) {
      std::fprintf(stderr, "pagc-synth: sample %s: %s\n", dir.c_str(), e.what());
      return 3;
    }
  }
  std::printf("%" PRId64 " samples at %dx%d in %s, %.1f ms per sample\n", count, render.width, render.height,
              out.c_str(), total_ms / static_cast<double>(count));
  return 0;
}
