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

// plain: the pagc-synth/1 rooms (one directional light, no shadows); realistic: pagc-synth/2 adds
// area lights with soft shadows and occlusion, windows, doors, wall dressing, props and richer
// materials (docs/SYNTH.md).
enum class SynthStyle { Plain, Realistic };
const char* to_string(SynthStyle s);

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
  // Realistic style: tables, desks and stools are a top slab on four legs inside `box` (the floor
  // shows under them); plain furniture is the solid box.
  bool on_legs = false;
};

// The solid parts of a piece of furniture: the box itself, or the top and four legs (at most 5).
int furniture_parts(const Furniture& f, AxisBox* parts);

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

// ---- pagc-synth/2 (realistic style) elements; all empty in the plain style ----

// A rectangle drawn in the plane of a wall of the plan: [s0, s1] metres along edge `edge` from
// plan[edge], between camera-frame heights y_top < y_bottom. Windows, closed doors and wall art are
// such rectangles: they change the wall's colour, never its geometry, so the GT stays the wall's.
struct WallRect {
  int edge = 0;
  double s0 = 0.0, s1 = 0.0, y_top = 0.0, y_bottom = 0.0;
};

struct Window {
  WallRect rect;                 // the outer edge of the frame
  double frame_width = 0.06;     // metres of frame around the glass
  int mullions = 0;              // vertical glazing bars
  bool transom = false;          // one horizontal bar
  Eigen::Vector3d frame_albedo{0.9, 0.9, 0.9};
  double blind_drop = 0.0;       // fraction of the glass covered by blinds from the top (0: none)
  Eigen::Vector3d blind_albedo{0.85, 0.85, 0.8};
  uint32_t view_seed = 0;        // the outdoor scene seen through the glass
};

struct ClosedDoor {
  WallRect rect;                 // the leaf and its frame, floor level
  double frame_width = 0.07;
  Eigen::Vector3d leaf_albedo{0.8, 0.8, 0.78}, frame_albedo{0.9, 0.9, 0.9};
  bool wood = false;
  bool handle_at_s0 = false;
};

struct WallArt {
  WallRect rect;                 // outer edge of the frame
  double frame_width = 0.03;
  Eigen::Vector3d frame_albedo{0.2, 0.15, 0.1};
  uint32_t pattern_seed = 0;     // the picture
};

// Emissive area light: flush ceiling lamps (in the plane y = −h_u, facing down), windows (in
// their wall, facing into the room), floor, table and pendant lamps (a disc just under the
// shade, facing down).
enum class LightShape { Rectangle, Disc };
enum class LightKind { CeilingLamp, Window, FloorLamp, TableLamp, Pendant };
const char* to_string(LightKind k);
struct AreaLight {
  LightKind kind = LightKind::CeilingLamp;
  LightShape shape = LightShape::Rectangle;
  Eigen::Vector3d centre{0, 0, 0};
  Eigen::Vector3d half_u{0.1, 0, 0}, half_v{0, 0, 0.1};  // half extents; disc: the two radii
  Eigen::Vector3d normal{0, 1, 0};                       // emitting side, unit
  Eigen::Vector3d radiance{1, 1, 1};                     // linear RGB, before the exposure
  int window = -1;                                       // index into windows, −1: a lamp
};

// Free-standing and wall-mounted objects that are not furniture boxes on the floor: label object,
// not background.
enum class PropShape { Box, Cylinder, Ellipsoid };  // cylinder: vertical axis
enum class PropKind {
  BaseCabinet, WallCabinet, Worktop, WallShelf, ShelfItem, Television, Curtain, DoorLeaf,
  PlantPot, Foliage, LampStand, LampShade, CeilingFixture  // fan parts, pendant cords
};
const char* to_string(PropKind k);
struct Prop {
  PropKind kind = PropKind::BaseCabinet;
  PropShape shape = PropShape::Box;
  AxisBox box;  // box; cylinder and ellipsoid: the bounding box (cylinder: circular, x and z equal)
  Eigen::Vector3d albedo{0.5, 0.5, 0.5};
  bool wood_grain = false;
  double gloss = 0.0;  // 0 matte .. 1 glossy (a specular highlight of the lights)
  double emission = 0.0;  // lamp shades glow with this fraction of the lamps' radiance
  uint32_t pattern_seed = 0;
  // A wall shelf and the items on it form a group: props [this, group_end) lie inside group_box,
  // so a ray that misses that box skips them all (−1: no group).
  int group_end = -1;
  AxisBox group_box;
};

// A floor region painted with a rug's pattern (zero thickness: the floor stays the floor).
struct Rug {
  Eigen::Vector2d lo{0, 0}, hi{0, 0};  // camera frame (x_c, z_c)
  Eigen::Vector3d albedo{0.5, 0.2, 0.2}, accent{0.8, 0.7, 0.5};
  int pattern = 0;                     // 0 border, 1 stripes, 2 checks
  uint32_t pattern_seed = 0;
};

enum class WallFinish { Paint, Wallpaper, Brick, Concrete };
const char* to_string(WallFinish f);

struct RealisticLook {
  WallFinish wall_finish = WallFinish::Paint;
  Eigen::Vector3d wallpaper_accent{0.6, 0.6, 0.6};
  double wallpaper_scale = 0.2;
  double dirt = 0.0;            // darkening of the walls' lowest 0.5 m
  double floor_gloss = 0.0;     // 0 matte .. 1 polished
  double ambient = 0.4;         // indirect light as a fraction of the mean direct irradiance
  double exposure_bias = 1.0;   // × the automatic exposure
  Eigen::Vector3d sky_radiance{3.0, 3.2, 3.6};  // windows' outdoor light (relative)
  Eigen::Vector3d lamp_radiance{20, 18, 15};
  bool lamps_on = true;         // off: the lamps are drawn but do not glow (daylight rooms)
  // Direct sunlight through the windows (sharp patches on the floor and walls); 0: overcast.
  Eigen::Vector3d to_sun{0.0, -1.0, 0.0};  // unit, camera frame (y down: to_sun.y < 0)
  double sun_irradiance = 0.0;             // × sky_radiance, on a surface facing the sun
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
  SynthStyle style = SynthStyle::Plain;
  std::vector<Window> windows;
  std::vector<ClosedDoor> doors;
  std::vector<WallArt> art;
  std::vector<AreaLight> lights;
  std::vector<Prop> props;
  std::vector<Rug> rugs;
  RealisticLook look;
};

}  // namespace pagc::synth
