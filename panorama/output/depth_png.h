#pragma once
// Depth as a 16-bit grey PNG, Structured3D convention (docs/spec/GEOMETRY.md §1.4): uint16 millimetres,
// 0 = invalid. Other datasets' scales are an option (Stanford2D3D 512 per metre, the MP3D
// stitching 4000 per metre).
//
// Per pixel, D in metres (Euclidean range along the ray, docs/spec/GEOMETRY.md §1.4):
//   D not finite (NaN, ±inf) or D ≤ 0   → 0 (invalid)
//   otherwise v = ⌊D·units_per_metre + ½⌋ (round half up), clamped to [1, 65535]
// so a positive depth never turns into the invalid code (values below half a unit become 1) and
// depths beyond 65.535 m (at mm) saturate at 65535.
#include <cstdint>
#include <string>
#include <vector>

namespace pagc::output {

struct DepthPngOptions {
  double units_per_metre = 1000.0;  // Structured3D: millimetres
};

// depth_m: row-major height×width, metres.
std::vector<uint16_t> depth_to_u16(const std::vector<float>& depth_m, int width, int height,
                                   const DepthPngOptions& options = {});
// Atomic (atomic_file.h). Throws Error(InvalidArgument) on a size mismatch or a non-positive scale.
void write_depth_png(const std::string& path, const std::vector<float>& depth_m, int width, int height,
                     const DepthPngOptions& options = {});

}  // namespace pagc::output
