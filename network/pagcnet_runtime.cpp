#include "network/pagcnet_runtime.h"

#include <chrono>

#include "base/error.h"
#include "base/log.h"
#include "network/weights/safetensors.h"
#include "network/weights/seeded_weights.h"

namespace pagc {

std::unique_ptr<PagcnetRuntime> PagcnetRuntime::from_file(Context& ctx, const std::string& path) {
  auto st = SafeTensors::open(path);
  std::vector<std::string> warnings;
  ModelConfig cfg = load_model_config(st, &warnings);
  for (const auto& w : warnings) log_warning(path + ": " + w);
  ModelCalibration calibration = load_model_calibration(st);
  return std::make_unique<PagcnetRuntime>(ctx, cfg, HostWeights::from_safetensors(st), std::move(calibration));
}

std::unique_ptr<PagcnetRuntime> PagcnetRuntime::seeded(Context& ctx, const ModelConfig& config, uint64_t seed) {
  validate(config);
  return std::make_unique<PagcnetRuntime>(ctx, config, seeded_weights(config, seed));
}

PagcnetRuntime::PagcnetRuntime(Context& ctx, ModelConfig config, HostWeights weights, ModelCalibration calibration)
    : ctx_(ctx), config_(std::move(config)), host_(std::move(weights)), calibration_(std::move(calibration)), device_(ctx),
      activations_(ctx, "activations", VkDeviceSize(64) << 20) {}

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
  auto g = build_pagcnet_graph(ctx_, config_, host_, device_, H, go);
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
  if (fusion_) out.fusion = fusion_->finish(out.layout);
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
