// `pagc profile MODEL [--runs N] [--trace out.json]`: per-dispatch GPU times from timestamps
// (a pair around every dispatch), the median of each dispatch over the timed runs, grouped by op
// and by network stage with GFLOP/s and GB/s from the FLOPs and bytes every op declares; the
// last run as a Chrome trace-event JSON (Perfetto, chrome://tracing). docs/PROFILING.md.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "engine/profile_report.h"
#include "panorama/test_pattern.h"
#include "tools/pagc/cli_common.h"
#include "engine/profile_table.h"

namespace pagc::cli {
namespace {

struct ProfileOptions {
  std::string model;
  std::string image;
  std::string trace;
  std::string mode = "raw";
  std::string device;
  int runs = 5;
  int warmup = 1;
  int top = 25;
  bool force_resize = false;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int run_profile(const ProfileOptions& o) {
  require_readable_file(o.model, "model");
  RgbImage image;
  if (!o.image.empty()) {
    ImageLoadOptions lo;
    lo.force_resize = o.force_resize;
    image = load_panorama(o.image, lo);  // Error(BadFile) → exit 3
  }
  if (!o.trace.empty()) prepare_output_dir(std::filesystem::path(o.trace).parent_path().empty()
                                               ? std::string(".")
                                               : std::filesystem::path(o.trace).parent_path().string());
  auto engine = open_engine(o.device);
  const DeviceCaps& caps = engine->device();
  if (!caps.timestamps)
    throw CliError(kDevice, "device '" + caps.name + "' has no compute-queue timestamps; pagc profile needs them");
  ModelLoadOptions mo;
  mo.mode = parse_mode(o.mode);
  mo.profile = true;
  auto t0 = Clock::now();
  auto model = open_model(*engine, o.model, mo);
  const double load_ms = ms_since(t0);
  const int H = model->input_height(), W = model->input_width();
  if (image.rgb.empty()) image = synthetic_test_panorama(H);
  const RgbImage sized = (image.width == W && image.height == H) ? image : resize_rgb(image, W, H);

  std::printf("device: %s\n", caps.banner().c_str());
  std::printf("model: %s (%s)\n", o.model.c_str(), describe(model->config()).c_str());
  std::printf("input: %dx%d %s, %s mode; %.3f GFLOP per inference; %.2f MiB device memory; load + prepare %.0f ms\n",
              W, H, o.image.empty() ? "synthetic test panorama" : o.image.c_str(), o.mode.c_str(),
              model->flops() * 1e-9, model->device_bytes() / 1048576.0, load_ms);

  for (int i = 0; i < o.warmup; ++i) {
    t0 = Clock::now();
    model->run(sized);
    std::printf("warm-up run %d: %.1f ms%s\n", i + 1, ms_since(t0),
                i == 0 ? " (includes first-use shader compilation on some drivers)" : "");
  }
  std::vector<std::vector<double>> per_dispatch;
  std::vector<double> wall, gpu_sum, gpu_submit;
  Result last;
  for (int i = 0; i < o.runs; ++i) {
    t0 = Clock::now();
    last = model->run(sized);
    wall.push_back(ms_since(t0));
    gpu_submit.push_back(last.timings.gpu_ms);
    if (per_dispatch.empty()) per_dispatch.resize(last.dispatches.size());
    if (last.dispatches.size() != per_dispatch.size())
      throw CliError(kInternal, "the number of profiled dispatches changed between runs");
    double sum = 0;
    for (size_t d = 0; d < last.dispatches.size(); ++d) {
      per_dispatch[d].push_back(last.dispatches[d].gpu_ms);
      sum += std::max(0.0, last.dispatches[d].gpu_ms);
    }
    gpu_sum.push_back(sum);
  }
  if (last.dispatches.empty()) throw CliError(kInternal, "the profiled run returned no dispatch records");

  // Per-dispatch medians over the timed runs for the tables.
  std::vector<DispatchRecord> med = last.dispatches;
  double total = 0;
  for (size_t d = 0; d < med.size(); ++d) {
    med[d].gpu_ms = median(per_dispatch[d]);
    total += std::max(0.0, med[d].gpu_ms);
  }
  std::printf("\n%d timed run(s): wall %.2f ms, command buffer (submit to fence) %.2f ms, sum of the %zu "
              "dispatch intervals %.2f ms (medians)\n",
              o.runs, median(wall), median(gpu_submit), med.size(), median(gpu_sum));
  std::printf("effective: %.2f GFLOP/s over the dispatch time\n", total > 0 ? model->flops() / (total * 1e6) : 0.0);
  const auto top = static_cast<size_t>(o.top);
  std::fputs(profile_table_markdown("by op (median per dispatch, summed)", group_records(med, GroupBy::Op), total, top)
                 .c_str(),
             stdout);
  std::fputs(profile_table_markdown("by network stage", group_records(med, GroupBy::TopStage), total, top).c_str(),
             stdout);
  std::fputs(profile_table_markdown("by sub-stage", group_records(med, GroupBy::Stage), total, top).c_str(), stdout);

  if (!o.trace.empty()) {
    write_output([&] { write_chrome_trace(o.trace, last.dispatches, caps.banner()); });
    std::printf("\ntrace: %s (the last run, %zu dispatches; open in https://ui.perfetto.dev or chrome://tracing)\n",
                o.trace.c_str(), last.dispatches.size());
  }
  return kOk;
}

}  // namespace

Command add_profile_command(CLI::App& app) {
  auto o = std::make_shared<ProfileOptions>();
  CLI::App* sub = app.add_subcommand("profile", "per-dispatch GPU times by op and by stage; Chrome trace");
  sub->add_option("MODEL", o->model, "a PAGCNet .safetensors file")->required();
  sub->add_option("--runs", o->runs, "timed runs (each dispatch's median is reported)")
      ->check(positive_number())
      ->capture_default_str();
  sub->add_option("--warmup", o->warmup, "untimed runs first")->check(non_negative_number())->capture_default_str();
  sub->add_option("--trace", o->trace, "write the last run as Chrome trace-event JSON (Perfetto)");
  sub->add_option("--image", o->image, "profile on this panorama (default: the synthetic test panorama)");
  sub->add_flag("--force-resize", o->force_resize, "accept an --image that is not 2:1");
  sub->add_option("--top", o->top, "rows per table")->check(positive_number())->capture_default_str();
  add_mode_option(*sub, o->mode);
  add_device_option(*sub, o->device);
  sub->footer(std::string("See docs/PROFILING.md.\n\n") + exit_code_help());
  return {sub, [o] { return run_profile(*o); }};
}

}  // namespace pagc::cli
