#include "panorama/output/point_cloud_ply.h"

#include <cmath>
#include <cstring>

#include "base/error.h"
#include "panorama/geometry/conventions.h"
#include "base/atomic_file.h"
#include "panorama/output/axis_convention.h"
#include "panorama/output/grid_check.h"

namespace pagc::output {

namespace {

std::vector<uint8_t> encode(const std::vector<float>& depth_m, const RgbImage& image,
                            const PointCloudOptions& o, int64_t* vertices, const std::string& path) {
  const std::string label = path.empty() ? "point cloud" : "point cloud '" + path + "'";
  if (image.rgb.size() % 3 != 0)
    throw Error(ErrorKind::InvalidArgument, label + ": the RGB buffer has " + std::to_string(image.rgb.size()) +
                                                " bytes, not a multiple of 3");
  require_grid("point cloud (image)", path, image.rgb.size() / 3, image.width, image.height);
  require_grid("point cloud (depth)", path, depth_m.size(), image.width, image.height);
  if (o.stride < 1) throw Error(ErrorKind::InvalidArgument, label + ": stride must be >= 1");
  if (!(o.max_depth_m >= 0.0) || !std::isfinite(o.max_depth_m))
    throw Error(ErrorKind::InvalidArgument, label + ": max_depth_m must be finite and >= 0");

  const int W = image.width, H = image.height;
  if (!(o.mask.zenith_deg >= 0.0 && o.mask.zenith_deg < 180.0 && o.mask.nadir_deg >= 0.0 && o.mask.nadir_deg < 180.0))
    throw Error(ErrorKind::InvalidArgument, label + ": pole mask angles must be in [0, 180) degrees");
  auto keep = [&](float d) {
    return std::isfinite(d) && d > 0.0f && (o.max_depth_m <= 0.0 || d <= o.max_depth_m);
  };
  std::vector<uint8_t> row_kept(H);
  for (int y = 0; y < H; ++y) row_kept[y] = !o.mask.masks(geometry::latitude(y, H));
  int64_t n = 0;
  for (int y = 0; y < H; y += o.stride)
    for (int x = 0; x < W; x += o.stride)
      if (row_kept[y] && keep(depth_m[static_cast<size_t>(y) * W + x])) ++n;
  if (vertices) *vertices = n;

  const std::string header =
      "ply\n"
      "format binary_little_endian 1.0\n"
      "comment pagc point cloud\n"
      "comment " + std::string(kAxisConvention) + "\n"
      "comment source grid " + std::to_string(W) + "x" + std::to_string(H) + ", stride " +
      std::to_string(o.stride) + "\n"
      "element vertex " + std::to_string(n) + "\n"
      "property float x\n"
      "property float y\n"
      "property float z\n"
      "property uchar red\n"
      "property uchar green\n"
      "property uchar blue\n"
      "end_header\n";
  std::vector<uint8_t> out(header.size() + static_cast<size_t>(n) * 15);
  std::memcpy(out.data(), header.data(), header.size());
  uint8_t* p = out.data() + header.size();
  const geometry::TrigTables t = geometry::make_trig_tables(W, H);
  auto put_f32 = [&](double v) {
    const float f = static_cast<float>(v);
    uint32_t b;
    std::memcpy(&b, &f, 4);
    for (int i = 0; i < 4; ++i) *p++ = static_cast<uint8_t>(b >> (8 * i));
  };
  for (int y = 0; y < H; y += o.stride)
    for (int x = 0; x < W; x += o.stride) {
      const size_t i = static_cast<size_t>(y) * W + x;
      const float d = depth_m[i];
      if (!row_kept[y] || !keep(d)) continue;
      const double D = d;
      put_f32(D * t.cos_phi[y] * t.sin_theta[x]);
      put_f32(D * t.sin_phi[y]);
      put_f32(D * t.cos_phi[y] * t.cos_theta[x]);
      std::memcpy(p, image.rgb.data() + 3 * i, 3);
      p += 3;
    }
  return out;
}

}  // namespace

std::vector<uint8_t> encode_point_cloud_ply(const std::vector<float>& depth_m, const RgbImage& image,
                                            const PointCloudOptions& options, int64_t* vertices) {
  return encode(depth_m, image, options, vertices, "");
}

int64_t write_point_cloud_ply(const std::string& path, const std::vector<float>& depth_m,
                              const RgbImage& image, const PointCloudOptions& options) {
  int64_t n = 0;
  write_file_atomic(path, encode(depth_m, image, options, &n, path));
  return n;
}

}  // namespace pagc::output
