// PA-BDR + fusion on the GPU (geometry::BackgroundDepthGpu): both kernels together, and each
// alone, at the network's 512×1024 and at 1024×2048. Inputs are the analytic BOX room with 1 %
// depth and 0.005 rad boundary noise, so the column tests, the percentile sort and the per-pixel
// branches do real work.
#include <random>

#include "panorama/geometry/analytic_scenes.h"
#include "network/background_depth_gpu.h"
#include "panorama/geometry/room_polygon.h"
#include "tools/bench/bench_registry.h"

namespace pagc::bench {
namespace {

using geometry::BackgroundDepthGpu;
using geometry::BackgroundDepthOptions;

struct Scene {
  geometry::GeometryInputs in;
  geometry::GeometryOutputs out;
};

Scene make_scene(Bench& b, int H, int W) {
  const geometry::AnalyticRoom room = geometry::box_room();
  const geometry::PrismDepth truth = geometry::render_room_depth(room.plan, room.h_c, room.h_u, W, H);
  const geometry::ColumnBoundaries bounds = geometry::render_boundaries(room.plan, room.h_c, room.h_u, W);
  std::mt19937 rng(7);
  std::normal_distribution<float> n01(0.0f, 1.0f);
  std::vector<float> layout(3 * static_cast<size_t>(W)), depth(truth.depth.size());
  for (int x = 0; x < W; ++x) {
    layout[3 * x] = -2.0f;
    layout[3 * x + 1] = static_cast<float>(bounds.phi_ceil[x]) + 0.005f * n01(rng);
    layout[3 * x + 2] = static_cast<float>(bounds.phi_floor[x]) + 0.005f * n01(rng);
  }
  for (size_t i = 0; i < depth.size(); ++i) depth[i] = static_cast<float>(truth.depth[i]) * (1.0f + 0.01f * n01(rng));
  Scene s;
  s.in.layout = b.tensor({W, 3});
  upload(b.ctx(), s.in.layout, layout);
  s.in.depth = b.tensor({H, W});
  upload(b.ctx(), s.in.depth, depth);
  s.in.z_bg = b.random({H, W}, -1.0f, 6.0f);
  s.in.z_ir = b.random({H, W}, -6.0f, 0.5f);
  s.in.pose = b.tensor({2});
  upload(b.ctx(), *s.in.pose, {1.47f, 1.32f});
  s.out.background_depth = b.tensor({H, W});
  s.out.weight = b.tensor({H, W});
  s.out.fused_depth = b.tensor({H, W});
  s.out.valid = b.tensor({H, W});
  s.out.scalars = b.tensor({BackgroundDepthGpu::scalars_floats(W)});
  return s;
}

BackgroundDepthOptions trimmed() {
  BackgroundDepthOptions o;
  o.aggregate = geometry::HeightAggregate::TrimmedMean;
  return o;
}

const Registrar cases([](Registry& r) {
  for (auto [h, w] : {std::pair{512, 1024}, std::pair{1024, 2048}}) {
    const int H = h, W = w;
    const std::string shape = dims_str({H, W});
    r.add("background_depth", shape, [H, W](Bench& b) {
      auto& geo = b.make<BackgroundDepthGpu>(b.ctx(), BackgroundDepthOptions{}, H, W);
      const Scene s = make_scene(b, H, W);
      b.note("room_layout_reduce + background_fusion");
      geo.record(b.rec(), s.in, s.out);
    });
    for (bool tm : {false, true})
      r.add(tm ? "room_layout_reduce/trimmed" : "room_layout_reduce/mean", shape, [H, W, tm](Bench& b) {
        auto& geo = b.make<BackgroundDepthGpu>(b.ctx(), tm ? trimmed() : BackgroundDepthOptions{}, H, W);
        const Scene s = make_scene(b, H, W);
        b.note(tm ? "κ sort + h_geo sort" : "κ sort");
        geo.reduce_op().record(b.rec(), geo.reduce_inputs(s.in), s.out.scalars);
      });
    r.add("background_fusion", shape, [H, W](Bench& b) {
      auto& geo = b.make<BackgroundDepthGpu>(b.ctx(), BackgroundDepthOptions{}, H, W);
      const Scene s = make_scene(b, H, W);
      {  // real scalars for the per-pixel kernel to read
        Recording once(b.ctx());
        geo.reduce_op().record(once, geo.reduce_inputs(s.in), s.out.scalars);
        once.submit();
      }
      b.note("4 pixels per invocation");
      geo.fusion_op().record(b.rec(), geo.fusion_inputs(s.in, s.out.scalars),
                             {s.out.background_depth, s.out.weight, s.out.fused_depth, s.out.valid});
    });
  }
});

}  // namespace
}  // namespace pagc::bench
