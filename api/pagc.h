#pragma once
// The pagc C++ API for applications (the one header to include):
//
//   pagc::Engine engine;                                   // a Vulkan device
//   pagc::Model model(engine, "pagcnet.safetensors");      // weights uploaded, graph recorded
//   pagc::Result r = model.run(pagc::load_panorama("room.jpg"));
//   r.fused_depth  // H×W metres;  r.camera_height, r.layout.corners, r.timings ...
//
// Threads: an Engine may be shared by any number of Models and threads. A Model runs one
// inference at a time: concurrent run() calls on one Model are serialised by its own lock (safe,
// not parallel); use one Model per thread to run in parallel. Results are plain values.
// Errors are pagc::Error (base/error.h) with one line naming the problem.
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "engine/context.h"
#include "base/error.h"
#include "panorama/geometry/layout_decode.h"
#include "panorama/image_input.h"
#include "network/model_calibration.h"
#include "network/model_config.h"
#include "network/room_fusion.h"

namespace pagc {

class PagcnetRuntime;

struct EngineOptions {
  std::string device;   // index or name substring; empty: $PAGC_DEVICE, else the best device
  int validation = -1;  // -1: $PAGC_VALIDATION; 0 off; 1 on (Khronos validation layer)
  bool quiet = true;    // no device banner on stderr
  // Clamp the device's limits to a profile ("vulkan-min", docs/PORTABILITY.md); empty:
  // $PAGC_DEVICE_LIMITS, "none": the driver's own limits.
  std::string limits_profile;
};

class Engine {
 public:
  explicit Engine(const EngineOptions& options = {});
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  const DeviceCaps& device() const;
  static std::vector<DeviceSummary> list_devices();
  Context& context() { return *ctx_; }

 private:
  std::unique_ptr<Context> ctx_;
};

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

struct Timings {
  double preprocess_ms = 0;   // resize + normalise on the host
  double upload_ms = 0, gpu_ms = 0, download_ms = 0;  // gpu: the command buffer, submit to fence
  double geometry_ms = 0;     // manhattan: host decoding + the second submission
  double total_ms = 0;
};

struct LayoutResult {
  std::vector<float> corner_logit, phi_ceil, phi_floor;  // per column (W), radians
  geometry::LayoutDecodeResult decoded;                  // corners (HorizonNet cor_id order), polygon
};

struct Result {
  int height = 0, width = 0;
  std::vector<float> predicted_depth;   // D_p, metres
  std::vector<float> fused_depth;       // D_f = w·D_b + (1 − w)·D_p (D_p without the layout decoder)
  std::vector<float> background_depth;  // D_b (empty without the layout decoder)
  std::vector<float> background_valid;  // 0/1
  std::vector<float> fusion_weight;     // w
  std::vector<float> background_prob, irregular_prob;  // σ(z_bg), σ(z_ir); empty without the region decoder
  std::optional<LayoutResult> layout;
  // Camera height h_c and its parts (PA-BDR), ceiling distance h_u; NaN when undefined.
  double camera_height = NAN, ceiling_distance = NAN;
  std::optional<double> pose_camera_height, pose_ceiling_distance;  // ĥ_c, ĥ_u
  std::optional<double> geometric_camera_height;                   // h_geo
  std::optional<double> geometric_ceiling_distance;                 // depth-based h_u (CeilingMode::DepthBased)
  std::optional<double> kappa;                                      // h_u / h_c from the layout
  int columns_used = 0;                                             // |V|
  geometry::HeightSource height_source = geometry::HeightSource::None;
  geometry::CeilingSource ceiling_source = geometry::CeilingSource::None;
  bool used_polygon = false;  // manhattan mode with a valid polygon
  Timings timings;
  std::vector<DispatchRecord> dispatches;  // with ModelLoadOptions::profile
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

  const ModelConfig& config() const;
  int input_height() const;
  int input_width() const { return 2 * input_height(); }
  uint64_t flops() const;
  uint64_t parameters() const;
  uint64_t device_bytes() const;  // weights + planned activations
  const ModelLoadOptions& options() const { return options_; }
  const std::string& path() const { return path_; }  // the weights file; empty for seeded weights
  const DeviceCaps& device() const { return engine_->device(); }
  // The corner-peak threshold the layout decoding uses, and where it came from: "option"
  // (ModelLoadOptions::corner_threshold) or "default".
  double corner_threshold() const { return corner_threshold_; }
  const std::string& corner_threshold_source() const { return corner_threshold_source_; }
  // The fusion weight's cap w_max in use, and where it came from: "option"
  // (ModelLoadOptions::fusion_weight_max), "model" (the file's pagc.calibration) or "default".
  double fusion_weight_max() const { return fusion_weight_max_; }
  const std::string& fusion_weight_max_source() const { return fusion_weight_max_source_; }
  // The file's pagc.calibration (empty for seeded weights and files without one).
  const ModelCalibration& calibration() const;

 private:
  void prepare();
  ModelLoadOptions options_;
  std::string path_;
  const Engine* engine_;
  double corner_threshold_ = 0;
  std::string corner_threshold_source_;
  double fusion_weight_max_ = 1;
  std::string fusion_weight_max_source_;
  std::unique_ptr<PagcnetRuntime> model_;
  std::mutex mutex_;
};

}  // namespace pagc
