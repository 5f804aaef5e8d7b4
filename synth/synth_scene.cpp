#include "synth/synth_scene.h"

#include <algorithm>

namespace pagc::synth {

const char* to_string(RoomShape s) {
  switch (s) {
    case RoomShape::Box: return "box";
    case RoomShape::L: return "L";
    case RoomShape::T: return "T";
    case RoomShape::U: return "U";
    case RoomShape::S: return "S";
    case RoomShape::Complex: return "complex";
  }
  return "?";
}

const char* to_string(OpeningKind k) {
  switch (k) {
    case OpeningKind::Doorway: return "doorway";
    case OpeningKind::Passage: return "passage";
    case OpeningKind::Alcove: return "alcove";
    case OpeningKind::Niche: return "niche";
  }
  return "?";
}

const char* to_string(StructureKind k) {
  switch (k) {
    case StructureKind::Beam: return "beam";
    case StructureKind::Pilaster: return "pilaster";
  }
  return "?";
}

const char* to_string(FurnitureKind k) {
  switch (k) {
    case FurnitureKind::Wardrobe: return "wardrobe";
    case FurnitureKind::Shelf: return "shelf";
    case FurnitureKind::Cabinet: return "cabinet";
    case FurnitureKind::Sofa: return "sofa";
    case FurnitureKind::Bed: return "bed";
    case FurnitureKind::Desk: return "desk";
    case FurnitureKind::Table: return "table";
    case FurnitureKind::CoffeeTable: return "coffee_table";
    case FurnitureKind::Stool: return "stool";
  }
  return "?";
}

int furniture_parts(const Furniture& f, AxisBox* parts) {
  if (!f.on_legs) {
    parts[0] = f.box;
    return 1;
  }
  const Eigen::Vector3d lo = f.box.lo, hi = f.box.hi;  // y down: lo.y is the top
  const double top = std::min(0.04, 0.25 * (hi.y() - lo.y()));
  const double leg = std::clamp(0.06 * std::min(hi.x() - lo.x(), hi.z() - lo.z()), 0.03, 0.06);
  parts[0] = {lo, Eigen::Vector3d(hi.x(), lo.y() + top, hi.z())};
  int n = 1;
  for (int ix = 0; ix < 2; ++ix)
    for (int iz = 0; iz < 2; ++iz) {
      const double x0 = ix == 0 ? lo.x() : hi.x() - leg, z0 = iz == 0 ? lo.z() : hi.z() - leg;
      parts[n++] = {Eigen::Vector3d(x0, lo.y() + top, z0), Eigen::Vector3d(x0 + leg, hi.y(), z0 + leg)};
    }
  return n;
}

const char* to_string(FloorStyle s) {
  switch (s) {
    case FloorStyle::Wood: return "wood";
    case FloorStyle::Tile: return "tile";
    case FloorStyle::Carpet: return "carpet";
  }
  return "?";
}

const char* to_string(SynthStyle s) { return s == SynthStyle::Plain ? "plain" : "realistic"; }

const char* to_string(PropKind k) {
  switch (k) {
    case PropKind::BaseCabinet: return "base_cabinet";
    case PropKind::WallCabinet: return "wall_cabinet";
    case PropKind::Worktop: return "worktop";
    case PropKind::WallShelf: return "wall_shelf";
    case PropKind::ShelfItem: return "shelf_item";
    case PropKind::Television: return "television";
    case PropKind::Curtain: return "curtain";
    case PropKind::DoorLeaf: return "door_leaf";
    case PropKind::PlantPot: return "plant_pot";
    case PropKind::Foliage: return "foliage";
    case PropKind::LampStand: return "lamp_stand";
    case PropKind::LampShade: return "lamp_shade";
    case PropKind::CeilingFixture: return "ceiling_fixture";
  }
  return "?";
}

const char* to_string(LightKind k) {
  switch (k) {
    case LightKind::CeilingLamp: return "ceiling_lamp";
    case LightKind::Window: return "window";
    case LightKind::FloorLamp: return "floor_lamp";
    case LightKind::TableLamp: return "table_lamp";
    case LightKind::Pendant: return "pendant";
  }
  return "?";
}

const char* to_string(WallFinish f) {
  switch (f) {
    case WallFinish::Paint: return "paint";
    case WallFinish::Wallpaper: return "wallpaper";
    case WallFinish::Brick: return "brick";
    case WallFinish::Concrete: return "concrete";
  }
  return "?";
}

}  // namespace pagc::synth
