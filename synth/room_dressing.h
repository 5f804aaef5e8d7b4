#pragma once
// The realistic style's additions to a generated room (pagc-synth/2, docs/SYNTH.md): windows,
// closed doors and open door leaves, wall art, ceiling lamps, props (kitchen run, wall shelves
// with clutter, television, curtains, plants, floor and table lamps, ceiling fans and pendants), rugs and the look (wall finish, gloss,
// indirect light, exposure bias). Every stage draws from its own SplitMix64 stream (synth_rng.h
// stage_stream, tags 9..13), so the plain room's draws are untouched and a plain scene plus
// dress_room is the realistic scene.
#include <cstdint>

#include "synth/synth_scene.h"

namespace pagc::synth {

void dress_room(SynthScene& scene, uint64_t seed);

}  // namespace pagc::synth
