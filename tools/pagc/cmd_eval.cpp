// `pagc eval MODEL LIST`: depth metrics of D_p and D_f against GT depth (docs/spec/GEOMETRY.md §6.1: the
// standard per-image metrics averaged over images, and the PanoFormer-compat ones), layout IoU
// (§6.2) where a GT layout is given, camera-height error (§6.1.4) where a GT camera height is
// given. A table on stdout, one CSV row per entry (written atomically at the end). The list
// format is in eval_list.h.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "metrics/camera_height_error.h"
#include "metrics/depth_metrics.h"
#include "metrics/layout_metrics.h"
#include "panorama/result_layout.h"
#include "base/atomic_file.h"
#include "tools/pagc/cli_common.h"
#include "tools/pagc/eval_list.h"
#include "tools/pagc/progress_bar.h"

namespace fs = std::filesystem;

namespace pagc::cli {
namespace {

struct EvalOptions {
  std::string model, list;
  std::string csv = "eval.csv";
  std::string root;
  FusionFlags fusion;
  DeviceFlags devices;
  double depth_scale = 1000.0;
  double min_depth = 0.0, max_depth = 10.0;
  bool force_resize = false;
  bool progress = false;
};

const char* kDepthColumns[] = {"mae", "abs_rel", "sq_rel", "rmse", "rmse_log10", "log10", "delta1", "delta2", "delta3"};
const char* kCompatColumns[] = {"mae", "abs_rel", "sq_rel", "rmse", "rmse_log", "log10", "delta1", "delta2", "delta3"};

std::vector<double> values(const metrics::DepthMetrics& m) {
  return {m.mae, m.abs_rel, m.sq_rel, m.rmse, m.rmse_log10, m.log10, m.delta1, m.delta2, m.delta3};
}
// Compat in true names: the code's "abs_" is MAE, its "mae" AbsRel, its "mre" SqRel (§6.1.3).
std::vector<double> values(const metrics::PanoFormerCompatMetrics& m) {
  return {m.abs_, m.abs_rel, m.sq_rel, m.rmse, m.rmse_log, m.log10, m.a1, m.a2, m.a3};
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return q + "\"";
}

std::string csv_header() {
  std::string h = "line,image,depth,status,valid_pixels";
  for (const char* map : {"dp", "df"})
    for (const char* c : kDepthColumns) h += std::string(",") + map + "_" + c;
  for (const char* map : {"dp", "df"})
    for (const char* c : kCompatColumns) h += std::string(",") + map + "_compat_" + c;
  h += ",layout_iou2d,layout_iou3d,layout_rmse,layout_delta1,layout_corners,layout_corners_gt,camera_height,camera_height_gt,camera_height_abs_error,error";
  return h + "\n";
}

struct Row {
  const EvalEntry* entry = nullptr;
  bool ok = false;
  std::string error;
  size_t valid = 0;
  metrics::DepthMetrics dp, df;
  metrics::PanoFormerCompatMetrics dp_c, df_c;
  std::optional<metrics::LayoutMetrics> layout;
  size_t corners_dt = 0, corners_gt = 0;  // corners of the scored layout (0: invalid) and of the GT
  double h_c = NAN;
  std::optional<double> h_gt;
  bool inferred = false;  // the network ran (not for a line that only scores a given layout)
};

// A line with no GT depth, no camera height and a layout_prediction scores that prediction alone:
// nothing of the network's output is compared, so the inference is skipped (the box baseline of
// tools/results/real_panoramas.py). Its camera_height column is then nan.
bool needs_inference(const EvalEntry& e) {
  return !e.depth.empty() || e.layout_prediction.empty() || e.camera_height.has_value();
}

std::string csv_row(const Row& r) {
  std::ostringstream s;
  s << r.entry->line << "," << csv_field(r.entry->image) << "," << csv_field(r.entry->depth) << ","
    << (r.ok ? "ok" : "failed") << ",";
  const auto put = [&](double v) { s << "," << format_number(v, 10); };
  const auto blank = [&](int n) {
    for (int i = 0; i < n; ++i) s << ",";
  };
  if (r.ok) {
    s << r.valid;
    for (const auto* m : {&r.dp, &r.df})
      for (double v : values(*m)) put(m->count ? v : NAN);
    for (const auto* m : {&r.dp_c, &r.df_c})
      for (double v : values(*m)) put(v);
    if (r.layout && r.layout->gt_valid) {
      put(r.layout->iou2d);
      put(r.layout->iou3d);
      put(r.layout->rmse);
      put(r.layout->delta1);
      s << "," << r.corners_dt << "," << r.corners_gt;
    } else {
      blank(6);
    }
    put(r.h_c);
    if (r.h_gt) {
      put(*r.h_gt);
      put(std::abs(r.h_c - *r.h_gt));
    } else {
      blank(2);
    }
    s << ",";
  } else {
    blank(9 * 4 + 6 + 3);
    s << "," << csv_field(r.error);
  }
  s << "\n";
  return s.str();
}

Row evaluate_one(Model& model, const EvalEntry& e, const EvalOptions& o) {
  Row row;
  row.entry = &e;
  ImageLoadOptions lo;
  lo.force_resize = o.force_resize;
  const RgbImage image = load_panorama(e.image, lo);
  const int H = model.input_height(), W = model.input_width();
  const std::vector<float> gt = read_gt_depth(e, o.depth_scale, W, H);
  geometry::CornerLayout gt_layout;
  if (!e.layout.empty()) gt_layout = read_gt_layout(e.layout, image.width, image.height, W, H);
  geometry::CornerLayout prediction;
  if (!e.layout_prediction.empty())
    prediction = read_gt_layout(e.layout_prediction, image.width, image.height, W, H);
  Result r;
  row.inferred = needs_inference(e);
  if (row.inferred) {
    r = model.run(image);
  } else {  // no GT depth: every depth metric is over an empty mask, whatever the prediction
    r.predicted_depth.assign(gt.size(), NAN);
    r.fused_depth = r.predicted_depth;
  }

  metrics::DepthMetricOptions dm;
  dm.min_depth = o.min_depth;
  dm.max_depth = o.max_depth;
  const size_t n = gt.size();
  std::vector<uint8_t> mask(n);
  for (size_t i = 0; i < n; ++i) mask[i] = std::isfinite(gt[i]) && gt[i] > o.min_depth && gt[i] <= o.max_depth;
  row.dp = metrics::depth_metrics(r.predicted_depth.data(), gt.data(), nullptr, n, dm);
  row.df = metrics::depth_metrics(r.fused_depth.data(), gt.data(), nullptr, n, dm);
  row.dp_c = metrics::panoformer_compat_metrics(r.predicted_depth.data(), gt.data(), mask.data(), n);
  row.df_c = metrics::panoformer_compat_metrics(r.fused_depth.data(), gt.data(), mask.data(), n);
  row.valid = row.dp.count;
  if (!e.layout.empty()) {
    geometry::CornerLayout dt;
    dt.width = W;
    dt.height = H;
    if (!e.layout_prediction.empty())
      dt = prediction;
    else if (r.layout && r.layout->decoded.valid)
      dt = to_geometry(r.layout->decoded.corners);  // invalid dt scores 0
    row.layout = metrics::evaluate_layout(dt, gt_layout);
    row.corners_dt = dt.corners.size();
    row.corners_gt = gt_layout.corners.size();
  }
  row.h_c = r.camera_height;
  row.h_gt = e.camera_height;
  row.ok = true;
  return row;
}

void print_table(const std::vector<Row>& rows, const EvalOptions& o, const Model& model) {
  metrics::DepthMetricsAccumulator dp, df;
  metrics::PanoFormerCompatAccumulator dp_c, df_c;
  metrics::LayoutMetricsAccumulator lay;
  metrics::CameraHeightErrorAccumulator cam;
  size_t ok = 0, inferred = 0;
  for (const auto& r : rows) {
    if (!r.ok) continue;
    ++ok;
    inferred += r.inferred;
    dp.add(r.dp);
    df.add(r.df);
    if (r.valid > 0) {  // the compat formula scores an empty mask as perfect: leave such entries out
      dp_c.add(r.dp_c, 1);
      df_c.add(r.df_c, 1);
    }
    if (r.layout) lay.add(*r.layout);
    if (r.h_gt) cam.add(r.h_c, *r.h_gt);
  }
  std::printf("pagc eval: %zu of %zu entries evaluated, model %dx%d, %s mode, %s storage; GT mask %g < gt <= %g m\n",
              ok, rows.size(), model.input_width(), model.input_height(), o.fusion.mode.c_str(),
              internal::engine(model).precision().c_str(), o.min_depth, o.max_depth);
  if (inferred < ok)
    std::printf("(%zu entries only score a given layout, no GT depth or camera height: no inference for them)\n",
                ok - inferred);
  if (dp_c.samples() == 0) {
    std::printf("\nno entry has GT depth pixels within the mask: depth metrics skipped\n");
  } else {
    std::printf("\n| depth | images | MAE | AbsRel | SqRel | RMSE | RMSElog10 | log10 | d1 | d2 | d3 |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|\n");
    const auto line = [](const char* name, size_t images, const std::vector<double>& v) {
      std::printf("| %-22s | %zu |", name, images);
      for (double x : v) std::printf(" %.4f |", x);
      std::printf("\n");
    };
    line("D_p standard", dp.images(), values(dp.mean()));
    line("D_f standard", df.images(), values(df.mean()));
    line("D_p PanoFormer-compat", dp_c.samples(), values(dp_c.mean()));
    line("D_f PanoFormer-compat", df_c.samples(), values(df_c.mean()));
    std::printf("(standard: per-image means over the mask, averaged over images; compat: masked pixels count as "
                "0.1/0.1, both clamped to [0.1, 16], docs/spec/GEOMETRY.md 6.1.3; its code calls AbsRel 'mae' and SqRel 'mre'; "
                "entries without GT pixels are left out of both)\n");
  }
  if (lay.overall().images > 0 || lay.skipped() > 0) {
    const auto m = lay.overall();
    std::printf("\nlayout (%zu images, %zu GT layouts invalid): 2D IoU %.4f, 3D IoU %.4f, layout RMSE %.4f, d1 %.4f\n",
                m.images, lay.skipped(), m.iou2d, m.iou3d, m.rmse, m.delta1);
    for (int g = 0; g < metrics::LayoutMetricsAccumulator::kGroups; ++g) {
      const auto gm = lay.group(g);
      if (gm.images)
        std::printf("  %-4s corners: %zu images, 2D IoU %.4f, 3D IoU %.4f\n",
                    metrics::LayoutMetricsAccumulator::group_name(g), gm.images, gm.iou2d, gm.iou3d);
    }
  }
  if (cam.count() > 0 || cam.skipped() > 0)
    std::printf("\ncamera height: mean |h_c - h_gt| %.4f m, max %.4f m over %zu images (%zu undefined)\n",
                cam.mean_abs_error(), cam.max_abs_error(), cam.count(), cam.skipped());
}

int run_eval(const EvalOptions& o) {
  if (!(o.max_depth > o.min_depth)) throw CliError(kUsage, "--max-depth must be greater than --min-depth");
  require_readable_file(o.model, "model");
  require_readable_file(o.list, "list");
  const auto entries = read_eval_list(o.list, o.root);
  const fs::path csv_dir = fs::path(o.csv).parent_path();
  prepare_output_dir(csv_dir.empty() ? std::string(".") : csv_dir.string());
  auto engine = open_engine(o.devices);
  ModelLoadOptions mo;
  apply_fusion_options(o.fusion, mo);
  auto model = open_model(*engine, o.model, mo);

  ProgressBar bar(entries.size(), o.progress, "eval");
  std::vector<Row> rows;
  size_t failed = 0;
  for (size_t i = 0; i < entries.size(); ++i) {
    bar.start(i, entries[i].image);
    try {
      rows.push_back(evaluate_one(*model, entries[i], o));
      bar.done(true);
    } catch (const Error& e) {
      if (exit_code_for(e.kind()) != kBadInput) throw;  // a device failure ends the run
      Row r;
      r.entry = &entries[i];
      r.error = one_line(e.what());
      rows.push_back(r);
      ++failed;
      bar.done(false);
      bar.println(stderr, "pagc: " + o.list + ":" + std::to_string(entries[i].line) + ": " + r.error);
    }
  }
  bar.finish();
  std::string csv = csv_header();
  for (const auto& r : rows) csv += csv_row(r);
  write_output([&] { write_file_atomic(o.csv, csv); });
  print_table(rows, o, *model);
  std::printf("\nper-image CSV: %s\n", o.csv.c_str());
  if (failed) {
    print_error(std::to_string(failed) + " of " + std::to_string(entries.size()) + " entries failed");
    return kSomeFailed;
  }
  return kOk;
}

}  // namespace

Command add_eval_command(CLI::App& app) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* sub = app.add_subcommand("eval", "depth, layout and camera-height metrics over a list of GT files");
  sub->add_option("MODEL", o->model, "a PAGCNet .safetensors file")->required();
  sub->add_option("LIST", o->list,
                  "list file: 'image depth [depth_scale] [layout] [camera_height=M] [layout_prediction=FILE]' per line")
      ->required();
  sub->add_option("--csv", o->csv, "per-entry CSV (written atomically)")->capture_default_str();
  sub->add_option("--root", o->root, "folder relative paths in the list start from (default: the list's folder)");
  sub->add_option("--depth-scale", o->depth_scale,
                  "PNG depth units per metre where a line gives none (Structured3D 1000, Stanford2D3D 512, "
                  "Matterport3D 4000)")
      ->check(positive_number())
      ->capture_default_str();
  sub->add_option("--min-depth", o->min_depth, "GT must be greater than this (metres)")->capture_default_str();
  sub->add_option("--max-depth", o->max_depth, "GT must be at most this (metres)")->capture_default_str();
  add_fusion_options(*sub, o->fusion);
  add_device_option(*sub, o->devices);
  sub->add_flag("--force-resize", o->force_resize, "accept images that are not 2:1");
  sub->add_flag("--progress", o->progress, "show the progress bar also when stderr is not a terminal");
  sub->footer(
      "List lines: two paths (image, GT depth or '-' for none), then in any order: a number (depth scale,\n"
      "units per metre; PNG default --depth-scale, .npy default 1 = metres), a layout file (HorizonNet .txt\n"
      "corners in the image's pixels, HorizonNet/pagc JSON with \"uv\", MatterportLayout JSON, or a ZInD\n"
      "pano as zind_data.json#pano_15 or zind_data.json#pano_15/layout_raw), camera_height=<metres>,\n"
      "layout_prediction=<layout file> (scored instead of the network's layout: a baseline or another\n"
      "method). '#' starts a comment line. Relative paths start at --root.\n\n" +
      std::string(exit_code_help()));
  return {sub, [o] { return run_eval(*o); }};
}

}  // namespace pagc::cli
