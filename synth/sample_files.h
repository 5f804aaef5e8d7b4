#pragma once
// The files of one synthetic sample (docs/SYNTH.md has the full description):
//   rgb.png          8-bit RGB panorama
//   depth.png        uint16 millimetres, Euclidean range (output/depth_png.h; 0 never occurs)
//   depth.npy        float32 metres, (H, W)
//   background.png   8-bit, 255 where the pixel sees wall/floor/ceiling (room, openings,
//                    structures), 0 on furniture
//   irregular.png    8-bit, 255 where docs/spec/GEOMETRY.md §5.2 marks the pixel irregular
//   labels.png       8-bit semantic class: 0 object, 1 wall, 2 floor, 3 ceiling
//   layout.txt       HorizonNet cor_id of the enclosed layout at the panorama's W×H
//   layout.json      per-column boundaries (output/layout_json.h) + HorizonNet z0/z1/uv +
//                    corners, heights and the metric floor plan
//   meta.json        seed, generator version, room type, heights, camera position, scene
//                    elements, materials, light, label statistics, and (camera phone) the
//                    simulated camera's parameters
// Every file is written atomically; meta.json is written last, so a directory with a meta.json
// is complete. Nothing time- or machine-dependent is written: one seed gives the same bytes.
#include <string>

#include <nlohmann/json.hpp>

#include "synth/synth_sample.h"

namespace pagc::synth {

nlohmann::ordered_json synth_layout_json(const SynthSample& sample);
nlohmann::ordered_json synth_meta_json(const SynthSample& sample);

// Creates `dir` (and parents) when missing. Throws pagc::Error(BadFile) naming the file on failure.
void write_synth_sample(const std::string& dir, const SynthSample& sample);

}  // namespace pagc::synth
