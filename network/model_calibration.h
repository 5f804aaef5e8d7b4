#pragma once
// Inference settings calibrated for one trained model: the `pagc.calibration` metadata JSON of its
// safetensors file, written by tools/results/calibrate_fusion.py from a tuning set that neither
// training nor the reported results use. Each setting is optional. The engine takes an explicit
// option first, then the model's calibration, then the docs/spec/GEOMETRY.md default (api/pagc.h).
//
//   {"fusion_weight_max": 0.35, "tuning_set": "pagc-synth seeds 810000-810199", ...}
//
// Only the fields below are read (`pagc info` shows them); the others (the criterion, the sweep,
// the date) are for people and ignored.
#include <optional>
#include <string>

namespace pagc {

class SafeTensors;

struct ModelCalibration {
  // w_max of docs/spec/GEOMETRY.md §5.1 (w = w_max·σ(z_bg)·[z_ir ≤ 0]·valid), in (0, 1]. The paper's fusion
  // is w_max = 1; RGCNet's tester divides by its impact factor 2.
  std::optional<double> fusion_weight_max;
  std::string tuning_set;  // where it was calibrated (free text), empty when not said
  bool empty() const { return !fusion_weight_max; }
};

// Parses the JSON text. A malformed document or a field of the wrong type or range is
// Error(BadFile) naming the field ("pagc.calibration: 'fusion_weight_max' must be in (0, 1], found 1.5").
ModelCalibration parse_calibration_json(const std::string& text);

// The file's pagc.calibration, or an empty calibration when the file has none. Errors name the
// file: "safetensors 'm.safetensors': pagc.calibration: ...".
ModelCalibration load_model_calibration(const SafeTensors& st);

// The pagc.calibration JSON of a calibration (the fields above only).
std::string calibration_json(const ModelCalibration& calibration);

}  // namespace pagc
