#pragma once
// PA-BDR, FMG and adaptive fusion as the last stage of an inference (docs/spec/PAGCNET.md §1,
// docs/spec/GEOMETRY.md §3, §5), on the network's own output tensors.
//
// raw mode: the two geometry kernels are a node of the network graph, so they run in the
// inference's single command buffer with no readback in between.
// manhattan mode: the same node runs there too (its results are the raw ones); after the
// submission the host decodes the layout (HorizonNet-style Manhattan fit), writes the polygon's
// per-column wall range into a small input buffer and submits a second, short recording of the
// same two kernels that reads it. An invalid polygon falls back to raw (reported).
#include <memory>
#include <optional>
#include <vector>

#include "engine/context.h"
#include "engine/recording.h"
#include "network/background_depth_gpu.h"
#include "panorama/geometry/layout_decode.h"
#include "network/pagcnet_graph.h"
#include "panorama/geometry/fusion_mode.h"
#include "panorama/result.h"

namespace pagc {

const char* fusion_mode_name(FusionMode m);  // "raw" | "manhattan"

struct RoomFusionOptions {
  FusionMode mode = FusionMode::Raw;
  geometry::BackgroundDepthOptions background;  // docs/spec/GEOMETRY.md defaults
  geometry::LayoutDecodeOptions decode;         // manhattan mode and the reported corners
};

class RoomFusion {
 public:
  // Adds the tensors and the geometry node to `g` (before it is allocated). Needs the layout
  // decoder (g.layout ≥ 0); the region and pose decoders are optional (docs/spec/GEOMETRY.md fallbacks).
  RoomFusion(Context& ctx, PagcnetGraph& g, const RoomFusionOptions& options);
  RoomFusion(const RoomFusion&) = delete;
  RoomFusion& operator=(const RoomFusion&) = delete;

  // After g.graph.allocate(): records the manhattan pass (manhattan mode only).
  void record_second_pass(bool profile);
  // After the inference submission: runs the manhattan pass, then reads the stage's buffers back
  // into `r`, the type Model::run returns (panorama/result.h): D_f, D_b, background_valid, w,
  // h_c and its parts, h_u, κ, the sources, |V|, used_polygon, r.layout (the three per-column
  // channels and their decoding) and timings.geometry_ms. Returns the scalars buffer as read,
  // per-column parts included (the tests compare them with the CPU reference).
  geometry::BackgroundDepthScalars finish(const std::vector<float>& layout_3xw, Result& r);

  const RoomFusionOptions& options() const { return options_; }
  const Recording* second_pass() const { return second_.get(); }

 private:
  geometry::GeometryInputs inputs(bool with_host_wall) const;
  geometry::GeometryOutputs outputs() const;

  Context& ctx_;
  PagcnetGraph& g_;
  RoomFusionOptions options_;
  std::unique_ptr<geometry::BackgroundDepthGpu> geo_;
  Graph::TensorId db_ = -1, w_ = -1, df_ = -1, valid_ = -1, scalars_ = -1, host_wall_ = -1;
  std::unique_ptr<Recording> second_;
};

}  // namespace pagc
