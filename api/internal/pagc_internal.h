#pragma once
// The library's side of api/pagc.h, for pagc's own code (api/, tools/, tests): what an Engine and
// a Model hold (a Context, a PagcnetRuntime) and the engine/network types the public header keeps
// out. Not installed: it includes the engine's Vulkan headers and the network.
#include "api/pagc.h"
#include "engine/context.h"
#include "network/model_calibration.h"
#include "network/model_config.h"

namespace pagc::internal {

Context& context(Engine& engine);
const DeviceCaps& device_caps(const Engine& engine);
const DeviceCaps& device_caps(const Model& model);  // of the Engine the model was loaded on
const Engine& engine(const Model& model);           // the Engine the model was loaded on
const ModelConfig& config(const Model& model);
// The file's pagc.calibration (empty for seeded weights and files without one).
const ModelCalibration& calibration(const Model& model);

}  // namespace pagc::internal
