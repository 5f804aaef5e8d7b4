#pragma once
// Layout of the "room scalars" buffer that RoomLayoutReduce writes and BackgroundFusion reads
// (mirrored in shaders/room_scalars.glsl: change both together). All entries are fp32; counts
// and codes are stored as exact small integers in floats so the whole buffer is one fp32 tensor.
// Undefined values are NaN; an unusable column's wall range is +inf.
#include <cstdint>

namespace pagc::ops::room_scalars {

// Header (16 floats).
enum Header : uint32_t {
  kHeightCamera = 0,      // h_c after fusion, fallbacks and clamp
  kHeightCeiling = 1,     // h_u after the ceiling chain and clamp
  kHeightPose = 2,        // ĥ_c echoed (NaN: no pose or not finite)
  kHeightCeilingPose = 3, // ĥ_u echoed
  kHeightGeo = 4,         // h_geo (NaN: fewer than N_min valid columns)
  kHeightCeilingGeo = 5,  // depth-based h_u (DepthBased with enough columns), else NaN
  kKappa = 6,             // κ = h_u/h_c from the layout (or the host override), NaN: undefined
  kFloorZ = 7,            // z1, the HorizonNet-unit trimmed mean behind κ (NaN: none)
  kValidColumns = 8,      // |V|
  kHeightSource = 9,      // 0 fused, 1 pose only, 2 geometry only, 3 none
  kCeilingSource = 10,    // 0 κ, 1 depth, 2 pose, 3 none
  kLayoutValid = 11,      // 1 when h_c and h_u are both defined
  kWallMode = 12,         // 0 raw (from φ_c or φ_f), 1 host ρ/h_c, 2 host ρ in metres
  kFiniteColumns = 13,    // columns whose φ_c and φ_f are finite (the κ sample)
  kHeaderFloats = 16
};

// Per-column arrays, W floats each, array k at kHeaderFloats + k·W.
enum Column : uint32_t {
  kColumnValid = 0,      // 1 when the column is in V
  kColumnHeight = 1,     // h(x) on V, NaN elsewhere
  kColumnCeiling = 2,    // depth-based h_u(x) on V (DepthBased), NaN elsewhere
  kColumnRho = 3,        // ρ(x) in metres, +inf when the column is unusable
  kColumnCeilingUsed = 4,// the h_u applied to the column's pixels
  kColumnPhiCeil = 5,    // φ_c clamped to the clip range
  kColumnPhiFloor = 6,   // φ_f clamped
  kColumnArrays = 7
};

constexpr int64_t floats(int64_t width) { return kHeaderFloats + kColumnArrays * width; }
constexpr int64_t column_offset(Column c, int64_t width) { return kHeaderFloats + c * width; }

// Host-filled wall-range buffer (manhattan mode, or a κ from elsewhere), W + 4 floats:
//   [0] κ override (≤ 0 or NaN: none), [1] wall mode (0 raw, 1 ρ/h_c, 2 ρ metres), [2..3] 0,
//   [4 + x] the column's ρ/h_c or ρ (non-finite or ≤ 0: the column is unusable).
enum HostWall : uint32_t { kHostKappa = 0, kHostMode = 1, kHostHeaderFloats = 4 };
constexpr int64_t host_wall_floats(int64_t width) { return kHostHeaderFloats + width; }

// Row table, H×4 floats, made once on the host from double (panorama/geometry/conventions.h):
//   (sin φ(y), cos φ(y), φ↑(y), φ↓(y)), sin/cos rounded to nearest, φ↑ the smallest float ≥ φ(y),
//   φ↓ the largest float ≤ φ(y) (boundary rows are found by exact comparisons against these).
constexpr int64_t row_table_floats(int64_t height) { return 4 * height; }

}  // namespace pagc::ops::room_scalars
