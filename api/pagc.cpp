#include "api/pagc.h"

#include <chrono>
#include <cmath>

#include "api/model_input.h"
#include "base/elapsed.h"
#include "network/pagcnet_runtime.h"

namespace pagc {
namespace {

using Clock = SteadyClock;

std::vector<float> sigmoid(const std::vector<float>& z) {
  std::vector<float> p(z.size());
  for (size_t i = 0; i < z.size(); ++i) p[i] = static_cast<float>(1.0 / (1.0 + std::exp(-double(z[i]))));
  return p;
}

}  // namespace

Engine::Engine(const EngineOptions& options) {
  ContextOptions co;
  co.device = options.device;
  co.validation = options.validation;
  co.quiet = options.quiet;
  co.limits_profile = options.limits_profile;
  ctx_ = std::make_unique<Context>(co);
}
Engine::~Engine() = default;
const DeviceCaps& Engine::device() const { return ctx_->caps(); }
std::vector<DeviceSummary> Engine::list_devices() { return Context::list_devices(); }

Model::Model(Engine& engine, const std::string& path, const ModelLoadOptions& options)
    : options_(options), path_(path), engine_(&engine), model_(PagcnetRuntime::from_file(engine.context(), path)) {
  prepare();
}

Model::Model(Engine& engine, const ModelConfig& config, uint64_t seed, const ModelLoadOptions& options)
    : options_(options), engine_(&engine), model_(PagcnetRuntime::seeded(engine.context(), config, seed)) {
  prepare();
}

Model::~Model() = default;

void Model::prepare() {
  ModelOptions mo;
  mo.profile = options_.profile;
  mo.fusion_options.mode = options_.mode;
  mo.fusion_options.background = options_.background;
  mo.fusion_options.decode = options_.decode;
  if (options_.corner_threshold) {
    const double t = *options_.corner_threshold;
    if (!(t >= 0 && t < 1))
      throw Error(ErrorKind::InvalidArgument, "corner threshold " + std::to_string(t) + " is not in [0, 1)");
    corner_threshold_ = t;
    corner_threshold_source_ = "option";
  } else {
    corner_threshold_ = options_.decode.min_peak_general;
    corner_threshold_source_ = "default";
  }
  mo.fusion_options.decode.min_peak_general = corner_threshold_;
  const ModelCalibration& cal = model_->calibration();
  if (options_.fusion_weight_max) {
    const double w = *options_.fusion_weight_max;
    if (!(w > 0 && w <= 1))
      throw Error(ErrorKind::InvalidArgument, "fusion weight max " + std::to_string(w) + " is not in (0, 1]");
    fusion_weight_max_ = w;
    fusion_weight_max_source_ = "option";
  } else if (cal.fusion_weight_max) {
    fusion_weight_max_ = *cal.fusion_weight_max;
    fusion_weight_max_source_ = "model";
  } else {
    fusion_weight_max_ = options_.background.w_max;
    fusion_weight_max_source_ = "default";
  }
  mo.fusion_options.background.w_max = fusion_weight_max_;
  model_->prepare(options_.input_height, mo);
}

const ModelConfig& Model::config() const { return model_->config(); }
int Model::input_height() const { return model_->input_height(); }
uint64_t Model::flops() const { return model_->flops(); }
uint64_t Model::device_bytes() const { return model_->device_bytes(); }
const ModelCalibration& Model::calibration() const { return model_->calibration(); }
uint64_t Model::parameters() const { return model_->host_weights().parameter_count(); }

Result Model::run(const std::string& image_path) { return run(load_panorama(image_path, options_.image)); }

Result Model::run(const RgbImage& image) {
  std::lock_guard<std::mutex> lock(mutex_);  // one inference at a time per Model
  const auto t0 = Clock::now();
  const int H = input_height(), W = 2 * H;
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != size_t(image.width) * image.height * 3)
    throw Error(ErrorKind::InvalidArgument, "image: " + std::to_string(image.width) + "x" +
                                                std::to_string(image.height) + " with " +
                                                std::to_string(image.rgb.size()) + " bytes is not 8-bit RGB");
  const RgbImage& sized = (image.width == W && image.height == H) ? image : resize_rgb(image, W, H);
  const std::vector<float> input = normalise_rgb(sized, config().input_norm);
  Result r;
  r.timings.preprocess_ms = ms_since(t0);
  const auto t1 = Clock::now();
  NetworkOutputs out = model_->run(input);
  const double run_ms = ms_since(t1);
  r.timings.gpu_ms = out.gpu_ms;
  if (out.fusion) r.timings.geometry_ms = out.fusion->second_pass_ms;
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
  if (!out.layout.empty()) {
    LayoutResult l;
    l.corner_logit.assign(out.layout.begin(), out.layout.begin() + W);
    l.phi_ceil.assign(out.layout.begin() + W, out.layout.begin() + 2 * W);
    l.phi_floor.assign(out.layout.begin() + 2 * W, out.layout.end());
    if (out.fusion) l.decoded = out.fusion->decoded;
    r.layout = std::move(l);
  }
  if (out.fusion) {
    RoomFusionResult& f = *out.fusion;
    r.fused_depth = std::move(f.fused_depth);
    r.background_depth = std::move(f.background_depth);
    r.background_valid = std::move(f.valid);
    r.fusion_weight = std::move(f.weight);
    r.camera_height = f.room.h_c;
    r.ceiling_distance = f.room.h_u;
    r.geometric_camera_height = f.room.h_geo;
    r.geometric_ceiling_distance = f.room.h_u_geo;
    r.kappa = f.room.kappa;
    r.columns_used = f.room.valid_columns;
    r.height_source = f.room.height_source;
    r.ceiling_source = f.room.ceiling_source;
    r.used_polygon = f.used_polygon;
  } else {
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
  if (options_.profile) r.dispatches = model_->recording().records();
  r.timings.total_ms = ms_since(t0);
  return r;
}

}  // namespace pagc
