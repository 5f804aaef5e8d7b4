#include "network/background_depth_gpu.h"

#include <cmath>
#include <limits>

#include "base/error.h"
#include "panorama/geometry/conventions.h"

namespace pagc::geometry {
namespace {

namespace rs = ops::room_scalars;
constexpr const char* kWho = "background_depth_gpu";

void require(bool ok, const std::string& what) {
  if (!ok) throw Error(ErrorKind::InvalidArgument, std::string(kWho) + ": " + what);
}

// Directed rounding of a double to float, so that a float compared against the result decides
// exactly as against the double: round_up(d) is the smallest float ≥ d, round_down the largest ≤ d.
float round_up(double d) {
  float f = static_cast<float>(d);
  if (static_cast<double>(f) < d) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}
float round_down(double d) {
  float f = static_cast<float>(d);
  if (static_cast<double>(f) > d) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}

void require_numel(const Tensor& t, int64_t n, const std::string& name, const std::string& expected) {
  require(t.range.valid(), name + " is not bound to memory");
  require(t.numel() == n, name + " " + t.shape_str() + " does not hold " + expected);
}

std::optional<double> finite(float v) {
  if (std::isfinite(v)) return static_cast<double>(v);
  return std::nullopt;
}

}  // namespace

ops::RoomLayoutReduce::Params BackgroundDepthGpu::reduce_params(const BackgroundDepthOptions& o, int height,
                                                                int width, const LayoutView& layout) {
  require(height >= 8 && width >= 4, "H×W = " + std::to_string(height) + "×" + std::to_string(width) +
                                         " is too small (H ≥ 8, W ≥ 4)");
  require(o.min_valid_columns >= 1, "min_valid_columns must be >= 1");
  using R = ops::RoomLayoutReduce;
  R::Params p;
  p.H = height;
  p.W = width;
  p.column_stride = layout.column_stride;
  p.ceil_offset = layout.ceil_offset;
  p.floor_offset = layout.floor_offset;
  p.estimator = o.estimator == HeightEstimator::Horizon ? R::Estimator::Horizon : R::Estimator::BoundaryPixel;
  p.aggregate = o.aggregate == HeightAggregate::TrimmedMean ? R::Aggregate::TrimmedMean : R::Aggregate::Mean;
  p.min_valid_columns = o.min_valid_columns;
  p.ceiling = o.ceiling == CeilingMode::DepthBased  ? R::Ceiling::DepthBased
              : o.ceiling == CeilingMode::PerColumn ? R::Ceiling::PerColumn
                                                    : R::Ceiling::Kappa;
  p.wall_range = o.wall_range == WallRangeSource::Floor ? R::WallRange::Floor : R::WallRange::Ceiling;
  p.height_min = static_cast<float>(o.height_min);
  p.height_max = static_cast<float>(o.height_max);
  p.rho_max = static_cast<float>(o.rho_max);
  p.floor_lat_min = round_up(floor_latitude_min(height));
  p.floor_lat_max = round_down(floor_latitude_max(height));
  p.ceil_lat_min = round_up(ceiling_latitude_min(height));
  p.ceil_lat_max = round_down(ceiling_latitude_max(height));
  p.pole_gap = static_cast<float>(1.5 * kPi / height);
  return p;
}

ops::BackgroundFusion::Params BackgroundDepthGpu::fusion_params(const BackgroundDepthOptions& o, int height,
                                                                int width) {
  ops::BackgroundFusion::Params p;
  p.H = height;
  p.W = width;
  p.depth_max = static_cast<float>(o.depth_max);
  p.w_max = static_cast<float>(o.w_max);
  return p;
}

BackgroundDepthGpu::BackgroundDepthGpu(Context& ctx, const BackgroundDepthOptions& options, int height, int width,
                                       const LayoutView& layout)
    : options_(options),
      height_(height),
      width_(width),
      arena_(ctx, kWho, VkDeviceSize(64) << 10),
      reduce_(ctx, reduce_params(options, height, width, layout)),
      fusion_(ctx, fusion_params(options, height, width)) {
  require(reduce_.layout_floats() <= 3 * int64_t(width), "the layout views reach past the layout's 3·W floats");
  // sin/cos in double, rounded once (the Vulkan built-ins are only 2^-11 absolute); the latitude
  // bounds make the float boundary-row search decide as the double reference does.
  const TrigTables trig = make_trig_tables(width, height);
  std::vector<float> rows(static_cast<size_t>(rs::row_table_floats(height)));
  for (int y = 0; y < height; ++y) {
    const double phi = latitude(y, height);
    rows[4 * y + 0] = static_cast<float>(trig.sin_phi[y]);
    rows[4 * y + 1] = static_cast<float>(trig.cos_phi[y]);
    rows[4 * y + 2] = round_up(phi);
    rows[4 * y + 3] = round_down(phi);
  }
  rows_.shape = {height, 4};
  rows_.range = arena_.allocate(rows_.bytes());
  upload(ctx, rows_, rows);
}

void BackgroundDepthGpu::record(Recording& rec, const GeometryInputs& in, const GeometryOutputs& out,
                                const std::string& stage) const {
  const int64_t H = height_, W = width_, hw = H * W;
  const std::string grid = std::to_string(H) + "×" + std::to_string(W) + " floats";
  require_numel(in.layout, 3 * W, "layout", "3·" + std::to_string(W) + " floats ([W, 3] or [3, W])");
  require_numel(in.depth, hw, "depth", grid);
  if (in.z_bg) require_numel(*in.z_bg, hw, "z_bg", grid);
  if (in.z_ir) require_numel(*in.z_ir, hw, "z_ir", grid);
  if (in.pose) require_numel(*in.pose, 2, "pose", "[2] (ĥ_c, ĥ_u)");
  if (in.host_wall)
    require_numel(*in.host_wall, host_wall_floats(width_), "host_wall", "[" + std::to_string(host_wall_floats(width_)) + "]");
  require_numel(out.background_depth, hw, "background_depth", grid);
  require_numel(out.weight, hw, "weight", grid);
  require_numel(out.fused_depth, hw, "fused_depth", grid);
  require_numel(out.valid, hw, "valid", grid);
  require(out.scalars.range.valid() && out.scalars.numel() >= scalars_floats(width_),
          "scalars " + out.scalars.shape_str() + " must hold at least " + std::to_string(scalars_floats(width_)) +
              " floats");

  // The ops check their own bindings; what only the pair can see: no per-pixel output may
  // overwrite an input of the reduction (the recording is submitted again and again).
  for (const Tensor* o : {&out.background_depth, &out.weight, &out.fused_depth, &out.valid}) {
    const BufferRange r = o->range.sub(0, o->bytes());
    require(!r.overlaps(in.layout.range.sub(0, in.layout.bytes())), "a per-pixel output overlaps the layout");
    if (in.pose) require(!r.overlaps(in.pose->range.sub(0, in.pose->bytes())), "a per-pixel output overlaps the pose");
    if (in.host_wall)
      require(!r.overlaps(in.host_wall->range.sub(0, in.host_wall->bytes())), "a per-pixel output overlaps host_wall");
  }

  const ops::RoomLayoutReduce::Inputs ri = reduce_inputs(in);
  const ops::BackgroundFusion::Inputs fi = fusion_inputs(in, out.scalars);
  const ops::BackgroundFusion::Outputs fo{out.background_depth, out.weight, out.fused_depth, out.valid};
  // Both checked before either is recorded: a bad call leaves the recording untouched.
  reduce_.check(ri, out.scalars);
  fusion_.check(fi, fo);
  reduce_.record(rec, ri, out.scalars, stage);
  fusion_.record(rec, fi, fo, stage);
}

ops::RoomLayoutReduce::Inputs BackgroundDepthGpu::reduce_inputs(const GeometryInputs& in) const {
  ops::RoomLayoutReduce::Inputs ri;
  ri.layout = in.layout;
  ri.depth = in.depth;
  ri.z_bg = in.z_bg;
  ri.z_ir = in.z_ir;
  ri.pose = in.pose;
  ri.rows = rows_;
  ri.host_wall = in.host_wall;
  return ri;
}

ops::BackgroundFusion::Inputs BackgroundDepthGpu::fusion_inputs(const GeometryInputs& in, const Tensor& scalars) const {
  ops::BackgroundFusion::Inputs fi;
  fi.depth = in.depth;
  fi.z_bg = in.z_bg;
  fi.z_ir = in.z_ir;
  fi.rows = rows_;
  fi.scalars = scalars;
  return fi;
}

BackgroundDepthScalars BackgroundDepthGpu::read_scalars(Context& ctx, const Tensor& scalars) const {
  const int64_t W = width_, n = scalars_floats(width_);
  require(scalars.range.valid() && scalars.numel() >= n,
          "scalars " + scalars.shape_str() + " must hold at least " + std::to_string(n) + " floats");
  std::vector<float> v(static_cast<size_t>(n));
  ctx.download(scalars.range, v.data(), v.size() * sizeof(float));
  auto code = [&](uint32_t i) { return std::isfinite(v[i]) ? static_cast<int>(v[i]) : -1; };
  BackgroundDepthScalars s;
  s.h_c = v[rs::kHeightCamera];
  s.h_u = v[rs::kHeightCeiling];
  s.h_pose = finite(v[rs::kHeightPose]);
  s.h_u_pose = finite(v[rs::kHeightCeilingPose]);
  s.h_geo = finite(v[rs::kHeightGeo]);
  s.h_u_geo = finite(v[rs::kHeightCeilingGeo]);
  s.kappa = finite(v[rs::kKappa]);
  s.z1 = finite(v[rs::kFloorZ]);
  s.valid_columns = code(rs::kValidColumns);
  s.finite_columns = code(rs::kFiniteColumns);
  const int hs = code(rs::kHeightSource), cs = code(rs::kCeilingSource);
  if (hs < 0 || hs > 3 || cs < 0 || cs > 3)
    throw Error(ErrorKind::Internal, std::string(kWho) + ": scalars buffer holds no result (source codes " +
                                         std::to_string(hs) + ", " + std::to_string(cs) + ")");
  static constexpr HeightSource kHeight[] = {HeightSource::Fused, HeightSource::PoseOnly, HeightSource::GeometryOnly,
                                             HeightSource::None};
  static constexpr CeilingSource kCeiling[] = {CeilingSource::Kappa, CeilingSource::Depth, CeilingSource::Pose,
                                               CeilingSource::None};
  s.height_source = kHeight[hs];
  s.ceiling_source = kCeiling[cs];
  s.layout_valid = v[rs::kLayoutValid] != 0.0f;
  s.polygon_mode = code(rs::kWallMode) > 0;
  auto column = [&](rs::Column c) {
    const float* p = v.data() + rs::column_offset(c, W);
    return std::vector<double>(p, p + W);
  };
  const std::vector<double> valid = column(rs::kColumnValid);
  s.column_valid.resize(W);
  for (int64_t x = 0; x < W; ++x) s.column_valid[x] = valid[x] != 0.0 ? 1 : 0;
  s.column_height = column(rs::kColumnHeight);
  s.column_ceiling = column(rs::kColumnCeiling);
  s.rho = column(rs::kColumnRho);
  s.ceiling_used = column(rs::kColumnCeilingUsed);
  s.phi_ceil = column(rs::kColumnPhiCeil);
  s.phi_floor = column(rs::kColumnPhiFloor);
  return s;
}

void BackgroundDepthGpu::upload_host_wall(Context& ctx, const Tensor& host_wall, const HostWallRange& wall) const {
  const int64_t n = host_wall_floats(width_);
  require(host_wall.range.valid() && host_wall.numel() == n,
          "host_wall " + host_wall.shape_str() + " must hold " + std::to_string(n) + " floats");
  std::vector<float> v(static_cast<size_t>(n), 0.0f);
  v[rs::kHostKappa] = wall.kappa && std::isfinite(*wall.kappa) && *wall.kappa > 0
                          ? static_cast<float>(*wall.kappa)
                          : std::numeric_limits<float>::quiet_NaN();
  v[rs::kHostMode] = static_cast<float>(static_cast<int>(wall.mode));
  if (wall.mode != HostWallMode::Raw) {
    require(static_cast<int64_t>(wall.range.size()) == width_,
            "host wall range has " + std::to_string(wall.range.size()) + " columns, expected " +
                std::to_string(width_));
    for (int64_t x = 0; x < width_; ++x) v[rs::kHostHeaderFloats + x] = static_cast<float>(wall.range[x]);
  }
  upload(ctx, host_wall, v);
}

}  // namespace pagc::geometry
