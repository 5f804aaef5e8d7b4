// `pagc infer MODEL IMAGE... [-o DIR]`: one inference per panorama and every result file of
// pipeline/output/. Files per image, named after the image (a repeated name gets "-2", "-3"):
//   <stem>.depth.png / .depth.npy            D_f, uint16 mm (Structured3D) / float32 metres
//   <stem>.depth_pred.png / .depth_pred.npy  D_p, the same
//   <stem>.preview.png                       D_f colourised (Turbo, 2-98 % range)
//   <stem>.points.ply                        D_f as a binary PLY coloured by the image
//   <stem>.mesh.ply / .mesh.obj + .mesh.mtl  D_f as a triangle mesh (vertex colours / textured)
//   <stem>.texture.png                       the panorama, texture of the OBJ meshes
//   <stem>.room.obj + .room.mtl              the layout polygon's room, closed and textured
//   <stem>.layout.json / .layout.png         layout decoder: HorizonNet-compatible JSON, overlay
//   <stem>.mask_bg.png / .mask_ir.png        region decoder: σ(z_bg), σ(z_ir)
//   <stem>.weight.png                        fusion weight w (layout decoder)
//   <stem>.summary.json                      camera height and its parts, room numbers, scale, timings,
//                                            device, files
//   <stem>.upright.png                       with --align: the levelled panorama (room.obj's texture)
// With --save-raw, also float32 .npy of every per-pixel fusion input (evaluation, ablations):
//   <stem>.background.npy / .valid.npy / .weight.npy   D_b (metres), valid(D_b), w
//   <stem>.prob_bg.npy / .prob_ir.npy                  σ(z_bg), σ(z_ir)
// Per-pixel files are at the image's size (--output-size original, the default: model-size maps
// upsampled by pipeline/api/result_resample.h) or the model's (model). --vfov DEG: a partial
// panorama placed on its 2:1 canvas (pipeline/resample/partial_panorama.h), padding invalid in every
// file (docs/RESAMPLING.md).
// A failed image is reported and skipped (exit 1 at the end); a device or output failure stops.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "pipeline/api/metric_scale.h"
#include "pipeline/align/result_to_photo.h"
#include "pipeline/api/result_resample.h"
#include "pipeline/geometry/room_measurements.h"
#include "pipeline/output/axis_convention.h"
#include "pipeline/output/depth_mesh.h"
#include "pipeline/output/depth_png.h"
#include "pipeline/output/depth_preview.h"
#include "pipeline/output/layout_json.h"
#include "pipeline/output/layout_overlay.h"
#include "pipeline/output/mask_png.h"
#include "pipeline/output/mesh_obj.h"
#include "pipeline/output/mesh_ply.h"
#include "pipeline/output/npy_writer.h"
#include "pipeline/output/png_file.h"
#include "pipeline/output/room_mesh_obj.h"
#include "pipeline/output/point_cloud_ply.h"
#include "pipeline/output/summary_json.h"
#include "tools/pagc/cli_common.h"
#include "tools/pagc/infer_alignment.h"
#include "tools/pagc/progress_bar.h"

namespace fs = std::filesystem;

