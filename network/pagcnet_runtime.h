#pragma once
// A loaded PAGCNet: weights uploaded once, and for one input size a graph recorded into a single
// command buffer that every run() re-submits. One model runs one inference at a time (it owns one
// set of activations); use one model per thread, sharing the Context.
#include <array>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/arena.h"
#include "engine/context.h"
#include "engine/recording.h"
#include "network/check_run.h"
#include "network/model_calibration.h"
#include "network/model_config.h"
#include "network/pagcnet_graph.h"
#include "network/room_fusion.h"
#include "network/weights/weight_store.h"
#include "panorama/result.h"

namespace pagc {

struct NetworkOutputs {
  int H = 0, W = 0;
  std::vector<float> depth;           // H×W, D_p in metres
  std::vector<float> seg_bg, seg_ir;  // H×W logits (empty without the region decoder)
  std::vector<float> layout;          // 3×W: corner logit, φ_c, φ_f (empty without layout)
  bool has_pose = false;
  std::array<float, 2> pose = {0, 0};  // ĥ_c, ĥ_u
  double gpu_ms = 0;                   // submit-to-fence wall time of the command buffer
  // PA-BDR + FMG + fusion, read back by the GPU stage straight into the Result that Model::run
  // completes and returns (RoomFusion::finish lists the fields it fills); absent without the
  // layout decoder or with ModelOptions::fusion off, where D_f is D_p.
  std::optional<Result> fusion;
  // The same stage's scalars buffer as read, per-column parts included (the tests compare it).
  std::optional<geometry::BackgroundDepthScalars> room;
  const std::vector<float>& fused_depth() const { return fusion ? fusion->fused_depth : depth; }
};

struct ModelOptions {
  bool keep_stages = false;  // every stage tensor readable after run() (debug, golden tests)
  bool profile = false;      // timestamps around every dispatch
  bool fusion = true;        // run PA-BDR/FMG/fusion when the model has a layout decoder
  RoomFusionOptions fusion_options;
  // Keep the host copy of the weights after prepare. Off, it is freed once the device has them
  // (the weights' size in RSS) and read again from its source (the file, or the seed) when
  // check mode or another prepare() needs it. Kept anyway under $PAGC_CHECK.
  bool keep_host_weights = false;
};

class PagcnetRuntime {
 public:
  // Reads and checks a safetensors file (config, names, shapes, dtypes, finite values).
  static std::unique_ptr<PagcnetRuntime> from_file(Context& ctx, const std::string& path);
  // The project's seeded weights for a config (docs/SEEDED_WEIGHTS.md).
  static std::unique_ptr<PagcnetRuntime> seeded(Context& ctx, const ModelConfig& config, uint64_t seed);

  // `reload` gives the same weights again (from_file, seeded); without one the host copy is kept.
  PagcnetRuntime(Context& ctx, ModelConfig config, HostWeights weights, ModelCalibration calibration = {},
                 std::function<HostWeights()> reload = {});
  ~PagcnetRuntime();

  const ModelConfig& config() const { return config_; }
  // The host copy of the weights, read again from its source if prepare() freed it.
  const HostWeights& host_weights();
  bool host_weights_resident() const { return !host_released_; }
  uint64_t parameter_count() const { return parameters_; }
  // The file's pagc.calibration (empty for seeded weights and files without one).
  const ModelCalibration& calibration() const { return calibration_; }
  // Builds, plans and records the graph for an H×2H input (default: the config's img_h).
  void prepare(int H = 0, const ModelOptions& options = {});
  bool prepared() const { return graph_ != nullptr; }
  int input_height() const { return graph_ ? graph_->H : 0; }

  // input: H×W×3 normalised RGB (panorama/image_input.h). Re-submits the recorded commands.
  NetworkOutputs run(const std::vector<float>& input_hwc);

  // After run(): a stage tensor (keep_stages), as laid out in the graph (HWC; 1-D ones L×C).
  std::vector<float> stage(const std::string& name) const;
  std::vector<std::string> stage_names() const;
  const PagcnetGraph& graph() const { return *graph_; }
  const Recording& recording() const { return *recording_; }
  // PA-BDR / FMG / fusion (null without the layout decoder or with fusion off).
  const RoomFusion* room_fusion() const { return fusion_.get(); }

  uint64_t flops() const { return graph_ ? graph_->flops : 0; }
  uint64_t weight_bytes() const { return device_.bytes(); }
  uint64_t activation_bytes() const { return graph_ ? graph_->graph.plan().total_bytes : 0; }
  // Everything this model holds in device memory.
  uint64_t device_bytes() const { return weight_bytes() + activation_bytes(); }

  // Check mode (network/check_run.h): run() with every graph node beside its CPU reference, node
  // by node. A failed check does not throw here: the report says. With $PAGC_CHECK=1 (2: also a
  // per-node table) a plain run() does the same, logs the summary (log_info) and throws on a
  // failure. NetworkOutputs::gpu_ms then is the whole check's wall time.
  CheckReport run_checked(const std::vector<float>& input_hwc, const CheckOptions& options = {},
                          NetworkOutputs* outputs = nullptr);
  // The uploaded weights (a test corrupts one to see check mode name its node).
  const DeviceWeights& device_weights() const { return device_; }

 private:
  Context& ctx_;
  ModelConfig config_;
  HostWeights host_;
  std::function<HostWeights()> reload_;
  bool host_released_ = false;
  uint64_t parameters_ = 0;
  ModelCalibration calibration_;
  DeviceWeights device_;
  Arena activations_;
  std::unique_ptr<PagcnetGraph> graph_;
  std::unique_ptr<RoomFusion> fusion_;  // refers to *graph_: destroyed before it
  std::unique_ptr<Recording> recording_;

  // Check mode: run()'s submission, the recording or the node-by-node check.
  void submit_graph();
  const CheckOptions* check_request_ = nullptr;  // set by run_checked()
  CheckReport check_report_;
};

}  // namespace pagc
