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
// With --save-raw, also float32 .npy of every per-pixel fusion input (evaluation, ablations):
//   <stem>.background.npy / .valid.npy / .weight.npy   D_b (metres), valid(D_b), w
//   <stem>.prob_bg.npy / .prob_ir.npy                  σ(z_bg), σ(z_ir)
// A failed image is reported and skipped (exit 1 at the end); a device or output failure stops.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "pipeline/api/metric_scale.h"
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
#include "tools/pagc/progress_bar.h"

namespace fs = std::filesystem;

namespace pagc::cli {
namespace {

struct InferOptions {
  std::string model;
  std::vector<std::string> images;
  std::string output = ".";
  std::string mode = "raw";
  std::string device;
  bool force_resize = false;
  bool progress = false;
  bool save_raw = false;
  int ply_stride = 1;
  int mesh_stride = 2;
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
  lo.force_resize = o.force_resize;
  try {
    image = load_panorama(image_path, lo);
  } catch (const Error& e) {
    throw CliError(exit_code_for(e.kind()), e.what());
  }
  const double decode_ms = ms_since(t0);
  const int H = model.input_height(), W = model.input_width();
  const RgbImage sized = (image.width == W && image.height == H) ? image : resize_rgb(image, W, H);
  Result r = model.run(sized);
  const ModelConfig& cfg = model.config();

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
    output::write_depth_png(p, r.fused_depth, W, H);
    wrote("depth_png", p);
    p = out(".depth.npy");
    output::write_npy_f32(p, r.fused_depth, W, H);
    wrote("depth_npy", p);
    p = out(".depth_pred.png");
    output::write_depth_png(p, r.predicted_depth, W, H);
    wrote("depth_pred_png", p);
    p = out(".depth_pred.npy");
    output::write_npy_f32(p, r.predicted_depth, W, H);
    wrote("depth_pred_npy", p);
    output::DepthPreviewOptions po;
    po.max_depth_m = o.preview_max;
    p = out(".preview.png");
    output::write_depth_preview_png(p, r.fused_depth, W, H, po);
    wrote("preview_png", p);
    const geometry::PoleMask pole_mask{o.mask_zenith, o.mask_nadir};
    output::PointCloudOptions pc;
    pc.stride = o.ply_stride;
    pc.mask = pole_mask;
    p = out(".points.ply");
    output::write_point_cloud_ply(p, r.fused_depth, sized, pc);
    wrote("points_ply", p);
    // The panorama as given: the texture of both meshes (uv are fractions, any size fits).
    const std::string texture_name = stem + ".texture.png";
    p = out(".texture.png");
    output::write_png(p, output::bgr_mat_from_rgb(image, "texture", p));
    wrote("texture_png", p);
    output::DepthMeshOptions mo;
    mo.stride = o.mesh_stride;
    mo.mask = pole_mask;
    const geometry::TriangleMesh mesh = output::build_depth_mesh(r.fused_depth, sized, mo);
    const std::vector<std::string> mesh_comments = {
        "pagc depth mesh of D_f: grid stride " + std::to_string(o.mesh_stride) +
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
        output::write_room_mesh_obj(p, out(".room.mtl"), texture_name, *room_plan, r.camera_height,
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
      cols.height = H;
      cols.phi_ceil = r.layout->phi_ceil;
      cols.phi_floor = r.layout->phi_floor;
      cols.corner_logit = r.layout->corner_logit;
      const auto& dec = r.layout->decoded;
      std::optional<double> h;
      if (std::isfinite(r.camera_height)) h = r.camera_height;
      p = out(".layout.json");
      output::write_layout_json(p, cols, &dec, h);
      wrote("layout_json", p);
      p = out(".layout.png");
      output::write_layout_overlay_png(p, image, cols, dec.valid ? &dec.corners : nullptr);
      wrote("layout_png", p);
    }
    if (!r.background_prob.empty()) {
      p = out(".mask_bg.png");
      output::write_probability_png(p, r.background_prob, W, H);
      wrote("mask_bg_png", p);
      p = out(".mask_ir.png");
      output::write_probability_png(p, r.irregular_prob, W, H);
      wrote("mask_ir_png", p);
    }
    if (r.layout) {
      p = out(".weight.png");
      output::write_probability_png(p, r.fusion_weight, W, H);
      wrote("weight_png", p);
    }
    if (o.save_raw) {
      const auto npy = [&](const char* suffix, const char* kind, const std::vector<float>& v) {
        if (v.empty()) return;  // that decoder is absent
        const std::string path = out(suffix);
        output::write_npy_f32(path, v, W, H);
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
    if (!s.room) s.warnings.push_back("room numbers and room mesh left out: no valid layout polygon or an undefined h_c / h_u");
    if (o.mode == "manhattan" && !r.used_polygon)
      s.warnings.push_back("manhattan: no valid polygon, the raw per-column layout was used");
  } else {
    s.warnings.push_back("the model has no layout decoder: D_f = D_p, no background depth");
  }
  if (!std::isfinite(r.camera_height)) s.warnings.push_back("camera height undefined");
  if (2 * image.height != image.width)
    s.warnings.push_back("image " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                         " is not 2:1; stretched (--force-resize)");
  s.timings_ms = {{"decode", decode_ms},
                  {"preprocess", r.timings.preprocess_ms},
                  {"gpu", r.timings.gpu_ms},
                  {"download", r.timings.download_ms},
                  {"geometry", r.timings.geometry_ms},
                  {"write", write_ms}};
  s.total_ms = ms_since(t0);
  nlohmann::json extra;
  extra["used_polygon"] = r.used_polygon;
  s.extra = extra;
  const std::string summary_path = out(".summary.json");
  write_output([&] { output::write_summary_json(summary_path, s); });

  ImageReport rep;
  rep.h_c = r.camera_height;
  rep.h_u = r.ceiling_distance;
  rep.total_ms = *s.total_ms;
  rep.files = s.outputs.size() + 1;
  return rep;
}

int run_infer(const InferOptions& o) {
  require_readable_file(o.model, "model");
  prepare_output_dir(o.output);
  auto engine = open_engine(o.device);
  ModelLoadOptions mo;
  mo.mode = parse_mode(o.mode);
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
  sub->add_option("IMAGE", o->images, "JPEG/PNG panoramas (8/16-bit, grey/RGB/RGBA), any 2:1 size")->required();
  sub->add_option("-o,--output", o->output, "output directory (created if missing)")->capture_default_str();
  add_mode_option(*sub, o->mode);
  add_device_option(*sub, o->device);
  sub->add_flag("--force-resize", o->force_resize, "accept images that are not 2:1 (stretched to the input)");
  sub->add_flag("--save-raw", o->save_raw,
                "also write float32 .npy of D_b, valid, w, σ(z_bg), σ(z_ir) (evaluation, ablations)");
  sub->add_flag("--progress", o->progress, "show the progress bar also when stderr is not a terminal");
  sub->add_option("--ply-stride", o->ply_stride, "keep every N-th pixel in x and y in the point cloud")
      ->check(positive_number())
      ->capture_default_str();
  sub->add_option("--camera-height", o->camera_height,
                  "known camera height above the floor, metres: every metric output (depth, D_b, point cloud, "
                  "meshes, room numbers) is rescaled by M / h_c, h_c the estimate; an image whose estimate is "
                  "undefined fails")
      ->check(positive_number());
  sub->add_option("--mesh-stride", o->mesh_stride, "keep every N-th pixel in x and y in the depth mesh")
      ->check(positive_number())
      ->capture_default_str();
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
      "Files per image <stem> in the output directory:\n"
      "  .depth.png .depth.npy             fused depth D_f: uint16 millimetres (0 invalid) / float32 metres\n"
      "  .depth_pred.png .depth_pred.npy   network depth D_p, the same\n"
      "  .preview.png                      D_f colourised\n"
      "  .points.ply                       D_f as a binary point cloud coloured by the image\n"
      "  .mesh.ply .mesh.obj .mesh.mtl     D_f as a triangle mesh: vertex colours (PLY) / textured (OBJ)\n"
      "  .texture.png                      the panorama, texture of the OBJ meshes\n"
      "  .room.obj .room.mtl               the layout's room (floor, ceiling, walls), closed, textured [layout]\n"
      "  .layout.json .layout.png          layout (HorizonNet uv + per-column boundaries), overlay [layout decoder]\n"
      "  .mask_bg.png .mask_ir.png         region masks (8-bit probabilities) [region decoder]\n"
      "  .weight.png                       fusion weight w [layout decoder]\n"
      "  .summary.json                     camera height and its parts, ceiling distance, timings, device\n"
      "  with --save-raw: .background.npy .valid.npy .weight.npy .prob_bg.npy .prob_ir.npy (float32)\n"
      "3D files and room numbers: metres, camera frame x right, y DOWN (floor at y = +h_c), z forward (the\n"
      "panorama's centre column); each PLY/OBJ header says so. --camera-height rescales all of them.\n\n" +
      std::string(exit_code_help()));
  return {sub, [o] { return run_infer(*o); }};
}

}  // namespace pagc::cli