namespace pagc::cli {
namespace {

struct InferOptions {
  std::string model;
  std::vector<std::string> images;
  std::string output = ".";
  std::string mode = "raw";
  double corner_threshold = std::numeric_limits<double>::quiet_NaN();
  double fusion_weight_max = std::numeric_limits<double>::quiet_NaN();
  std::string device;
  bool force_resize = false;
  bool progress = false;
  bool save_raw = false;
  std::string align;  // --align: "" off, else auto | xmp | lines (infer_alignment.h)
  int ply_stride = 0;   // 0: auto (point_cloud_stride)
  int mesh_stride = 0;  // 0: auto (depth_mesh_stride)
  std::string output_size = "original";  // "original" | "model"
  double vfov = 0.0;                     // > 0: a partial panorama covering DEG of latitude
  double mask_zenith = 0.0, mask_nadir = 0.0;  // degrees around the poles left out of the 3D outputs
  double preview_max = 0.0;
  double camera_height = 0.0;  // > 0: known camera height, metres (metric scale)
};

// Output stems, unique within the batch.
std::vector<std::string> unique_stems(const std::vector<std::string>& images) {
  std::map<std::string, int> seen;
  std::vector<std::string> out;
  for (const auto& path : images) {
    std::string stem = fs::path(path).stem().string();
    if (stem.empty()) stem = "image";
    const int n = ++seen[stem];
    out.push_back(n == 1 ? stem : stem + "-" + std::to_string(n));
  }
  return out;
}

std::optional<double> finite_or_null(double v) { return v; }  // NaN is written as null

// Default strides of the 3D files, from the width of the grid they sample, so that an output at
// 2048×1024 does not become a 2-million-point cloud: at most ~1024 points and ~512 mesh vertices
// across (the model's 256 wide grid keeps stride 1 and 2).
int point_cloud_stride(int given, int grid_width) { return given > 0 ? given : std::max(1, (grid_width + 1023) / 1024); }
int depth_mesh_stride(int given, int grid_width) { return given > 0 ? given : std::max(2, (grid_width + 511) / 512); }

// --vfov: the band's plan (partial_panorama.h); a value this image does not fit fails the image
// (reported, the batch goes on, exit 1 at the end).
std::optional<resample::PanoramaBand> plan_band(const RgbImage& image, double vfov) {
  if (vfov <= 0.0) return std::nullopt;
  try {
    return resample::plan_panorama_band(image.width, image.height, vfov);
  } catch (const Error& e) {
    throw CliError(kBadInput, e.what());
  }
}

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

struct ImageReport {
  double h_c = NAN, h_u = NAN;
  double total_ms = 0;
  size_t files = 0;
};

ImageReport infer_one(Model& model, const Engine& engine, const InferOptions& o, const std::string& image_path,
                      const std::string& stem) {
  const auto t0 = Clock::now();
  RgbImage image;
  ImageLoadOptions lo;
  lo.force_resize = o.force_resize || o.vfov > 0.0;
  try {
    image = load_panorama(image_path, lo);
  } catch (const Error& e) {
    throw CliError(exit_code_for(e.kind()), e.what());
  }
  const double decode_ms = ms_since(t0);
  // --vfov: the partial panorama on its 2:1 canvas, padded (partial_panorama.h).
  const std::optional<resample::PanoramaBand> band = plan_band(image, o.vfov);
  const RgbImage canvas = band ? resample::place_on_canvas(image, *band) : image;
  // --align: the canvas levelled for the network; the maps come back into the photo's frame below.
  const auto ta = Clock::now();
  const std::optional<InferAlignment> aligned =
      align_for_infer(o.align, image_path, canvas, band ? band->top : 0, band ? band->top + band->rows : 0);
  const double align_ms = ms_since(ta);
  const int H = model.input_height(), W = model.input_width();
  const RgbImage sized = (canvas.width == W && canvas.height == H) ? canvas : resize_rgb(canvas, W, H);
  Result r = model.run(aligned ? resize_rgb(aligned->upright, W, H) : sized);
  if (aligned) align::rotate_result_maps_to_photo(r, aligned->alignment.rotation);
  const ModelConfig& cfg = model.config();

  // --output-size original: the model-size maps onto the photo's own pixels (result_resample.h);
  // then a partial panorama's padding is marked invalid (at the original size there is none).
  const auto tu = Clock::now();
  const bool original = o.output_size == "original";
  const bool upsampled = original && (band || image.width != W || image.height != H);
  if (upsampled && band) r = upsample_result_to_band(r, image, *band);
  else if (upsampled) r = upsample_result(r, image);
  if (!original && band) invalidate_outside_band(r, *band);
  const double upsample_ms = ms_since(tu);
  const int OW = r.width, OH = r.height;  // the per-pixel files' grid
  // The 3D files need a whole-sphere 2:1 grid: a band result goes back onto its canvas (padding
  // NaN). Called when writing, after --camera-height has rescaled r.
  const auto depth_for_3d = [&] {
    return original && band ? resample::band_to_canvas(r.fused_depth, *band, NAN) : r.fused_depth;
  };
  const RgbImage& colour_3d = original ? canvas : sized;
  const int layout_height = original ? canvas.height : H;  // layout.json rows: that 2:1 grid
  const int ply_stride = point_cloud_stride(o.ply_stride, colour_3d.width);
  const int mesh_stride = depth_mesh_stride(o.mesh_stride, colour_3d.width);

  output::InferenceSummary s;
  // The estimates as the network gave them, before any --camera-height rescaling.
  const bool has_layout = r.layout.has_value(), has_pose = r.pose_camera_height.has_value();
  s.camera_height_m = finite_or_null(r.camera_height);
  if (r.pose_camera_height) s.camera_height_pose_m = *r.pose_camera_height;
  if (r.geometric_camera_height) s.camera_height_geo_m = *r.geometric_camera_height;
  s.camera_height_source = height_source_name(r.height_source, has_layout, has_pose);
  if (has_layout) s.valid_columns = r.columns_used;
  s.ceiling_distance_m = finite_or_null(r.ceiling_distance);
  if (r.pose_ceiling_distance) s.ceiling_distance_pose_m = *r.pose_ceiling_distance;
  if (r.geometric_ceiling_distance) s.ceiling_distance_geo_m = *r.geometric_ceiling_distance;
  if (r.kappa) s.kappa = *r.kappa;
  s.ceiling_source = ceiling_source_name(r.ceiling_source);
  if (o.camera_height > 0.0) {
    // Refuses (this image fails) when the estimate is undefined: see metric_scale.h.
    const double factor = metric_scale_factor(r.camera_height, o.camera_height);
    s.scale_camera_height_given_m = o.camera_height;
    s.scale_camera_height_estimated_m = r.camera_height;
    s.scale_factor = factor;
    apply_metric_scale(r, factor);
  } else {
    s.scale_factor = 1.0;
  }

  // Room numbers in output units (after --camera-height), from the decoded polygon.
  std::optional<geometry::FloorPlan> room_plan;
  if (r.layout && r.layout->decoded.valid && std::isfinite(r.camera_height) && r.camera_height > 0 &&
      std::isfinite(r.ceiling_distance) && r.ceiling_distance > 0) {
    room_plan = r.layout->decoded.metric_plan(r.camera_height);
    s.room = geometry::measure_room(*room_plan, r.camera_height, r.ceiling_distance);
  }

  const auto tw = Clock::now();
  const auto out = [&](const std::string& suffix) { return (fs::path(o.output) / (stem + suffix)).string(); };
  const auto wrote = [&](const std::string& kind, const std::string& path) { s.outputs.emplace_back(kind, path); };

  write_output([&] {
    std::string p = out(".depth.png");
    output::write_depth_png(p, r.fused_depth, OW, OH);
    wrote("depth_png", p);
    p = out(".depth.npy");
    output::write_npy_f32(p, r.fused_depth, OW, OH);
    wrote("depth_npy", p);
    p = out(".depth_pred.png");
    output::write_depth_png(p, r.predicted_depth, OW, OH);
    wrote("depth_pred_png", p);
    p = out(".depth_pred.npy");
    output::write_npy_f32(p, r.predicted_depth, OW, OH);
    wrote("depth_pred_npy", p);
    output::DepthPreviewOptions po;
    po.max_depth_m = o.preview_max;
    p = out(".preview.png");
    output::write_depth_preview_png(p, r.fused_depth, OW, OH, po);
    wrote("preview_png", p);
    const geometry::PoleMask pole_mask{o.mask_zenith, o.mask_nadir};
    const std::vector<float> depth_3d = depth_for_3d();
    output::PointCloudOptions pc;
    pc.stride = ply_stride;
    pc.mask = pole_mask;
    p = out(".points.ply");
    output::write_point_cloud_ply(p, depth_3d, colour_3d, pc);
    wrote("points_ply", p);
    // The panorama as given (a partial one on its canvas): the texture of both meshes (uv are
    // fractions of the whole sphere, any size fits).
    const std::string texture_name = stem + ".texture.png";
    p = out(".texture.png");
    output::write_png(p, output::bgr_mat_from_rgb(canvas, "texture", p));
    wrote("texture_png", p);
    std::string room_texture = texture_name;
    if (aligned) {  // room.obj is in the upright frame: its texture is the levelled panorama
      room_texture = stem + ".upright.png";
      p = out(".upright.png");
      output::write_png(p, output::bgr_mat_from_rgb(aligned->upright, "upright panorama", p));
      wrote("upright_png", p);
    }
    output::DepthMeshOptions mo;
    mo.stride = mesh_stride;
    mo.mask = pole_mask;
    const geometry::TriangleMesh mesh = output::build_depth_mesh(depth_3d, colour_3d, mo);
    const std::vector<std::string> mesh_comments = {
        "pagc depth mesh of D_f: grid stride " + std::to_string(mesh_stride) +
            ", faces across depth jumps dropped, counter-clockwise seen from the camera (normals toward it)",
        output::kAxisConvention};
    p = out(".mesh.ply");
    output::write_mesh_ply(p, mesh, mesh_comments);
    wrote("mesh_ply", p);
    p = out(".mesh.obj");
    output::write_mesh_obj(p, out(".mesh.mtl"), texture_name, mesh, mesh_comments);
    wrote("mesh_obj", p);
    wrote("mesh_mtl", out(".mesh.mtl"));
    if (room_plan) {
      p = out(".room.obj");
      try {
        output::write_room_mesh_obj(p, out(".room.mtl"), room_texture, *room_plan, r.camera_height,
                                    r.ceiling_distance);
        wrote("room_obj", p);
        wrote("room_mtl", out(".room.mtl"));
      } catch (const Error& e) {
        if (e.kind() != ErrorKind::InvalidArgument) throw;
        s.warnings.push_back(std::string("room mesh left out: ") + e.what());  // e.g. a polygon it cannot triangulate
      }
    }
    if (r.layout) {
      output::LayoutColumns cols;
      cols.height = layout_height;
      cols.phi_ceil = r.layout->phi_ceil;
      cols.phi_floor = r.layout->phi_floor;
      cols.corner_logit = r.layout->corner_logit;
      const auto& dec = r.layout->decoded;
      std::optional<double> h;
      if (std::isfinite(r.camera_height)) h = r.camera_height;
      p = out(".layout.json");
      if (aligned) {  // the upright layout plus its "photo_frame"; the overlay maps it onto the photo
        write_aligned_layout_files(p, out(".layout.png"), cols, dec, h, canvas, aligned->alignment);
      } else {
        output::write_layout_json(p, cols, &dec, h);
        output::write_layout_overlay_png(out(".layout.png"), canvas, cols, dec.valid ? &dec.corners : nullptr);
      }
      wrote("layout_json", p);
      wrote("layout_png", out(".layout.png"));
    }
    if (!r.background_prob.empty()) {
      p = out(".mask_bg.png");
      output::write_probability_png(p, r.background_prob, OW, OH);
      wrote("mask_bg_png", p);
      p = out(".mask_ir.png");
      output::write_probability_png(p, r.irregular_prob, OW, OH);
      wrote("mask_ir_png", p);
    }
    if (r.layout) {
      p = out(".weight.png");
      output::write_probability_png(p, r.fusion_weight, OW, OH);
      wrote("weight_png", p);
    }
    if (o.save_raw) {
      const auto npy = [&](const char* suffix, const char* kind, const std::vector<float>& v) {
        if (v.empty()) return;  // that decoder is absent
        const std::string path = out(suffix);
        output::write_npy_f32(path, v, OW, OH);
        wrote(kind, path);
      };
      npy(".background.npy", "background_npy", r.background_depth);
      npy(".valid.npy", "valid_npy", r.background_valid);
      npy(".weight.npy", "weight_npy", r.fusion_weight);
      npy(".prob_bg.npy", "prob_bg_npy", r.background_prob);
      npy(".prob_ir.npy", "prob_ir_npy", r.irregular_prob);
    }
  });
  const double write_ms = ms_since(tw);

  s.image_path = image_path;
  s.image_width = image.width;
  s.image_height = image.height;
  s.input_width = W;
  s.input_height = H;
  s.output = {{"size", o.output_size},
              {"width", OW},
              {"height", OH},
              {"depth", upsampled ? "edge-aware joint bilateral upsampling of D_p and D_b (photo-guided, depth-similarity)"
                                  : "as the model computed it"},
              {"maps", upsampled ? "bilinear (w, masks, valid >= 0.5); D_f = w*D_b + (1-w)*D_p recomposed"
                                 : "as the model computed them"}};
  if (band) s.valid_band = band_json(*band, OH, original);
  s.model_path = o.model;
  s.model_name = fs::path(o.model).stem().string();
  s.model_variant = describe(cfg);
  s.device = engine.device().banner();
  s.layout_mode = o.mode;
  if (has_layout) {
    const auto& dec = r.layout->decoded;
    s.layout_valid = dec.valid;
    s.layout_corners = static_cast<int>(dec.corners.corners.size());
    s.layout_note = dec.note;
    s.layout_corner_threshold = model.corner_threshold();
    s.layout_corner_threshold_source = model.corner_threshold_source();
    s.fusion_weight_max = model.fusion_weight_max();
    s.fusion_weight_max_source = model.fusion_weight_max_source();
    if (!s.room) s.warnings.push_back("room numbers and room mesh left out: no valid layout polygon or an undefined h_c / h_u");
    if (o.mode == "manhattan" && !r.used_polygon)
      s.warnings.push_back("manhattan: no valid polygon, the raw per-column layout was used");
  } else {
    s.warnings.push_back("the model has no layout decoder: D_f = D_p, no background depth");
  }
  if (!std::isfinite(r.camera_height)) s.warnings.push_back("camera height undefined");
  if (aligned) s.warnings.insert(s.warnings.end(), aligned->warnings.begin(), aligned->warnings.end());
  if (!band && 2 * image.height != image.width)
    s.warnings.push_back("image " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                         " is not 2:1; stretched (--force-resize)");
  s.timings_ms = {{"decode", decode_ms},
                  {"preprocess", r.timings.preprocess_ms},
                  {"gpu", r.timings.gpu_ms},
                  {"download", r.timings.download_ms},
                  {"geometry", r.timings.geometry_ms},
                  {"upsample", upsample_ms},
                  {"write", write_ms}};
  if (aligned) s.timings_ms.insert(s.timings_ms.begin() + 1, {"align", align_ms});
  s.total_ms = ms_since(t0);
  nlohmann::json extra;
  extra["used_polygon"] = r.used_polygon;
  s.extra = extra;
  const std::string summary_path = out(".summary.json");
  write_output([&] {
    if (aligned) write_summary_with_alignment(summary_path, s, aligned->alignment);
    else output::write_summary_json(summary_path, s);
  });

  ImageReport rep;
  rep.h_c = r.camera_height;
  rep.h_u = r.ceiling_distance;
  rep.total_ms = *s.total_ms;
  rep.files = s.outputs.size() + 1;
  return rep;
}

int run_infer(const InferOptions& o) {
  if (!o.align.empty() && o.force_resize)
    throw CliError(kUsage, "--align levels whole 2:1 panoramas; it cannot be combined with --force-resize (a "
                           "stretched image has no true vertical)");
  require_readable_file(o.model, "model");
  prepare_output_dir(o.output);
  auto engine = open_engine(o.device);
  ModelLoadOptions mo;
  mo.mode = parse_mode(o.mode);
  mo.corner_threshold = given_option(o.corner_threshold);
  mo.fusion_weight_max = given_option(o.fusion_weight_max);
  mo.image.force_resize = o.force_resize;
  auto model = open_model(*engine, o.model, mo);

  const auto stems = unique_stems(o.images);
  ProgressBar bar(o.images.size(), o.progress, "infer");
  size_t failed = 0;
  for (size_t i = 0; i < o.images.size(); ++i) {
    bar.start(i, o.images[i]);
    try {
      const ImageReport rep = infer_one(*model, *engine, o, o.images[i], stems[i]);
      bar.done(true);
      char line[512];
      std::snprintf(line, sizeof line, "%s: h_c %s m, h_u %s m, %.0f ms, %zu files as %s/%s.*", o.images[i].c_str(),
                    format_number(rep.h_c, 4).c_str(), format_number(rep.h_u, 4).c_str(), rep.total_ms, rep.files,
                    o.output.c_str(), stems[i].c_str());
      bar.println(stdout, line);
    } catch (const CliError& e) {
      if (e.code() != kBadInput) throw;  // device and output failures end the batch
      ++failed;
      bar.done(false);
      bar.println(stderr, "pagc: " + one_line(e.what()));
    } catch (const Error& e) {
      const int code = exit_code_for(e.kind());
      if (code != kBadInput) throw;
      ++failed;
      bar.done(false);
      bar.println(stderr, "pagc: " + one_line(e.what()));
    }
  }
  bar.finish();
  if (failed) {
    print_error(std::to_string(failed) + " of " + std::to_string(o.images.size()) + " images failed");
    return kSomeFailed;
  }
  return kOk;
}

}  // namespace

Command add_infer_command(CLI::App& app) {
  auto o = std::make_shared<InferOptions>();
  CLI::App* sub = app.add_subcommand("infer", "depth, layout, camera height and point cloud for panoramas");
  sub->add_option("MODEL", o->model, "a PAGCNet .safetensors file")->required();
  sub->add_option("IMAGE", o->images,
                  "JPEG/PNG panoramas (8/16-bit, grey/RGB/RGBA), any 2:1 size (a partial one with --vfov)")
      ->required();
  sub->add_option("-o,--output", o->output, "output directory (created if missing)")->capture_default_str();
  add_mode_option(*sub, o->mode);
  add_corner_threshold_option(*sub, o->corner_threshold);
  add_fusion_weight_max_option(*sub, o->fusion_weight_max);
  add_device_option(*sub, o->device);
  sub->add_flag("--force-resize", o->force_resize, "accept images that are not 2:1 (stretched to the input)");
  sub->add_option("--output-size", o->output_size,
                  "grid of the per-pixel files: 'original' (the image's size; depth upsampled edge-aware, guided by "
                  "the photo, masks and w bilinear) or 'model' (the network's input size)")
      ->check(CLI::IsMember({"original", "model"}))
      ->capture_default_str();
  sub->add_option("--vfov", o->vfov,
                  "partial panorama: the image covers 360 degrees across and DEG (0 < DEG < 180) of latitude, centred "
                  "on the horizon (its aspect must agree, square pixels); it is padded to 2:1 for the network and the "
                  "padding is invalid in every output")
      ->check(CLI::Validator(
          [](std::string& v) {
            char* end = nullptr;
            const double d = std::strtod(v.c_str(), &end);
            return (end != v.c_str() && *end == '\0' && d > 0.0 && d < 180.0) ? std::string()
                                                                              : "DEG " + v + " is not in (0, 180)";
          },
          "DEG in (0, 180)"));
  sub->add_flag("--align{auto}", o->align, kAlignHelp)->check(CLI::IsMember({"auto", "xmp", "lines"}));
  sub->add_flag("--save-raw", o->save_raw,
                "also write float32 .npy of D_b, valid, w, σ(z_bg), σ(z_ir) (evaluation, ablations)");
  sub->add_flag("--progress", o->progress, "show the progress bar also when stderr is not a terminal");
  sub->add_option("--ply-stride", o->ply_stride,
                  "keep every N-th pixel in x and y in the point cloud (default: ceil(width/1024), so 1 at the "
                  "model's size and 2 at 2048x1024)")
      ->check(positive_number());
  sub->add_option("--camera-height", o->camera_height,
                  "known camera height above the floor, metres: every metric output (depth, D_b, point cloud, "
                  "meshes, room numbers) is rescaled by M / h_c, h_c the estimate; an image whose estimate is "
                  "undefined fails")
      ->check(positive_number());
  sub->add_option("--mesh-stride", o->mesh_stride,
                  "keep every N-th pixel in x and y in the depth mesh (default: max(2, ceil(width/512)), so 2 at "
                  "the model's size and 4 at 2048x1024)")
      ->check(positive_number());
  sub->add_option("--mask-zenith", o->mask_zenith,
                  "leave pixels within DEG of the top pole out of the point cloud and the depth mesh")
      ->check(CLI::Range(0.0, 89.999))
      ->capture_default_str();
  sub->add_option("--mask-nadir", o->mask_nadir,
                  "leave pixels within DEG of the bottom pole (tripod) out of the point cloud and the depth mesh")
      ->check(CLI::Range(0.0, 89.999))
      ->capture_default_str();
  sub->add_option("--preview-max", o->preview_max,
                  "preview colour range [0, M] metres (default: 2-98 % percentiles of the depth)")
      ->check(non_negative_number());
  sub->footer(
      "Files per image <stem> in the output directory, per-pixel ones at the image's size (--output-size\n"
      "original, the default; a --vfov image's own band, no padding) or the network's (model):\n"
      "  .depth.png .depth.npy             fused depth D_f: uint16 millimetres (0 invalid) / float32 metres\n"
      "  .depth_pred.png .depth_pred.npy   network depth D_p, the same\n"
      "  .preview.png                      D_f colourised\n"
      "  .points.ply                       D_f as a binary point cloud coloured by the image\n"
      "  .mesh.ply .mesh.obj .mesh.mtl     D_f as a triangle mesh: vertex colours (PLY) / textured (OBJ)\n"
      "  .texture.png                      the panorama (--vfov: on its padded 2:1 canvas), texture of the OBJ meshes\n"
      "  .room.obj .room.mtl               the layout's room (floor, ceiling, walls), closed, textured [layout]\n"
      "  .layout.json .layout.png          layout (HorizonNet uv + per-column boundaries), overlay [layout decoder]\n"
      "  .mask_bg.png .mask_ir.png         region masks (8-bit probabilities) [region decoder]\n"
      "  .weight.png                       fusion weight w [layout decoder]\n"
      "  .summary.json                     camera height and its parts, ceiling distance, timings, device\n"
      "  with --save-raw: .background.npy .valid.npy .weight.npy .prob_bg.npy .prob_ir.npy (float32)\n"
      "  with --align: .upright.png (the levelled panorama, texture of room.obj); summary.json \"alignment\";\n"
      "  the per-pixel and 3D files are then in the photo's frame, room numbers and room.obj upright\n"
      "3D files and room numbers: metres, camera frame x right, y DOWN (floor at y = +h_c), z forward (the\n"
      "panorama's centre column); each PLY/OBJ header says so. --camera-height rescales all of them.\n"
      "layout.json rows refer to the whole 2:1 panorama at the output width (--vfov: its canvas); the overlay\n"
      "is drawn on the photo (--vfov: on its canvas).\n"
      "--vfov padding: depth 0 in the PNGs and NaN in the .npy, masks and w 0, no points or mesh faces;\n"
      "summary.json \"valid_band\" gives the rows. Without --vfov an image that is not 2:1 is an error\n"
      "(unless --force-resize, which stretches it).\n\n" +
      std::string(exit_code_help()));
  return {sub, [o] { return run_infer(*o); }};
}

}  // namespace pagc::cli
