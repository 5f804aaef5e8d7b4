#include "api/output_files.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>

#include "api/internal/pagc_internal.h"
#include "base/elapsed.h"
#include "network/room_fusion.h"
#include "panorama/geometry/pole_mask.h"
#include "panorama/output/axis_convention.h"
#include "panorama/output/depth_mesh.h"
#include "panorama/output/depth_png.h"
#include "panorama/output/depth_preview.h"
#include "panorama/output/layout_json.h"
#include "panorama/output/layout_overlay.h"
#include "panorama/output/mask_png.h"
#include "panorama/output/mesh_obj.h"
#include "panorama/output/mesh_ply.h"
#include "panorama/output/npy_writer.h"
#include "panorama/output/png_file.h"
#include "panorama/output/point_cloud_ply.h"
#include "panorama/output/room_mesh_obj.h"
#include "panorama/result_layout.h"

namespace fs = std::filesystem;

namespace pagc {
namespace {

// What the table's writers share: the paths, the grids and what several files are made from
// (the whole-sphere depth and the mesh are computed once, when a writer first needs them).
class OutputContext {
 public:
  OutputContext(const PhotoInference& p, const OutputPlan& plan, std::vector<std::string>& warnings)
      : p(p), r(p.result), plan(plan), warnings(warnings) {}

  std::string path(const char* suffix) const { return (fs::path(plan.directory) / (plan.stem + suffix)).string(); }
  std::string name(const char* suffix) const { return plan.stem + suffix; }
  int width() const { return r.width; }
  int height() const { return r.height; }
  // The 3D files' colours: the photo's canvas on the photo's grid, else the network's input.
  const RgbImage& colour_3d() const { return p.options.original_size ? p.canvas : p.sized; }
  geometry::PoleMask pole_mask() const { return {plan.mask_zenith, plan.mask_nadir}; }
  // Default strides from the width of the grid the 3D files sample, so that a 2048×1024 output is
  // not a 2-million-point cloud: ~1024 points and ~512 mesh vertices across at most.
  int ply_stride() const { return plan.ply_stride > 0 ? plan.ply_stride : std::max(1, (colour_3d().width + 1023) / 1024); }
  int mesh_stride() const { return plan.mesh_stride > 0 ? plan.mesh_stride : std::max(2, (colour_3d().width + 511) / 512); }

  // D_f on a whole-sphere 2:1 grid: a band result goes back onto its canvas (padding NaN).
  const std::vector<float>& depth_3d() {
    if (!depth_3d_)
      depth_3d_ = p.options.original_size && p.band ? resample::band_to_canvas(r.fused_depth, *p.band, NAN) : r.fused_depth;
    return *depth_3d_;
  }
  const geometry::TriangleMesh& mesh() {
    if (!mesh_) {
      output::DepthMeshOptions mo;
      mo.stride = mesh_stride();
      mo.mask = pole_mask();
      mesh_ = output::build_depth_mesh(depth_3d(), colour_3d(), mo);
    }
    return *mesh_;
  }
  std::vector<std::string> mesh_comments() const {
    return {"pagc depth mesh of D_f: grid stride " + std::to_string(mesh_stride()) +
                ", faces across depth jumps dropped, counter-clockwise seen from the camera (normals toward it)",
            output::kAxisConvention};
  }
  output::LayoutColumns layout_columns() const {
    output::LayoutColumns cols;
    cols.height = p.options.original_size ? p.canvas.height : p.input_height;  // rows of that 2:1 grid
    cols.phi_ceil = r.layout->phi_ceil;
    cols.phi_floor = r.layout->phi_floor;
    cols.corner_logit = r.layout->corner_logit;
    return cols;
  }

  const PhotoInference& p;
  const Result& r;
  const OutputPlan& plan;
  std::vector<std::string>& warnings;

