#include "tools/bench/network_bench.h"

#include <stdlib.h>

#include <filesystem>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <regex>
#include <vector>

#include "engine/context.h"
#include "base/error.h"
#include <fstream>

#include "engine/device_peaks_cache.h"
#include "engine/profile_document.h"
#include "engine/profile_report.h"
#include "engine/profile_table.h"
#include "api/model_input.h"
#include "engine/roofline.h"
#include "network/pagcnet_runtime.h"
#include "panorama/test_pattern.h"
#include "tools/bench/bench_stats.h"

#ifndef PAGC_SOURCE_DIR
#define PAGC_SOURCE_DIR "."
#endif

namespace pagc::bench {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double peak_rss_gib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / double(1 << 20);  // ru_maxrss is KiB on Linux
}

// Current resident set (VmRSS), to show where the peak comes from.
double current_rss_gib() {
  FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return 0;
  char line[256];
  double kib = 0;
  while (std::fgets(line, sizeof line, f))
    if (std::sscanf(line, "VmRSS: %lf kB", &kib) == 1) break;
  std::fclose(f);
  return kib / double(1 << 20);
}

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

struct ReferenceRun {
  std::vector<double> forward_s;
  double init_s = 0;     // seeded init or load, and building the module
  double process_s = 0;  // the whole subprocess, interpreter start and imports included
  double rss_gib = 0;
  bool ok = false;
  std::string error;
};

// One subprocess of the reference; its printed lines are parsed (bench_reference.py's format).
ReferenceRun run_reference(const NetworkBenchOptions& o) {
  ReferenceRun r;
  // The same network as the engine's: the model file itself, or the seeded weights of the same config.
  const std::string which = o.model.empty() ? "--size " + std::to_string(o.size) + " --seed " + std::to_string(o.seed) +
                                                  " --embed-dim " + std::to_string(o.embed_dim)
                                            : "--model '" + o.model + "'";
  const std::string cmd = "/usr/bin/python3 " + std::string(PAGC_SOURCE_DIR) + "/tools/reference/bench_reference.py " +
                          which + " --runs " + std::to_string(o.runs) + " --threads " + std::to_string(o.threads) +
                          " 2>&1";
  const auto start = Clock::now();
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) {
    r.error = "cannot start: " + cmd;
    return r;
  }
  std::string text;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) text.append(buf, n);
  const int rc = pclose(p);
  r.process_s = seconds_since(start);
  std::smatch m;
  if (std::regex_search(text, m, std::regex("(?:seeded init|load) \\+ build: ([0-9.]+) s"))) r.init_s = std::stod(m[1]);
  if (std::regex_search(text, m, std::regex("forward runs: ([0-9., ]+) s"))) {
    const std::string list = m[1];
    static const std::regex number("[0-9.]+");
    for (auto it = std::sregex_iterator(list.begin(), list.end(), number);
         it != std::sregex_iterator(); ++it)
      r.forward_s.push_back(std::stod(it->str()));
  }
  if (std::regex_search(text, m, std::regex("peak RSS: ([0-9.]+) GiB"))) r.rss_gib = std::stod(m[1]);
  r.ok = rc == 0 && !r.forward_s.empty() && r.rss_gib > 0;
  if (!r.ok) r.error = "reference failed (exit " + std::to_string(rc) + "):\n" + text;
  return r;
}

// --roofline / --svg / --json: the medians of every timed run against the device's measured peaks.
void roofline_report(Context& ctx, const NetworkBenchOptions& o, PagcnetRuntime& model,
                     const std::vector<std::vector<DispatchRecord>>& runs, const std::vector<double>& engine_s) {
  const bool roofline = o.roofline || !o.svg.empty();
  if (!roofline && o.json.empty()) return;
  const int H = model.config().img_h, W = 2 * H;
  ProfileDocument doc = profile_from_runs(runs, {{"device", ctx.caps().name},
                                                 {"banner", ctx.caps().banner()},
                                                 {"driver", ctx.caps().driver_name},
                                                 {"driver_info", ctx.caps().driver_info},
                                                 {"model", o.model.empty() ? "seeded seed " + std::to_string(o.seed) : o.model},
                                                 {"config", describe(model.config())},
                                                 {"input", std::to_string(W) + "x" + std::to_string(H)},
                                                 {"image", "synthetic test panorama"},
                                                 {"flops", model.flops()},
                                                 {"runs", runs.size()},
                                                 {"engine_s", engine_s}});
  if (roofline) {
    doc.peaks = load_or_measure_device_peaks(ctx);
    doc.has_peaks = true;
    std::printf("\ndevice peaks (%s):\n%s", doc.peaks.from_cache ? "cached" : "measured now", doc.peaks.table_markdown().c_str());
    const auto by_op = roofline_rows(group_records(doc.dispatches, GroupBy::Op), doc.peaks);
    std::printf("\nroofline over the medians of %zu runs: fp32 peak %.1f GFLOP/s, bandwidth %.1f GB/s\n", runs.size(),
                doc.peaks.fp32_gflops, doc.peaks.memory_gbps());
    std::fputs(roofline_table_markdown("roofline by op", by_op, 40).c_str(), stdout);
    std::fputs(roofline_table_markdown("roofline by stage", roofline_rows(group_records(doc.dispatches, GroupBy::TopStage), doc.peaks), 40).c_str(), stdout);
    std::fputs(roofline_table_markdown("roofline by sub-stage", roofline_rows(group_records(doc.dispatches, GroupBy::Stage), doc.peaks), 25).c_str(), stdout);
    if (!o.svg.empty()) {
      std::ofstream(o.svg, std::ios::trunc) << roofline_svg("pagc roofline: " + ctx.caps().name + ", " + std::to_string(W) +
                                                              "x" + std::to_string(H) + " PAGCNet", by_op, doc.peaks);
      std::printf("roofline plot: %s\n", o.svg.c_str());
    }
  }
  if (!o.json.empty()) {
    write_profile_json(o.json, doc);
    std::printf("profile: %s\n", o.json.c_str());
  }
}

