#pragma once
// The pagc C++ API for applications (the one header to include):
//
//   pagc::Engine engine;                                   // a Vulkan device
//   pagc::Model model(engine, "pagcnet.safetensors");      // weights uploaded, graph recorded
//   pagc::Result r = model.run(pagc::load_panorama("room.jpg"));
//   r.fused_depth  // H×W metres;  r.camera_height, r.layout->decoded.corners, r.timings ...
//
// Threads: an Engine may be shared by any number of Models and threads. A Model runs one
// inference at a time: concurrent run() calls on one Model are serialised by its own lock (safe,
// not parallel); use one Model per thread to run in parallel. Results are plain values.
// Errors are pagc::Error (base/error.h) with one line naming the problem.
//
// This header and the few it includes are the installed public API (README, "Using the
// library"): they need the C++ standard library only: no Vulkan, volk or Eigen. The engine and
// the network stay behind Engine::Impl and Model::Impl; the library's own tools reach them through
// api/internal/pagc_internal.h, which is not installed.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "panorama/geometry/background_depth_options.h"
#include "panorama/geometry/fusion_mode.h"
#include "panorama/geometry/layout_decode_options.h"
#include "panorama/image_input.h"
#include "panorama/result.h"

namespace pagc {

struct ModelConfig;  // network/model_config.h: only for the seeded-weights constructor
namespace internal {
struct Access;  // api/internal/pagc_internal.h
}

struct EngineOptions {
  std::string device;   // index or name substring; empty: $PAGC_DEVICE, else the best device
  int validation = -1;  // -1: $PAGC_VALIDATION; 0 off; 1 on (Khronos validation layer)
  bool quiet = true;    // no device banner on stderr
  // Clamp the device's limits to a profile ("vulkan-min", docs/PORTABILITY.md); empty:
  // $PAGC_DEVICE_LIMITS, "none": the driver's own limits.
  std::string limits_profile;
  // Kernel family where an op has two: "fast-start" (rolled, shared pipelines: little compile)
  // or "fast-run" (unrolled per layer shape); empty: $PAGC_KERNELS, else fast-start on CPU
  // drivers and fast-run on GPUs (docs/PERFORMANCE.md has the trade-off measured).
  std::string kernels;
  // Storage type of weights and activations in device memory: "fp32", or "fp16" (IEEE half,
  // fp32 arithmetic; needs storageBuffer16BitAccess); empty: $PAGC_PRECISION, else fp16 on GPUs
  // that have 16-bit storage and fp32 on CPU drivers (docs/PORTABILITY.md).
  std::string precision;
};

class Engine {
 public:
  explicit Engine(const EngineOptions& options = {});
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  const std::string& device_name() const;  // the chosen device, as its driver names it
  bool validation_enabled() const;         // the Khronos validation layer is on
  std::string kernels() const;             // the kernel family in use: "fast-run" or "fast-start"
  std::string precision() const;           // the tensor storage type in use: "fp32" or "fp16"

 private:
  friend struct internal::Access;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// What the Khronos validation layer reported so far, process-wide (both 0 while it is off).
struct ValidationCounts {
  uint64_t errors = 0, warnings = 0;
};
ValidationCounts validation_counts();

struct ModelLoadOptions {
  int input_height = 0;       // 0: the model's img_h (fixed when it has layout/pose decoders)
  FusionMode mode = FusionMode::Raw;
  geometry::BackgroundDepthOptions background;  // PA-BDR/fusion options (docs/spec/GEOMETRY.md defaults)
  geometry::LayoutDecodeOptions decode;
  // The corner-peak threshold of the layout decoding (HorizonNet's --min_v). nullopt:
  // decode.min_peak_general (HorizonNet's 0.05).
  std::optional<double> corner_threshold;
  // The fusion weight's cap w_max (docs/spec/GEOMETRY.md §5.1), in (0, 1]. nullopt: the model file's
  // pagc.calibration (network/model_calibration.h), else background.w_max (the paper's 1).
  std::optional<double> fusion_weight_max;
  bool profile = false;       // per-dispatch GPU timestamps (Result::dispatches)
  ImageLoadOptions image;     // for run(path)
};

class Model {
 public:
  Model(Engine& engine, const std::string& path, const ModelLoadOptions& options = {});
  // The project's seeded weights (docs/SEEDED_WEIGHTS.md) for a config: tests and benchmarks.
  Model(Engine& engine, const ModelConfig& config, uint64_t seed, const ModelLoadOptions& options = {});
  ~Model();
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  // Any 2:1 RGB image; resized (bicubic) to the model's input size.
  Result run(const RgbImage& image);
  Result run(const std::string& image_path);

  int input_height() const;
  int input_width() const { return 2 * input_height(); }
  uint64_t flops() const;
  uint64_t parameters() const;
  uint64_t device_bytes() const;      // weights + planned activations
  uint64_t weight_bytes() const;      // the weights as uploaded (in the engine's precision)
  uint64_t activation_bytes() const;  // the planned activations of one inference
  const ModelLoadOptions& options() const;
  const std::string& path() const;  // the weights file; empty for seeded weights
  // The corner-peak threshold the layout decoding uses, and where it came from: "option"
  // (ModelLoadOptions::corner_threshold) or "default".
  double corner_threshold() const;
  const std::string& corner_threshold_source() const;
  // The fusion weight's cap w_max in use, and where it came from: "option"
  // (ModelLoadOptions::fusion_weight_max), "model" (the file's pagc.calibration) or "default".
  double fusion_weight_max() const;
  const std::string& fusion_weight_max_source() const;

 private:
  friend struct internal::Access;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pagc