 private:
  std::optional<std::vector<float>> depth_3d_;
  std::optional<geometry::TriangleMesh> mesh_;
};

using Applies = bool (*)(const OutputContext&);
using Writer = bool (*)(OutputContext&, const std::string& path);  // false: left out, a warning says why

struct OutputEntry {
  const char* suffix;
  const char* kind;
  Applies applies;
  Writer write;
  const char* what;  // one line for `pagc infer --help` (output_file_list), with when it applies
  // A second file the writer makes beside the first (an OBJ's material, a layout's overlay).
  const char* companion_suffix = nullptr;
  const char* companion_kind = nullptr;
};

bool always(const OutputContext&) { return true; }
bool aligned(const OutputContext& c) { return c.p.aligned.has_value(); }
bool has_layout(const OutputContext& c) { return c.r.layout.has_value(); }
bool has_room(const OutputContext& c) { return c.p.room_plan.has_value(); }
bool has_regions(const OutputContext& c) { return !c.r.background_prob.empty(); }
bool raw(const OutputContext& c) { return c.plan.save_raw; }
bool raw_background(const OutputContext& c) { return raw(c) && !c.r.background_depth.empty(); }
bool raw_valid(const OutputContext& c) { return raw(c) && !c.r.background_valid.empty(); }
bool raw_weight(const OutputContext& c) { return raw(c) && !c.r.fusion_weight.empty(); }
bool raw_prob_bg(const OutputContext& c) { return raw(c) && !c.r.background_prob.empty(); }
bool raw_prob_ir(const OutputContext& c) { return raw(c) && !c.r.irregular_prob.empty(); }

template <std::vector<float> Result::*Map>
bool depth_png(OutputContext& c, const std::string& path) {
  output::write_depth_png(path, c.r.*Map, c.width(), c.height());
  return true;
}
template <std::vector<float> Result::*Map>
bool npy(OutputContext& c, const std::string& path) {
  output::write_npy_f32(path, c.r.*Map, c.width(), c.height());
  return true;
}
template <std::vector<float> Result::*Map>
bool probability_png(OutputContext& c, const std::string& path) {
  output::write_probability_png(path, c.r.*Map, c.width(), c.height());
  return true;
}

bool preview_png(OutputContext& c, const std::string& path) {
  output::DepthPreviewOptions po;
  po.max_depth_m = c.plan.preview_max;
  output::write_depth_preview_png(path, c.r.fused_depth, c.width(), c.height(), po);
  return true;
}

bool points_ply(OutputContext& c, const std::string& path) {
  output::PointCloudOptions pc;
  pc.stride = c.ply_stride();
  pc.mask = c.pole_mask();
  output::write_point_cloud_ply(path, c.depth_3d(), c.colour_3d(), pc);
  return true;
}

// The panorama as given (a partial one on its canvas): the texture of both meshes (uv are
// fractions of the whole sphere, any size fits).
bool texture_png(OutputContext& c, const std::string& path) {
  output::write_png(path, output::bgr_mat_from_rgb(c.p.canvas, "texture", path));
  return true;
}

// room.obj is in the upright frame: with --align its texture is the levelled panorama.
bool upright_png(OutputContext& c, const std::string& path) {
  output::write_png(path, output::bgr_mat_from_rgb(c.p.aligned->upright, "upright panorama", path));
  return true;
}

bool mesh_ply(OutputContext& c, const std::string& path) {
  output::write_mesh_ply(path, c.mesh(), c.mesh_comments());
  return true;
}

bool mesh_obj(OutputContext& c, const std::string& path) {
  output::write_mesh_obj(path, c.path(".mesh.mtl"), c.name(".texture.png"), c.mesh(), c.mesh_comments());
  return true;
}

bool room_obj(OutputContext& c, const std::string& path) {
  const std::string texture = c.p.aligned ? c.name(".upright.png") : c.name(".texture.png");
  try {
    output::write_room_mesh_obj(path, c.path(".room.mtl"), texture, *c.p.room_plan, c.r.camera_height,
                                c.r.ceiling_distance);
    return true;
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::InvalidArgument) throw;
    c.warnings.push_back(std::string("room mesh left out: ") + e.what());  // e.g. a polygon it cannot triangulate
    return false;
  }
}

// With --align: the upright layout plus its "photo_frame"; the overlay maps it onto the photo.
bool layout_json(OutputContext& c, const std::string& path) {
  const output::LayoutColumns cols = c.layout_columns();
  const geometry::LayoutDecodeResult dec = to_geometry(c.r.layout->decoded);
  std::optional<double> h;
  if (std::isfinite(c.r.camera_height)) h = c.r.camera_height;
  const std::string png = c.path(".layout.png");
  if (c.p.aligned) {
    write_aligned_layout_files(path, png, cols, dec, h, c.p.canvas, c.p.aligned->alignment);
  } else {
    output::write_layout_json(path, cols, &dec, h);
    output::write_layout_overlay_png(png, c.p.canvas, cols, dec.valid ? &dec.corners : nullptr);
  }
  return true;
}

// The table, in the order the files are written and listed.
const OutputEntry kOutputs[] = {
    {".depth.png", "depth_png", always, depth_png<&Result::fused_depth>,
     "fused depth D_f, uint16 millimetres (0 invalid)"},
    {".depth.npy", "depth_npy", always, npy<&Result::fused_depth>, "D_f, float32 metres (NaN invalid)"},
    {".depth_pred.png", "depth_pred_png", always, depth_png<&Result::predicted_depth>,
     "network depth D_p, uint16 millimetres"},
    {".depth_pred.npy", "depth_pred_npy", always, npy<&Result::predicted_depth>, "D_p, float32 metres"},
    {".preview.png", "preview_png", always, preview_png, "D_f colourised"},
    {".points.ply", "points_ply", always, points_ply, "D_f as a binary point cloud coloured by the image"},
    {".texture.png", "texture_png", always, texture_png,
     "the panorama (--vfov: on its padded 2:1 canvas), texture of the OBJ meshes"},
    {".upright.png", "upright_png", aligned, upright_png,
     "with --align: the levelled panorama, texture of room.obj"},
    {".mesh.ply", "mesh_ply", always, mesh_ply, "D_f as a triangle mesh with vertex colours"},
    {".mesh.obj", "mesh_obj", always, mesh_obj, "D_f as a textured triangle mesh", ".mesh.mtl", "mesh_mtl"},
    {".room.obj", "room_obj", has_room, room_obj,
     "the layout's room (floor, ceiling, walls), closed, textured [layout decoder]", ".room.mtl", "room_mtl"},
    {".layout.json", "layout_json", has_layout, layout_json,
     "layout (HorizonNet uv + per-column boundaries) and its overlay [layout decoder]", ".layout.png",
     "layout_png"},
    {".mask_bg.png", "mask_bg_png", has_regions, probability_png<&Result::background_prob>,
     "background mask, 8-bit probability [region decoder]"},
    {".mask_ir.png", "mask_ir_png", has_regions, probability_png<&Result::irregular_prob>,
     "irregular-region mask, 8-bit probability [region decoder]"},
    {".weight.png", "weight_png", has_layout, probability_png<&Result::fusion_weight>,
     "fusion weight w [layout decoder]"},
    {".background.npy", "background_npy", raw_background, npy<&Result::background_depth>,
     "with --save-raw: background depth D_b, float32"},
    {".valid.npy", "valid_npy", raw_valid, npy<&Result::background_valid>, "with --save-raw: D_b defined (0/1)"},
    {".weight.npy", "weight_npy", raw_weight, npy<&Result::fusion_weight>, "with --save-raw: w, float32"},
    {".prob_bg.npy", "prob_bg_npy", raw_prob_bg, npy<&Result::background_prob>, "with --save-raw: σ(z_bg), float32"},
    {".prob_ir.npy", "prob_ir_npy", raw_prob_ir, npy<&Result::irregular_prob>, "with --save-raw: σ(z_ir), float32"},
};

nlohmann::json band_json(const resample::PanoramaBand& b, int grid_height, bool original) {
  nlohmann::json j;
  j["vfov_deg"] = b.vfov_deg;
  j["band_vfov_deg"] = b.band_vfov_deg();  // as placed, whole canvas rows
  j["latitude_deg"] = {-b.band_vfov_deg() / 2, b.band_vfov_deg() / 2};
  j["canvas"] = {b.canvas_width, b.canvas_height};
  j["canvas_rows"] = {b.top, b.top + b.rows};  // [first, end) holding the image
  j["image_rows_resampled"] = b.rows_resampled();
  j["padding"] = "edge rows replicated for the network; invalid in every output";
  if (!original) {
    const std::vector<uint8_t> v = resample::band_row_valid(b, grid_height);
    const int first = static_cast<int>(std::find(v.begin(), v.end(), 1) - v.begin());
    j["output_rows"] = {first, first + static_cast<int>(std::count(v.begin(), v.end(), 1))};
  } else {
    j["output_rows"] = {0, b.image_height};
  }
  return j;
}

void fill_layout(output::InferenceSummary& s, const PhotoInference& p, const Model& model) {
  const Result& r = p.result;
  if (!r.layout) {
    s.warnings.push_back("the model has no layout decoder: D_f = D_p, no background depth");
    return;
  }
  s.layout_shape = model.options().decode.mode == geometry::LayoutDecodeMode::Cuboid ? "cuboid" : "general";
  s.layout_corner_threshold = model.corner_threshold();
  s.layout_corner_threshold_source = model.corner_threshold_source();
  s.layout_corner_window = model.options().decode.peak_window_fraction;
  s.layout_yaw = model.options().decode.align_yaw ? "estimate" : "none";
  s.fusion_weight_max = model.fusion_weight_max();
  s.fusion_weight_max_source = model.fusion_weight_max_source();
  if (!s.room) s.warnings.push_back("room numbers and room mesh left out: no valid layout polygon or an undefined h_c / h_u");
  if (model.options().mode == FusionMode::Manhattan && !r.used_polygon)
    s.warnings.push_back("manhattan: no valid polygon, the raw per-column layout was used");
}

}  // namespace

