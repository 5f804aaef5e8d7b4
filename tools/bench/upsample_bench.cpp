#include "tools/bench/upsample_bench.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "base/error.h"
#include "panorama/resample/bilinear_upsample.h"
#include "panorama/resample/edge_aware_upsample.h"
#include "panorama/resample/sample_grid.h"
#include "synth/synth_sample.h"
#include "tools/bench/bench_stats.h"

namespace pagc::bench {
namespace {

using Clock = std::chrono::steady_clock;

struct Size2 {
  int width = 0, height = 0;
};

Size2 parse_size(const std::string& text, const char* what) {
  int w = 0, h = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 8 || h < 4 || w != 2 * h)
    throw Error(ErrorKind::InvalidArgument,
                std::string(what) + " '" + text + "': expected WxH with W = 2H ≥ 8 (an equirectangular size)");
  return {w, h};
}

struct Timed {
  std::vector<double> ms, cpu_ms;
};

template <class F>
void time_runs(const UpsampleBenchOptions& o, Timed& t, F&& body) {
  for (int i = 0; i < o.warmup + o.runs; ++i) {
    const auto t0 = Clock::now();
    const double c0 = process_cpu_ms();
    body();
    if (i < o.warmup) continue;
    t.ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    t.cpu_ms.push_back(process_cpu_ms() - c0);
  }
}

void print_row(const char* name, const Timed& t, double mpix) {
  const double med = median(t.ms);
  std::printf("| %s | %.2f | %.2f | %.2f | %.1f | %.1f |\n", name, med,
              *std::min_element(t.ms.begin(), t.ms.end()), *std::max_element(t.ms.begin(), t.ms.end()),
              median(t.cpu_ms), mpix / (med * 1e-3));
}

}  // namespace

int cmd_upsample(const UpsampleBenchOptions& o) {
  if (o.runs < 1 || o.rounds < 1 || o.warmup < 0)
    throw Error(ErrorKind::InvalidArgument, "--runs and --rounds must be ≥ 1 and --warmup ≥ 0");
  const Size2 src = parse_size(o.from, "--from"), dst = parse_size(o.to, "--to");
  if (dst.width < src.width)
    throw Error(ErrorKind::InvalidArgument, "--to " + o.to + " is smaller than --from " + o.from + " (this times upsampling)");
  // The same room rendered at both sizes: its depth at the model's size is what the network
  // outputs at best, its photo at the output size is the guide `pagc infer` has.
  synth::RenderOptions lo, hi;
  lo.width = src.width;
  lo.height = src.height;
  hi.width = dst.width;
  hi.height = dst.height;
  hi.rgb_samples = 1;
  const auto r0 = Clock::now();
  // No simulated camera: its noise and JPEG would differ between the two sizes.
  const synth::CameraOptions none{synth::CameraMode::None};
  const synth::SynthSample small = synth::make_synth_sample(o.seed, lo, {}, none);
  const synth::SynthSample photo = synth::make_synth_sample(o.seed, hi, {}, none);
  const double render_s = std::chrono::duration<double>(Clock::now() - r0).count();
  const std::vector<float> depth(small.image.depth.begin(), small.image.depth.end());
  const RgbImage& guide = photo.image.rgb;
  const resample::SampleGrid grid = resample::scaled_grid(src.width, src.height, dst.width, dst.height);

  std::printf("pagc-bench upsample: rendered room seed %llu, depth %dx%d -> %dx%d (%.2f Mpixel out), "
              "guide photo rendered at %dx%d (%.1f s)\n",
              static_cast<unsigned long long>(o.seed), src.width, src.height, dst.width, dst.height,
              dst.width * 1e-6 * dst.height, dst.width, dst.height, render_s);
  std::printf("host: %u CPUs, %s; OpenCV threads %d; runs %d, warmup %d, rounds %d (interleaved)\n",
              std::thread::hardware_concurrency(), cpu_model().c_str(), cv::getNumThreads(), o.runs, o.warmup,
              o.rounds);
  Timed edge, edge_total, bil;
  std::vector<float> up, base;
  for (int r = 0; r < o.rounds; ++r) {
    // What one edge-aware map costs in `pagc infer`: the guide's area-downsampled copy is made
    // once per image, so it is timed apart (edge_total = both).
    RgbImage guide_small;
    time_runs(o, edge_total, [&] {
      guide_small = resample::resize_area_rgb(guide, src.width, src.height);
      up = resample::upsample_depth_edge_aware(depth, grid, guide, guide_small);
    });
    time_runs(o, edge, [&] { up = resample::upsample_depth_edge_aware(depth, grid, guide, guide_small); });
    time_runs(o, bil, [&] { base = resample::upsample_bilinear(depth, grid); });
  }
  const double mpix = dst.width * 1e-6 * dst.height;
  std::printf("\n| one depth map | median ms | min ms | max ms | median cpu ms | Mpixel/s |\n|---|---|---|---|---|---|\n");
  print_row("bilinear (baseline)", bil, mpix);
  print_row("edge-aware (joint bilateral)", edge, mpix);
  print_row("edge-aware + guide downsampling", edge_total, mpix);
  std::printf("\nedge-aware / bilinear: %.1fx the median time. `pagc infer --output-size original` runs two "
              "edge-aware maps (D_p, D_b), four bilinear ones and the D_f recomposition.\n",
              median(edge.ms) / median(bil.ms));
  // A cheap check that the two did the same job: the upsampled maps agree away from edges.
  double diff = 0;
  for (size_t i = 0; i < up.size(); ++i) diff += std::abs(up[i] - base[i]);
  std::printf("mean |edge-aware - bilinear| %.4f m over the output (they differ only near depth jumps)\n",
              diff / static_cast<double>(up.size()));
  return 0;
}

}  // namespace pagc::bench
