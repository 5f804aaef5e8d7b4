#pragma once
// Random indoor rooms, deterministic by seed (docs/SYNTH.md gives the distributions).
//
// Seed contract: generate_room(seed, options) draws every number from one SplitMix64 stream
// (synth_rng.h) in a fixed order, using only integer arithmetic and IEEE +,−,×,÷ on the draws,
// so the room (shape, sizes, positions, colours) is the same on every platform. Only the light
// direction goes through sin/cos. Any change to the draws or their order is a new generator
// version (kSynthGeneratorVersion, written into meta.json); tests/test_synth_generator.cpp pins
// a few seeds so that an accidental change shows.
#include <array>
#include <cstdint>

#include "synth/synth_scene.h"

namespace pagc::synth {

// The plain style's version (its rooms are those of pagc-synth/1 bit for bit); the realistic
// style adds stages of its own and is pagc-synth/2. meta.json names the version of its style.
inline constexpr const char* kSynthGeneratorVersion = "pagc-synth/1";
inline constexpr const char* kSynthRealisticGeneratorVersion = "pagc-synth/2";
const char* generator_version(SynthStyle style);

struct RoomGeneratorOptions {
  double room_height_min = 2.3, room_height_max = 3.2;      // floor to ceiling, metres
  double camera_height_min = 1.2, camera_height_max = 1.8;  // camera above the floor
  double camera_wall_clearance = 0.3;    // camera to the nearest wall (floor-plan distance)
  double camera_object_clearance = 0.3;  // camera to furniture and pilaster footprints
  // Box, L, T, U, S, Complex (10 or 12 corners)
  std::array<double, 6> shape_weights = {0.30, 0.22, 0.12, 0.12, 0.09, 0.15};
  bool openings = true, structures = true, furniture = true;
  int max_furniture = 7;  // pieces drawn uniformly from 0..max_furniture (placement may drop some)
  // realistic: the plain room plus windows, doors, lamps, props and the look (room_dressing.h).
  // The library keeps plain as its default so that the tests and tools that render rooms for
  // other purposes (alignment, vanishing points, benchmarks) keep their exact inputs; pagc-synth
  // defaults to realistic.
  SynthStyle style = SynthStyle::Plain;
};

// Throws pagc::Error(InvalidArgument) on inconsistent options (a range with min > max, heights
// that leave no ceiling above the camera, negative weights).
SynthScene generate_room(uint64_t seed, const RoomGeneratorOptions& options = {});

}  // namespace pagc::synth