std::string output_file_list() {
  std::string out;
  const auto line = [&](const std::string& names, const char* what) {
    out += "  " + names + std::string(names.size() < 33 ? 33 - names.size() : 1, ' ') + what + "\n";
  };
  for (const OutputEntry& e : kOutputs)
    line(e.companion_suffix ? std::string(e.suffix) + " " + e.companion_suffix : std::string(e.suffix), e.what);
  line(".summary.json", "camera height and its parts, room numbers, scale, timings, device, every file");
  return out;
}

OutputFiles write_outputs(const PhotoInference& p, const OutputPlan& plan, std::vector<std::string>& warnings) {
  OutputContext c(p, plan, warnings);
  OutputFiles files;
  for (const OutputEntry& e : kOutputs) {
    if (!e.applies(c)) continue;
    const std::string path = c.path(e.suffix);
    if (!e.write(c, path)) continue;
    files.emplace_back(e.kind, path);
    if (e.companion_kind) files.emplace_back(e.companion_kind, c.path(e.companion_suffix));
  }
  return files;
}

output::InferenceSummary make_inference_summary(const PhotoInference& p, const Model& model) {
  const Result& r = p.result;
  output::InferenceSummary s;
  s.scale_factor = p.scale_factor;
  if (p.options.camera_height > 0.0) {  // p.result is rescaled; the summary reports the estimates
    s.scale_camera_height_given_m = p.options.camera_height;
    s.network_heights = p.estimates;
  }
  s.room = p.room;
  s.image_path = p.image_path;
  s.image_width = p.image_width;
  s.image_height = p.image_height;
  s.input_width = p.input_width;
  s.input_height = p.input_height;
  const bool original = p.options.original_size;
  s.output = {{"size", original ? "original" : "model"},
              {"width", r.width},
              {"height", r.height},
              {"depth", p.upsampled ? "edge-aware joint bilateral upsampling of D_p and D_b (photo-guided, depth-similarity)"
                                    : "as the model computed it"},
              {"maps", p.upsampled ? "bilinear (w, masks, valid >= 0.5); D_f = w*D_b + (1-w)*D_p recomposed"
                                   : "as the model computed them"}};
  if (p.band) s.valid_band = band_json(*p.band, r.height, original);
  s.model_path = model.path();
  s.model_name = fs::path(model.path()).stem().string();
  s.model_variant = describe(internal::config(model));
  s.device = internal::device_caps(model).banner();
  s.precision = internal::engine(model).precision();
  s.layout_mode = fusion_mode_name(model.options().mode);
  fill_layout(s, p, model);
  if (!std::isfinite(r.camera_height)) s.warnings.push_back("camera height undefined");
  if (p.aligned) s.warnings.insert(s.warnings.end(), p.aligned->warnings.begin(), p.aligned->warnings.end());
  if (!p.band && 2 * p.image_height != p.image_width)
    s.warnings.push_back("image " + std::to_string(p.image_width) + "x" + std::to_string(p.image_height) +
                         " is not 2:1; stretched (--force-resize)");
  s.timings_ms = {{"decode", p.decode_ms},
                  {"preprocess", r.timings.preprocess_ms},
                  {"gpu", r.timings.gpu_ms},
                  {"download", r.timings.download_ms},
                  {"geometry", r.timings.geometry_ms},
                  {"upsample", p.upsample_ms}};
  if (p.aligned) s.timings_ms.insert(s.timings_ms.begin() + 1, {"align", p.align_ms});
  return s;
}

output::InferenceSummary write_inference_files(const PhotoInference& p, const Model& model, const OutputPlan& plan) {
  const auto tw = std::chrono::steady_clock::now();
  std::vector<std::string> warnings;
  OutputFiles files = write_outputs(p, plan, warnings);
  const double write_ms = ms_since(tw);
  output::InferenceSummary s = make_inference_summary(p, model);
  s.outputs = std::move(files);
  s.warnings.insert(s.warnings.begin(), warnings.begin(), warnings.end());  // the writers' come first
  s.timings_ms.emplace_back("write", write_ms);
  s.total_ms = ms_since(p.started);
  const std::string summary_path = (fs::path(plan.directory) / (plan.stem + ".summary.json")).string();
  if (p.aligned) write_summary_with_alignment(summary_path, s, p.result, p.aligned->alignment);
  else output::write_summary_json(summary_path, s, &p.result);
  return s;
}

}  // namespace pagc
