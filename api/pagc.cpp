#include "api/pagc.h"

#include <chrono>
#include <cmath>

#include <mutex>

#include "api/internal/pagc_internal.h"
#include "api/model_input.h"
#include "base/elapsed.h"
#include "engine/validation.h"
#include "network/pagcnet_runtime.h"
#include "panorama/result_layout.h"

namespace pagc {
namespace {

using Clock = SteadyClock;

std::vector<float> sigmoid(const std::vector<float>& z) {
  std::vector<float> p(z.size());
  for (size_t i = 0; i < z.size(); ++i) p[i] = static_cast<float>(1.0 / (1.0 + std::exp(-double(z[i]))));
  return p;
}

}  // namespace

struct Engine::Impl {
  std::unique_ptr<Context> ctx;
};

struct Model::Impl {
  ModelLoadOptions options;
  std::string path;
  const Engine* engine = nullptr;
  double corner_threshold = 0;
  std::string corner_threshold_source;
  double fusion_weight_max = 1;
  std::string fusion_weight_max_source;
  std::unique_ptr<PagcnetRuntime> runtime;
  std::mutex mutex;

  void prepare();
  Result run(const RgbImage& image);
};

// The one place that opens the pimpls, for api/internal/pagc_internal.h.
struct internal::Access {
  static Context& context(const Engine& e) { return *e.impl_->ctx; }
  static const Model::Impl& impl(const Model& m) { return *m.impl_; }
};

Context& internal::context(Engine& engine) { return Access::context(engine); }
const DeviceCaps& internal::device_caps(const Engine& engine) { return Access::context(engine).caps(); }
const DeviceCaps& internal::device_caps(const Model& model) { return device_caps(*Access::impl(model).engine); }
const Engine& internal::engine(const Model& model) { return *Access::impl(model).engine; }
const ModelConfig& internal::config(const Model& model) { return Access::impl(model).runtime->config(); }
const ModelCalibration& internal::calibration(const Model& model) {
  return Access::impl(model).runtime->calibration();
}

ValidationCounts validation_counts() {
  const validation::Counts c = validation::counts();
  return {c.errors, c.warnings};
}

Engine::Engine(const EngineOptions& options) {
  ContextOptions co;
  co.device = options.device;
  co.validation = options.validation;
  co.quiet = options.quiet;
  co.limits_profile = options.limits_profile;
  co.kernels = options.kernels;
  co.precision = options.precision;
  impl_ = std::make_unique<Impl>();
  impl_->ctx = std::make_unique<Context>(co);
}
Engine::~Engine() = default;
const std::string& Engine::device_name() const { return impl_->ctx->caps().name; }
bool Engine::validation_enabled() const { return impl_->ctx->validation_enabled(); }
std::string Engine::kernels() const { return to_string(impl_->ctx->kernel_preference()); }
std::string Engine::precision() const { return to_string(impl_->ctx->storage_type()); }

Model::Model(Engine& engine, const std::string& path, const ModelLoadOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->path = path;
  impl_->engine = &engine;
  impl_->runtime = PagcnetRuntime::from_file(internal::context(engine), path);
  impl_->prepare();
}

Model::Model(Engine& engine, const ModelConfig& config, uint64_t seed, const ModelLoadOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->engine = &engine;
  impl_->runtime = PagcnetRuntime::seeded(internal::context(engine), config, seed);
  impl_->prepare();
}

Model::~Model() = default;

void Model::Impl::prepare() {
  ModelOptions mo;
  mo.profile = options.profile;
  mo.fusion_options.mode = options.mode;
  mo.fusion_options.background = options.background;
  mo.fusion_options.decode = options.decode;
  if (options.corner_threshold) {
    const double t = *options.corner_threshold;
    if (!(t >= 0 && t < 1))
      throw Error(ErrorKind::InvalidArgument, "corner threshold " + std::to_string(t) + " is not in [0, 1)");
    corner_threshold = t;
    corner_threshold_source = "option";
  } else {
    corner_threshold = options.decode.min_peak_general;
    corner_threshold_source = "default";
  }
  mo.fusion_options.decode.min_peak_general = corner_threshold;
  const double window = options.decode.peak_window_fraction;
  if (!(window > 0 && window <= 0.5))
    throw Error(ErrorKind::InvalidArgument, "corner window " + std::to_string(window) + " is not in (0, 0.5]");
  const ModelCalibration& cal = runtime->calibration();
  if (options.fusion_weight_max) {
    const double w = *options.fusion_weight_max;
    if (!(w > 0 && w <= 1))
      throw Error(ErrorKind::InvalidArgument, "fusion weight max " + std::to_string(w) + " is not in (0, 1]");
    fusion_weight_max = w;
    fusion_weight_max_source = "option";
  } else if (cal.fusion_weight_max) {
    fusion_weight_max = *cal.fusion_weight_max;
    fusion_weight_max_source = "model";
  } else {
    fusion_weight_max = options.background.w_max;
    fusion_weight_max_source = "default";
  }
  mo.fusion_options.background.w_max = fusion_weight_max;
  runtime->prepare(options.input_height, mo);
}

int Model::input_height() const { return impl_->runtime->input_height(); }
uint64_t Model::flops() const { return impl_->runtime->flops(); }
uint64_t Model::device_bytes() const { return impl_->runtime->device_bytes(); }
uint64_t Model::weight_bytes() const { return impl_->runtime->weight_bytes(); }
uint64_t Model::activation_bytes() const { return impl_->runtime->activation_bytes(); }
uint64_t Model::parameters() const { return impl_->runtime->parameter_count(); }
const ModelLoadOptions& Model::options() const { return impl_->options; }
const std::string& Model::path() const { return impl_->path; }
double Model::corner_threshold() const { return impl_->corner_threshold; }
const std::string& Model::corner_threshold_source() const { return impl_->corner_threshold_source; }
double Model::fusion_weight_max() const { return impl_->fusion_weight_max; }
const std::string& Model::fusion_weight_max_source() const { return impl_->fusion_weight_max_source; }

Result Model::run(const std::string& image_path) { return run(load_panorama(image_path, impl_->options.image)); }
Result Model::run(const RgbImage& image) { return impl_->run(image); }

Result Model::Impl::run(const RgbImage& image) {
  std::lock_guard<std::mutex> lock(mutex);  // one inference at a time per Model
  const auto t0 = Clock::now();
  const int H = runtime->input_height(), W = 2 * H;
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != size_t(image.width) * image.height * 3)
    throw Error(ErrorKind::InvalidArgument, "image: " + std::to_string(image.width) + "x" +
                                                std::to_string(image.height) + " with " +
                                                std::to_string(image.rgb.size()) + " bytes is not 8-bit RGB");
  const RgbImage& sized = (image.width == W && image.height == H) ? image : resize_rgb(image, W, H);
  const std::vector<float> input = normalise_rgb(sized, runtime->config().input_norm);
  const double preprocess_ms = ms_since(t0);
  const auto t1 = Clock::now();
  NetworkOutputs out = runtime->run(input);
  const double run_ms = ms_since(t1);
  // The GPU stage filled the fusion part of the Result (network/room_fusion.h); the network's
  // own outputs and the timings complete it.
  const bool fused = out.fusion.has_value();
  Result r = fused ? std::move(*out.fusion) : Result{};
  r.timings.preprocess_ms = preprocess_ms;
  r.timings.gpu_ms = out.gpu_ms;
  r.timings.download_ms = std::max(0.0, run_ms - out.gpu_ms - r.timings.geometry_ms);
  r.height = H;
  r.width = W;
  r.predicted_depth = std::move(out.depth);
  if (!out.seg_bg.empty()) {
    r.background_prob = sigmoid(out.seg_bg);
    r.irregular_prob = sigmoid(out.seg_ir);
  }
  if (out.has_pose) {
    r.pose_camera_height = out.pose[0];
    r.pose_ceiling_distance = out.pose[1];
  }
  if (!fused) {  // no PA-BDR: D_f is D_p, the heights are the pose decoder's
    if (!out.layout.empty()) r.layout = layout_channels(out.layout, W);
    r.fused_depth = r.predicted_depth;
    r.fusion_weight.assign(r.predicted_depth.size(), 0.0f);
    if (r.pose_camera_height) {
      r.camera_height = *r.pose_camera_height;
      r.height_source = geometry::HeightSource::PoseOnly;
    }
    if (r.pose_ceiling_distance) {
      r.ceiling_distance = *r.pose_ceiling_distance;
      r.ceiling_source = geometry::CeilingSource::Pose;
    }
  }
  if (options.profile) r.dispatches = runtime->recording().records();
  r.timings.total_ms = ms_since(t0);
  return r;
}

}  // namespace pagc
