// `pagc infer MODEL IMAGE... [-o DIR]`: for each panorama, api/photo_inference.h's infer_photo
// and the files of api/output_files.h (listed there and in the command's help), named after the
// image (a repeated name gets "-2", "-3"). A failed image is reported and skipped (exit 1 at the
// end); a device or output failure stops.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>

#include "api/output_files.h"
#include "api/photo_inference.h"
#include "tools/pagc/cli_common.h"
#include "tools/pagc/progress_bar.h"

namespace fs = std::filesystem;

namespace pagc::cli {
namespace {

struct InferOptions {
  std::string model;
  std::vector<std::string> images;
  FusionFlags fusion;
  DeviceFlags devices;
  bool progress = false;
  std::string output_size = "original";  // "original" | "model": photo.original_size
  PhotoOptions photo;
  OutputPlan plan;  // its directory is -o
};

constexpr const char* kAlignHelp =
    "level the panorama before the network and map every output back into the photo's frame: 'auto' (the "
    "default of a bare --align) uses the file's XMP GPano pitch/roll, else the vertical vanishing point of its "
    "line segments; 'xmp' only the XMP pose; 'lines' only the vanishing point. No usable source: the image is "
    "used as it is, with a warning. Camera height, room numbers, room.obj and layout.json's top level stay in the "
    "upright (gravity) frame; layout.json \"photo_frame\" and layout.png show the layout in the photo's pixels";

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

struct ImageReport {
  double h_c = NAN, h_u = NAN;
  double total_ms = 0;
  size_t files = 0;
};

ImageReport infer_one(Model& model, const InferOptions& o, const std::string& image_path, const std::string& stem) {
  const PhotoInference p = infer_photo(model, image_path, o.photo);
  OutputPlan plan = o.plan;
  plan.stem = stem;
  output::InferenceSummary s;
  write_output([&] { s = write_inference_files(p, model, plan); });
  return {p.result.camera_height, p.result.ceiling_distance, *s.total_ms, s.outputs.size() + 1};
}

int run_infer(InferOptions o) {
  o.photo.original_size = o.output_size == "original";
  if (!o.photo.align.empty() && o.photo.force_resize)
    throw CliError(kUsage, "--align levels whole 2:1 panoramas; it cannot be combined with --force-resize (a "
                           "stretched image has no true vertical)");
  require_readable_file(o.model, "model");
  prepare_output_dir(o.plan.directory);
  auto engine = open_engine(o.devices);
  ModelLoadOptions mo;
  apply_fusion_options(o.fusion, mo);
  mo.image.force_resize = o.photo.force_resize;
  auto model = open_model(*engine, o.model, mo);

  const auto stems = unique_stems(o.images);
  ProgressBar bar(o.images.size(), o.progress, "infer");
  size_t failed = 0;
  for (size_t i = 0; i < o.images.size(); ++i) {
    bar.start(i, o.images[i]);
    try {
      const ImageReport rep = infer_one(*model, o, o.images[i], stems[i]);
      bar.done(true);
      char line[512];
      std::snprintf(line, sizeof line, "%s: h_c %s m, h_u %s m, %.0f ms, %zu files as %s/%s.*", o.images[i].c_str(),
                    format_number(rep.h_c, 4).c_str(), format_number(rep.h_u, 4).c_str(), rep.total_ms, rep.files,
                    o.plan.directory.c_str(), stems[i].c_str());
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
  sub->add_option("-o,--output", o->plan.directory, "output directory (created if missing)")->capture_default_str();
  add_fusion_options(*sub, o->fusion);
  add_device_option(*sub, o->devices);
  sub->add_flag("--force-resize", o->photo.force_resize, "accept images that are not 2:1 (stretched to the input)");
  sub->add_option("--output-size", o->output_size,
                  "grid of the per-pixel files: 'original' (the image's size; depth upsampled edge-aware, guided by "
                  "the photo, masks and w bilinear) or 'model' (the network's input size)")
      ->check(CLI::IsMember({"original", "model"}))
      ->capture_default_str();
  sub->add_option("--vfov", o->photo.vfov,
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
  sub->add_flag("--align{auto}", o->photo.align, kAlignHelp)->check(CLI::IsMember({"auto", "xmp", "lines"}));
  sub->add_flag("--save-raw", o->plan.save_raw,
                "also write float32 .npy of D_b, valid, w, σ(z_bg), σ(z_ir) (evaluation, ablations)");
  sub->add_flag("--progress", o->progress, "show the progress bar also when stderr is not a terminal");
  sub->add_option("--ply-stride", o->plan.ply_stride,
                  "keep every N-th pixel in x and y in the point cloud (default: ceil(width/1024), so 1 at the "
                  "model's size and 2 at 2048x1024)")
      ->check(positive_number());
  sub->add_option("--camera-height", o->photo.camera_height,
                  "known camera height above the floor, metres: every metric output (depth, D_b, point cloud, "
                  "meshes, room numbers) is rescaled by M / h_c, h_c the estimate; an image whose estimate is "
                  "undefined fails")
      ->check(positive_number());
  sub->add_option("--max-output-pixels", o->photo.max_output_pixels,
                  "refuse (this image fails) a photo with more pixels than N when the per-pixel files are at its "
                  "size (--output-size original): they take about 55 bytes of host memory per pixel, so the default "
                  "8192x4096 stays under 2 GiB; 0: no limit")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--mesh-stride", o->plan.mesh_stride,
                  "keep every N-th pixel in x and y in the depth mesh (default: max(2, ceil(width/512)), so 2 at "
                  "the model's size and 4 at 2048x1024)")
      ->check(positive_number());
  sub->add_option("--mask-zenith", o->plan.mask_zenith,
                  "leave pixels within DEG of the top pole out of the point cloud and the depth mesh")
      ->check(CLI::Range(0.0, 89.999))
      ->capture_default_str();
  sub->add_option("--mask-nadir", o->plan.mask_nadir,
                  "leave pixels within DEG of the bottom pole (tripod) out of the point cloud and the depth mesh")
      ->check(CLI::Range(0.0, 89.999))
      ->capture_default_str();
  sub->add_option("--preview-max", o->plan.preview_max,
                  "preview colour range [0, M] metres (default: 2-98 % percentiles of the depth)")
      ->check(non_negative_number());
  sub->footer(
      "Files per image <stem> in the output directory, per-pixel ones at the image's size (--output-size\n"
      "original, the default; a --vfov image's own band, no padding) or the network's (model):\n" +
      output_file_list() +
      "With --align summary.json has \"alignment\"; the per-pixel and 3D files are then in the photo's frame,\n"
      "room numbers and room.obj upright.\n"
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