// --cold: fresh cache folders, pointed at by the variables Mesa and pagc read, before the
// driver loads; removed again when the benchmark ends.
class ColdCaches {
 public:
  explicit ColdCaches(bool on) {
    if (!on) return;
    char tmpl[] = "/tmp/pagc-bench-cold-XXXXXX";
    if (!mkdtemp(tmpl)) throw Error(ErrorKind::BadFile, "--cold: cannot create a temporary folder under /tmp");
    dir_ = tmpl;
    std::filesystem::create_directories(dir_ + "/mesa");
    std::filesystem::create_directories(dir_ + "/pagc");
    setenv("MESA_SHADER_CACHE_DIR", (dir_ + "/mesa").c_str(), 1);
    setenv("PAGC_CACHE_DIR", (dir_ + "/pagc").c_str(), 1);
  }
  ~ColdCaches() {
    std::error_code ec;
    if (!dir_.empty()) std::filesystem::remove_all(dir_, ec);
  }
  std::string describe() const { return dir_.empty() ? "as configured" : "fresh (" + dir_ + ", --cold)"; }

 private:
  std::string dir_;
};

}  // namespace

int cmd_network(const NetworkBenchOptions& o) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress lines as they happen, also into a file
  if (!o.profile && (o.roofline || !o.json.empty() || !o.svg.empty())) {
    std::fprintf(stderr, "pagc-bench: --roofline, --json and --svg need --profile\n");
    return 2;
  }
  ColdCaches cold(o.cold);
  const auto process_start = Clock::now();  // time to the steady state counts from here
  ContextOptions co;
  co.device = o.device;
  co.kernels = o.kernels;
  co.precision = o.precision;
  Context ctx(co);
  const double rss_context = current_rss_gib();
  auto t0 = Clock::now();
  std::unique_ptr<PagcnetRuntime> model;
  if (!o.model.empty()) {
    model = PagcnetRuntime::from_file(ctx, o.model);
  } else {
    ModelConfig cfg;
    cfg.img_h = o.size;
    cfg.embed_dim = o.embed_dim;
    model = PagcnetRuntime::seeded(ctx, cfg, o.seed);
  }
  const double load_s = seconds_since(t0);
  const double rss_loaded = current_rss_gib();
  const int H = model->config().img_h, W = 2 * H;
  t0 = Clock::now();
  const double c0 = cpu_seconds();
  model->prepare(0, ModelOptions{false, o.profile});
  const double prepare_s = seconds_since(t0), prepare_cpu = cpu_seconds() - c0;
  const double rss_prepared = current_rss_gib();

  const auto input = normalise_rgb(synthetic_test_panorama(H), model->config().input_norm);

  std::printf("device: %s\n", ctx.caps().banner().c_str());
  std::printf("model: %s\n", describe(model->config()).c_str());
  std::printf("weights %.1f MiB, activations %.1f MiB (planned, peak), %.2f GFLOP per inference, %u dispatches, "
              "%u barriers\n",
              model->weight_bytes() / 1048576.0, model->activation_bytes() / 1048576.0, model->flops() * 1e-9,
              model->recording().dispatch_count(), model->recording().barrier_count());
  std::printf("load %.2f s, prepare (graph, pipelines, record) %.2f s wall / %.2f s CPU\n", load_s, prepare_s,
              prepare_cpu);
  std::printf("kernels %s; precision %s; %zu pipelines created; caches: %s\n", to_string(ctx.kernel_preference()),
              to_string(ctx.storage_type()), ctx.pipeline_count(), cold.describe().c_str());

  // Every run in order (first, warm-up, timed): its length and when it ended, for the steady state.
  std::vector<double> run_s, run_end_s;
  const auto timed_run = [&]() {
    const auto t = Clock::now();
    NetworkOutputs result = model->run(input);
    run_s.push_back(seconds_since(t));
    run_end_s.push_back(seconds_since(process_start));
    return result;
  };
  NetworkOutputs out = timed_run();
  std::fflush(stdout);
  std::printf("first run (includes lavapipe's first-use shader compile): %.2f s\n", run_s.front());
  // On a CPU driver device memory and compiled pipelines are process memory too; malloc_trim
  // after prepare gave back only 0.05 GiB (measured), so these are live, not fragmentation.
  std::printf("resident memory: %.2f GiB with the context, %.2f after loading weights, %.2f after prepare, "
              "%.2f after the first run\n",
              rss_context, rss_loaded, rss_prepared, current_rss_gib());
  for (int i = 1; i < o.warmup; ++i) timed_run();

  std::vector<double> engine_s, engine_cpu, ref_s;
  std::vector<std::vector<DispatchRecord>> profiled_runs;  // every timed run's records, for --roofline / --json
  ReferenceRun ref;
  double ref_rss = 0;
  for (int round = 0; round < o.rounds; ++round) {
    for (int i = 0; i < o.runs; ++i) {
      const double c = cpu_seconds();
      out = timed_run();
      engine_s.push_back(run_s.back());
      engine_cpu.push_back(cpu_seconds() - c);
      if (o.profile) profiled_runs.push_back(model->recording().records());
    }
    if (o.reference) {
      ref = run_reference(o);
      if (!ref.ok) {
        std::fprintf(stderr, "pagc-bench: %s\n", ref.error.c_str());
        return 1;
      }
      ref_s.insert(ref_s.end(), ref.forward_s.begin(), ref.forward_s.end());
      ref_rss = std::max(ref_rss, ref.rss_gib);
    }
  }
  const double rss = peak_rss_gib();
  std::printf("\nengine runs (s):");
  for (double s : engine_s) std::printf(" %.2f", s);
  const double med = median(engine_s);
  std::printf("\nengine median %.3f s (%.1f GFLOP/s effective), CPU time per run %.2f s; peak RSS %.2f GiB "
              "\n",
              med, model->flops() * 1e-9 / med, median(engine_cpu), rss);
  // The steady state: the first run within 10 % of the warm median, counted from before the
  // Vulkan context (so context, load, prepare and every compile are in it).
  for (size_t i = 0; i < run_s.size(); ++i)
    if (run_s[i] <= 1.1 * med) {
      std::printf("time to the steady state (process start to the end of the first run within 10 %% of the "
                  "median, run %zu): %.2f s\n",
                  i + 1, run_end_s[i]);
      break;
    }
  double dsum = 0;
  for (float d : out.depth) dsum += d;
  std::printf("D_p mean %.4f m over %d×%d", dsum / out.depth.size(), H, W);
  if (out.fusion) std::printf("; h_c %.4f m, h_u %.4f m", out.fusion->camera_height, out.fusion->ceiling_distance);
  std::printf("\n");
  if (o.reference) {
    std::printf("reference runs (s):");
    for (double s : ref_s) std::printf(" %.2f", s);
    const double rmed = median(ref_s);
    std::printf("\nPyTorch reference median %.3f s, peak RSS %.2f GiB (%d threads)\n", rmed, ref_rss, o.threads);
    std::printf("PyTorch's last process: %.2f s in all, init + build %.2f s, first forward %.2f s\n", ref.process_s,
                ref.init_s, ref.forward_s.front());
    std::printf("ratio engine / PyTorch: time %.2f, peak RSS %.2f\n", med / rmed, rss / ref_rss);
  }
  double la[3] = {0, 0, 0};
  if (getloadavg(la, 3) == 3) std::printf("load average at the end: %.2f %.2f %.2f\n", la[0], la[1], la[2]);

  if (o.profile) {
    const auto& recs = model->recording().records();
    double total = 0;
    for (const auto& r : recs) total += std::max(0.0, r.gpu_ms);
    std::printf("\nlast run: %.1f ms in %zu dispatches (sum of timestamp intervals)\n", total, recs.size());
    std::fputs(profile_table_markdown("by op", group_records(recs, GroupBy::Op), total, 40).c_str(), stdout);
    std::fputs(profile_table_markdown("by stage", group_records(recs, GroupBy::TopStage), total, 40).c_str(), stdout);
    roofline_report(ctx, o, *model, profiled_runs, engine_s);
  }
  return 0;
}

}  // namespace pagc::bench
