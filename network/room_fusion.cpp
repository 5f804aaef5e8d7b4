#include "network/room_fusion.h"

#include <chrono>

#include "base/error.h"
#include "network/node_io.h"
#include "panorama/geometry/room_polygon.h"
#include "panorama/result_layout.h"

namespace pagc {

namespace {

// Check mode (network/node_check.h) for the raw-mode node: compute_background_depth() in double
// on host copies of the network outputs it reads. The scalars buffer is not compared (its
// per-column parts are what the per-pixel outputs are made of). Inputs in NodeIo order (layout,
// depth, then z_bg, z_ir and the pose where the model has them), outputs D_b, w, D_f, valid.
NodeCheck::Expected pa_bdr_reference(const PagcnetGraph& g, const geometry::BackgroundDepthOptions& options) {
  return [options, H = g.H, W = g.W, bg = g.seg_bg >= 0, ir = g.seg_ir >= 0, pose = g.pose >= 0](
             const NodeCheck::Buffers& in, NodeCheck::Buffers& out) {
    std::vector<float> corner(W), ceil(W), floor(W);  // the layout tensor is {W, 3}
    for (int x = 0; x < W; ++x) {
      corner[x] = in[0][3 * x];
      ceil[x] = in[0][3 * x + 1];
      floor[x] = in[0][3 * x + 2];
    }
    geometry::BackgroundDepthInputs<float> ri;
    ri.width = W;
    ri.height = H;
    ri.corner_logit = corner.data();
    ri.phi_ceil = ceil.data();
    ri.phi_floor = floor.data();
    ri.depth = in[1].data();
    size_t k = 2;
    if (bg) ri.z_bg = in[k++].data();
    if (ir) ri.z_ir = in[k++].data();
    if (pose) {
      ri.h_pose = in[k][0];
      ri.h_u_pose = in[k][1];
    }
    const geometry::BackgroundDepthResult r = geometry::compute_background_depth(ri, options);
    auto put = [](std::vector<float>& dst, const auto& src) { dst.assign(src.begin(), src.end()); };
    put(out[0], r.background_depth);
    put(out[1], r.weight);
    put(out[2], r.fused_depth);
    put(out[3], r.background_valid);
  };
}

}  // namespace

const char* fusion_mode_name(FusionMode m) { return m == FusionMode::Manhattan ? "manhattan" : "raw"; }

RoomFusion::RoomFusion(Context& ctx, PagcnetGraph& g, const RoomFusionOptions& options)
    : ctx_(ctx), g_(g), options_(options) {
  if (g.layout < 0) throw Error(ErrorKind::InvalidArgument, "PA-BDR needs the layout decoder");
  geo_ = std::make_unique<geometry::BackgroundDepthGpu>(ctx, options.background, g.H, g.W);
  Graph& graph = g.graph;
  const int64_t H = g.H, W = g.W;
  // The stage's own buffers are fp32 whatever the network's storage type (ops/room_scalars.h).
  const StorageType f32 = StorageType::F32;
  db_ = graph.add_tensor("background_depth", {H, W}, f32);
  w_ = graph.add_tensor("fusion_weight", {H, W}, f32);
  df_ = graph.add_tensor("fused_depth", {H, W}, f32);
  valid_ = graph.add_tensor("background_valid", {H, W}, f32);
  scalars_ = graph.add_tensor("room_scalars", {geometry::BackgroundDepthGpu::scalars_floats(g.W)}, f32);
  for (Graph::TensorId t : {db_, w_, df_, valid_, scalars_}) graph.keep(t);
  if (options.mode == FusionMode::Manhattan) {
    host_wall_ = graph.add_tensor("host_wall", {geometry::BackgroundDepthGpu::host_wall_floats(g.W)}, f32);
    graph.mark_input(host_wall_);
    graph.keep(host_wall_);
  }
  NodeIo io;
  io.inputs = {g.layout, g.depth};
  for (Graph::TensorId t : {g.seg_bg, g.seg_ir, g.pose})
    if (t >= 0) io.inputs.push_back(t);
  io.outputs = {{db_}, {w_}, {df_}, {valid_}};
  io.scratch = {scalars_};  // written for the host (h_c and its parts), not compared by the check
  graph.add_node("pa_bdr", node_uses(io), [this](Recording& rec) { geo_->record(rec, inputs(false), outputs(), "pa_bdr"); },
                 node_check("pa_bdr", io, pa_bdr_reference(g, options.background)));
}

geometry::GeometryInputs RoomFusion::inputs(bool with_host_wall) const {
  const Graph& graph = g_.graph;
  geometry::GeometryInputs in;
  in.layout = graph.tensor(g_.layout);
  in.depth = graph.tensor(g_.depth);
  if (g_.seg_bg >= 0) in.z_bg = graph.tensor(g_.seg_bg);
  if (g_.seg_ir >= 0) in.z_ir = graph.tensor(g_.seg_ir);
  if (g_.pose >= 0) in.pose = graph.tensor(g_.pose);
  if (with_host_wall) in.host_wall = graph.tensor(host_wall_);
  return in;
}

geometry::GeometryOutputs RoomFusion::outputs() const {
  const Graph& graph = g_.graph;
  return {graph.tensor(db_), graph.tensor(w_), graph.tensor(df_), graph.tensor(valid_), graph.tensor(scalars_)};
}

void RoomFusion::record_second_pass(bool profile) {
  second_.reset();
  if (options_.mode != FusionMode::Manhattan) return;
  second_ = std::make_unique<Recording>(ctx_, RecordingOptions{profile});
  geo_->record(*second_, inputs(true), outputs(), "pa_bdr_manhattan");
  second_->finish();
}

geometry::BackgroundDepthScalars RoomFusion::finish(const std::vector<float>& layout, Result& r) {
  const int W = g_.W, H = g_.H;
  LayoutResult& l = r.layout.emplace(layout_channels(layout, W));
  const std::vector<double> corner(l.corner_logit.begin(), l.corner_logit.end());
  const std::vector<double> ceil(l.phi_ceil.begin(), l.phi_ceil.end());
  const std::vector<double> floor(l.phi_floor.begin(), l.phi_floor.end());
  const geometry::LayoutDecodeResult decoded =
      geometry::decode_manhattan_layout(corner.data(), ceil.data(), floor.data(), W, H, options_.decode);
  l.decoded = to_public(decoded);
  if (options_.mode == FusionMode::Manhattan) {
    geometry::HostWallRange wall;  // Raw unless the polygon is valid: the reference's fallback
    if (decoded.valid)
      wall = {geometry::HostWallMode::UnitRange, geometry::wall_range_per_column(decoded.plan_unit, W),
              decoded.ratio.kappa};
    r.used_polygon = decoded.valid;
    geo_->upload_host_wall(ctx_, g_.graph.tensor(host_wall_), wall);
    const auto t0 = std::chrono::steady_clock::now();
    second_->submit();
    r.timings.geometry_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  const Graph& graph = g_.graph;
  r.background_depth = download(ctx_, graph.tensor(db_));
  r.fusion_weight = download(ctx_, graph.tensor(w_));
  r.fused_depth = download(ctx_, graph.tensor(df_));
  r.background_valid = download(ctx_, graph.tensor(valid_));
  geometry::BackgroundDepthScalars room = geo_->read_scalars(ctx_, graph.tensor(scalars_));
  r.camera_height = room.h_c;
  r.ceiling_distance = room.h_u;
  r.geometric_camera_height = room.h_geo;
  r.geometric_ceiling_distance = room.h_u_geo;
  r.kappa = room.kappa;
  r.columns_used = room.valid_columns;
  r.height_source = room.height_source;
  r.ceiling_source = room.ceiling_source;
  return room;
}

}  // namespace pagc
