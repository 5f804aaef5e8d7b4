#pragma once
// meta.json's account of the realistic style's elements (lights, windows, doors, wall art, props,
// rugs, the look), camera frame like the furniture; the plain style writes none of it.
#include <nlohmann/json.hpp>

#include "synth/synth_scene.h"

namespace pagc::synth {

nlohmann::ordered_json scene_dressing_json(const SynthScene& scene);

}  // namespace pagc::synth
