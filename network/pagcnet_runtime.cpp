#include "network/pagcnet_runtime.h"

#include <chrono>

#include "base/error.h"
#include "base/log.h"
#include "network/check_run.h"
#include "network/weights/safetensors.h"
#include "network/weights/seeded_weights.h"

namespace pagc {

std::unique_ptr<PagcnetRuntime> PagcnetRuntime::from_file(Context& ctx, const std::string& path) {
  auto st = SafeTensors::open(path);
  std::vector<std::string> warnings;
  ModelConfig cfg = load_model_config(st, &warnings);
  for (const auto& w : warnings) log_warning(path + ": " + w);
  ModelCalibration calibration = load_model_calibration(st);
  auto reload = [path] { return HostWeights::from_safetensors(SafeTensors::open(path)); };
  return std::make_unique<PagcnetRuntime>(ctx, cfg, HostWeights::from_safetensors(st), std::move(calibration),
                                          reload);
}

std::unique_ptr<PagcnetRuntime> PagcnetRuntime::seeded(Context& ctx, const ModelConfig& config, uint64_t seed) {
  validate(config);
  auto reload = [config, seed] { return seeded_weights(config, seed); };
  return std::make_unique<PagcnetRuntime>(ctx, config, seeded_weights(config, seed), ModelCalibration{}, reload);
}

PagcnetRuntime::PagcnetRuntime(Context& ctx, ModelConfig config, HostWeights weights, ModelCalibration calibration,
                               std::function<HostWeights()> reload)
    : ctx_(ctx), config_(std::move(config)), host_(std::move(weights)), reload_(std::move(reload)),
      parameters_(host_.parameter_count()), calibration_(std::move(calibration)), device_(ctx),
      activations_(ctx, "activations", VkDeviceSize(64) << 20) {}

const HostWeights& PagcnetRuntime::host_weights() {
  if (host_released_) {
    // The file may have changed since: the same names and shapes are required of it.
    host_ = reload_();
    host_released_ = false;
    if (host_.parameter_count() != parameters_)
      throw Error(ErrorKind::BadFile, "the model's weights changed on disk since it was loaded (" +
                                          std::to_string(host_.parameter_count()) + " parameters, was " +
                                          std::to_string(parameters_) + "); load it again");
  }
  return host_;
}

PagcnetRuntime::~PagcnetRuntime() {
  recording_.reset();
  fusion_.reset();
  if (graph_) graph_->graph.release(activations_);
}

void PagcnetRuntime::prepare(int H, const ModelOptions& options) {
  if (H == 0) H = config_.img_h;
  recording_.reset();
  fusion_.reset();
  if (graph_) graph_->graph.release(activations_);
  graph_.reset();
  GraphOptions go;
  go.keep_stages = options.keep_stages;
  auto g = build_pagcnet_graph(ctx_, config_, host_weights(), device_, H, go);
  std::unique_ptr<RoomFusion> fusion;
  if (options.fusion && g->layout >= 0) fusion = std::make_unique<RoomFusion>(ctx_, *g, options.fusion_options);
  g->graph.allocate(activations_);
  if (fusion) fusion->record_second_pass(options.profile);
  auto rec = std::make_unique<Recording>(ctx_, RecordingOptions{options.profile});
  g->graph.record(*rec);
  rec->finish();
  graph_ = std::move(g);
  fusion_ = std::move(fusion);
  recording_ = std::move(rec);
  if (!options.keep_host_weights && reload_ && check_level_from_env() <= 0) {
    host_ = HostWeights{};  // the device has them (and check mode re-reads them)
    host_released_ = true;
  }
}

NetworkOutputs PagcnetRuntime::run(const std::vector<float>& input) {
  if (!graph_) prepare();
  const int H = graph_->H, W = graph_->W;
  if (input.size() != static_cast<size_t>(H) * W * 3)
    throw Error(ErrorKind::InvalidArgument, "model input must be " + std::to_string(H) + "x" + std::to_string(W) +
                                                "x3 floats, got " + std::to_string(input.size()));
  const Graph& g = graph_->graph;
  upload(ctx_, g.tensor(graph_->input), input);
  const auto t0 = std::chrono::steady_clock::now();
  submit_graph();
  const auto t1 = std::chrono::steady_clock::now();
  NetworkOutputs out;
  out.H = H;
  out.W = W;
  out.gpu_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  out.depth = download(ctx_, g.tensor(graph_->depth));
  if (graph_->seg_bg >= 0) {
    out.seg_bg = download(ctx_, g.tensor(graph_->seg_bg));
    out.seg_ir = download(ctx_, g.tensor(graph_->seg_ir));
  }
  if (graph_->layout >= 0) {
    const auto wc = download(ctx_, g.tensor(graph_->layout));  // {W, 3}
    out.layout.resize(3 * static_cast<size_t>(W));
    for (int x = 0; x < W; ++x)
      for (int c = 0; c < 3; ++c) out.layout[c * W + x] = wc[x * 3 + c];
  }
  if (graph_->pose >= 0) {
    const auto p = download(ctx_, g.tensor(graph_->pose));
    out.has_pose = true;
    out.pose = {p[0], p[1]};
  }
  if (fusion_) out.room = fusion_->finish(out.layout, out.fusion.emplace());
  return out;
}

std::vector<float> PagcnetRuntime::stage(const std::string& name) const {
  if (!graph_) throw Error(ErrorKind::InvalidArgument, "model not prepared");
  auto it = graph_->stages.find(name);
  if (it == graph_->stages.end())
    throw Error(ErrorKind::InvalidArgument, "no stage '" + name + "' (prepare with keep_stages)");
  return download(ctx_, graph_->graph.tensor(it->second));
}

std::vector<std::string> PagcnetRuntime::stage_names() const {
  std::vector<std::string> names;
  if (graph_)
    for (const auto& [k, v] : graph_->stages) names.push_back(k);
  return names;
}

// ---- check mode ----

CheckReport PagcnetRuntime::run_checked(const std::vector<float>& input, const CheckOptions& options,
                                      NetworkOutputs* outputs) {
  struct Reset {
    const CheckOptions*& p;
    ~Reset() { p = nullptr; }
  } reset{check_request_};
  check_request_ = &options;
  check_report_ = {};
  host_weights();  // the nodes' CPU references read them
  NetworkOutputs out = run(input);
  if (outputs) *outputs = std::move(out);
  return std::move(check_report_);
}

void PagcnetRuntime::submit_graph() {
  const int level = check_request_ ? 0 : check_level_from_env();
  if (!check_request_ && level <= 0) {
    recording_->submit();
    return;
  }
  check_report_ = check_graph(ctx_, graph_->graph, check_request_ ? *check_request_ : check_options_from_env());
  if (check_request_) return;
  if (level >= 2) log_info("check mode, per node:\n" + check_report_.table());
  log_info(check_report_.summary());
  if (!check_report_.ok()) throw Error(ErrorKind::Internal, check_report_.failure_message());
}

}  // namespace pagc
