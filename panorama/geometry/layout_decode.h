#pragma once
// Manhattan layout decoding of the network's per-column layout (docs/spec/GEOMETRY.md §2.4), the host
// step of `manhattan` mode: corner peaks → Manhattan walls → corners → floor-plan polygon.
//
// 1. φ_c, φ_f clamped as in §2.1.
// 2. z1 = TM₂₅,₇₅{−c0(x) tan φ_f(x)}, c0(x) = z0/tan(−φ_c(x)), z0 = 50 (height_ratio.h).
// 3. p = σ(c); running maximum over an (even or odd) window r = round(0.05·W/2), periodic,
//    covering offsets −⌊r/2⌋ … r−⌊r/2⌋−1; peaks where p == runmax and p > min_v (general: 0.05,
//    all peaks; cuboid: 0, top 4 by value, sorted by x).
// 4. Ceiling boundary of every column projected to the floor plan at z0:
//    (x_pp, y_pp) = c0(x)(sin θ, −cos θ). Columns are grouped between peaks (the tail after
//    the last peak joins group 0). Each group votes x_pp = const (type 0) or y_pp = const
//    (type 1): the longest run of sorted values with spread ≤ tol = |0.16·z1/1.6| covering
//    ≥ 40 % of the group; value = run mean, score = run length / group size; ties on
//    (score, −mean |deviation|). No run: median, score 0.
//    Cuboid: types forced to alternate, whichever pattern the summed scores favour.
//    General: walls are fixed from the highest score down (a wall between two fixed walls of
//    its own type is flipped); two adjacent walls still of one type get an inferred wall of the
//    other type through the nearer of their two hits (the occluding corner) on the ray where
//    the columns stop fitting the first wall and start fitting the second (searched within
//    half a peak window of the separating peak; HorizonNet uses the peak column itself, which
//    can put the step on the wrong side of that column).
//    Corner between walls j and j+1: (x = v_{j+1}, y = v_j) if wall j is type 1, else
//    (x = v_j, y = v_{j+1}).
//    pagc's option (align_yaw; pagc --layout-yaw estimate): HorizonNet expects a panorama whose walls are
//    at 0°/90° of its columns (its pre-processing rotates the photo to the vanishing points);
//    real photos are not, and the axis-aligned voting then turns a rotated wall into a
//    staircase of short walls. So the projected ceiling points are first rotated by −α, α the
//    room's yaw (estimate_room_yaw), and the corners rotated back by α afterwards; `walls`
//    stay in the rotated frame.
// 5. The polygon must be simple and contain the camera; general mode falls back to cuboid.
// 6. Metric scale s = h_c/|z1|: (x_c, z_c) = s(x_pp, −y_pp), h_u = s·z0 = κ h_c.
#include <string>
#include <vector>

#include "panorama/geometry/height_ratio.h"
#include "panorama/geometry/layout_corners.h"
#include "panorama/geometry/layout_decode_options.h"
#include "panorama/geometry/room_polygon.h"

namespace pagc::geometry {

struct ManhattanWall {
  int type = 0;          // 0: x_pp = value, 1: y_pp = value
  double value = 0.0;    // HorizonNet floor-plan units (ceiling at z0 = 50)
  double score = 0.0;
  int group = -1;        // column group it was voted from; −1 for an inferred wall
};

struct LayoutDecodeResult {
  bool valid = false;          // a simple polygon that contains the camera
  bool cuboid = false;         // the cuboid path produced it (asked for or fallback)
  std::string note;            // why a fallback happened, empty otherwise
  HeightRatio ratio;           // z0, z1, κ
  std::vector<int> peaks;      // peak columns used, sorted
  std::vector<ManhattanWall> walls;  // in the frame rotated by −yaw
  double yaw = 0.0;            // the room's estimated yaw α, radians in (−π/4, π/4]; 0 without align_yaw
  CornerLayout corners;        // HorizonNet cor_id order, min-x first
  FloorPlan plan_pp;           // corners in (x_pp, y_pp) units, camera at the origin
  FloorPlan plan_unit;         // (x_c, z_c) in units of the camera height h_c

  FloorPlan metric_plan(double h_c) const { return scale_floor_plan(plan_unit, h_c); }
  nlohmann::json uv_json() const { return to_uv_json(corners, ratio.z0, ratio.z1); }
};

// corner_logit, phi_ceil, phi_floor: W values each (the network's S_room channels 0, 1, 2).
LayoutDecodeResult decode_manhattan_layout(const double* corner_logit, const double* phi_ceil,
                                           const double* phi_floor, int width, int height,
                                           const LayoutDecodeOptions& options = {});

// The dominant wall direction α (mod 90°, radians in (−π/4, π/4]) of a boundary given as
// floor-plan points per column: the circular mean of 4β over the directions β of the chords
// from column x−span to x+span (occlusion steps left out), robustly reweighted. 0 when no
// column is usable.
double estimate_room_yaw(const std::vector<double>& x_pp, const std::vector<double>& y_pp, int span);

// Pieces, exposed for tests.
std::vector<int> find_corner_peaks(const std::vector<double>& prob, int window, double min_v,
                                   int keep_top = 0);
struct WallVote {
  double value = 0.0, score = 0.0, l1 = 0.0;
};
WallVote vote_wall(std::vector<double> values, double tol, bool count_quirk);

}  // namespace pagc::geometry
