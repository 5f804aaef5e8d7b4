#pragma once
// A synthetic indoor scene around an upright panoramic camera (docs/SYNTH.md).
//
// Everything geometric is in the camera frame of docs/spec/GEOMETRY.md §1.2: x_c right, y_c DOWN, z_c
// forward, metres, camera at the origin; the floor is the plane y_c = +h_c and the ceiling
// y_c = −h_u. The enclosed layout is the vertical prism over `plan` between those planes; it is
// what the layout GT describes. Beyond it:
//   - openings: rectangles cut into a wall of the plan (doorways, passages, alcoves, niches);
//     behind each lies `volume`, an axis-aligned box outside the plan whose inner faces are
//     what a ray through the opening sees (wall/floor/ceiling material: background, irregular);
//   - structures: boxes inside the room built into it (ceiling beams, wall pilasters):
//     background, irregular where they stand out of the layout;
//   - furniture: boxes standing in the room: not background.
// The world frame only places textures and is reported in meta.json: X = x_c + camera.x,
// Z = z_c + camera.y (floor-plan metres), height above the floor = h_c − y_c.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "panorama/geometry/room_polygon.h"

namespace pagc::synth {

// Semantic class of a surface (labels.png values).
enum class SurfaceClass : uint8_t { Object = 0, Wall = 1, Floor = 2, Ceiling = 3 };

enum class RoomShape { Box, L, T, U, S, Complex };
const char* to_string(RoomShape s);

struct AxisBox {
  Eigen::Vector3d lo, hi;  // camera frame, lo < hi on every axis
};

enum class OpeningKind {
  Doorway,  // floor-level door into a corridor or room (volume wider/taller than the opening)
  Passage,  // wide floor-level opening, often up to the ceiling
  Alcove,   // floor-level recess: the volume is the opening extruded
  Niche     // raised recess in the wall
};
const char* to_string(OpeningKind k);

struct WallOpening {
  OpeningKind kind = OpeningKind::Doorway;
  int edge = 0;                  // plan edge k: plan[k] → plan[k+1]
  double s0 = 0.0, s1 = 0.0;     // metres along that edge from plan[k], s0 < s1
  double y_top = 0.0, y_bottom = 0.0;  // camera-frame y of the opening's top and bottom edges
  AxisBox volume;                // the space seen through it; one face contains the opening
  Eigen::Vector3d wall_albedo{0.7, 0.7, 0.7};  // paint of that space (linear RGB)
};

enum class StructureKind { Beam, Pilaster };
const char* to_string(StructureKind k);

struct Structure {
  StructureKind kind = StructureKind::Beam;
  AxisBox box;
};

enum class FurnitureKind { Wardrobe, Shelf, Cabinet, Sofa, Bed, Desk, Table, CoffeeTable, Stool };
const char* to_string(FurnitureKind k);

struct Furniture {
  FurnitureKind kind = FurnitureKind::Cabinet;
  AxisBox box;                        // stands on the floor: box.hi.y() == h_c
  Eigen::Vector3d albedo{0.5, 0.4, 0.3};
  bool wood_grain = false;
  uint32_t pattern_seed = 0;
};

enum class FloorStyle { Wood, Tile, Carpet };
const char* to_string(FloorStyle s);

struct Materials {
  FloorStyle floor_style = FloorStyle::Wood;
  Eigen::Vector3d floor_albedo{0.55, 0.38, 0.22};
  bool planks_along_x = true;       // wood: plank length along world X (else Z)
  double plank_width = 0.15;        // wood: metres
  double plank_length = 1.5;        // wood: metres
  double tile_size = 0.4;           // tile: metres
  Eigen::Vector3d grout_albedo{0.3, 0.3, 0.3};
  Eigen::Vector3d wall_albedo{0.8, 0.78, 0.72};
  bool wall_stripes = false;        // wallpaper: vertical stripes of a second tone
  Eigen::Vector3d stripe_albedo{0.7, 0.68, 0.6};
  double stripe_width = 0.15;
  Eigen::Vector3d ceiling_albedo{0.9, 0.9, 0.9};
  double baseboard_height = 0.0;    // metres above the floor; 0: none
  Eigen::Vector3d baseboard_albedo{0.9, 0.9, 0.88};
  uint32_t texture_seed = 0;
};

struct Lighting {
  Eigen::Vector3d to_light{0.0, -1.0, 0.0};  // unit vector towards the directional light (camera frame)
  double ambient = 0.45, diffuse = 0.55, fill = 0.12;  // fill: light from the opposite side
  double exposure = 1.0;
};

struct SynthScene {
  uint64_t seed = 0;
  RoomShape shape = RoomShape::Box;
  geometry::FloorPlan plan_world;  // (X, Z), counter-clockwise in (X, Z), Manhattan
  Eigen::Vector2d camera{0.0, 0.0};  // camera's floor-plan position (X, Z)
  geometry::FloorPlan plan;        // (x_c, z_c) = plan_world − camera
  double camera_height = 1.5;      // h_c
  double room_height = 2.8;        // floor to ceiling
  double ceiling_distance() const { return room_height - camera_height; }  // h_u
  std::vector<WallOpening> openings;
  std::vector<Structure> structures;
  std::vector<Furniture> furniture;
  Materials materials;
  Lighting light;
};

}  // namespace pagc::synth
