#include "engine/device_peaks.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "base/error.h"
#include "engine/arena.h"
#include "engine/context.h"
#include "engine/recording.h"

namespace pagc {
namespace {

constexpr int kReps = 5;               // best of: other load only slows a run down
constexpr double kTargetMs = 25.0;     // long enough that timestamp resolution and launch do not matter
constexpr uint32_t kMaxTrips = 60000;  // under lavapipe's 65535-iteration loop cap (DeviceQuirks)

struct Push3 {
  uint32_t iters;
  float b, c;
};

Dispatch make_dispatch(const Pipeline& p, std::vector<Binding> bindings, uint32_t groups, const char* op) {
  Dispatch d;
  d.pipeline = &p;
  d.bindings = std::move(bindings);
  d.groups[0] = groups;
  d.op = op;
  d.stage = "device_peaks";
  return d;
}

// The shortest GPU time of `d` over `reps` submissions of one recording (timestamps).
double best_gpu_ms(Context& ctx, const Dispatch& d, int reps = kReps) {
  Recording rec(ctx, {true});
  rec.dispatch(d);
  double best = 1e300;
  for (int i = 0; i < reps; ++i) {
    rec.submit();
    best = std::min(best, rec.records()[0].gpu_ms);
  }
  return std::max(best, 1e-6);
}

// The shortest host time of submitting `rec` and waiting for it.
double best_submit_ms(Recording& rec, int reps) {
  double best = 1e300;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    rec.submit();
    best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

std::string fmt(const char* f, double a = 0, double b = 0, double c = 0, double d = 0) {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

// fp32 or fp16 mul-add chains: the best of 2, 4 and 8 vec4 chains per invocation, each timed with
// the trip count that makes the dispatch last about kTargetMs.
double arithmetic_peak(Context& ctx, Arena& arena, ShaderId shader, std::string* method) {
  const uint32_t groups = 512, invocations = groups * 64;
  const BufferRange out = arena.allocate(VkDeviceSize(invocations) * 16);
  auto rate = [&](uint32_t chains, uint32_t trips, double* ms) {
    PipelineDesc desc{shader, {BindKind::Storage}, {}, sizeof(Push3)};
    desc.constant(0, chains);
    Dispatch d = make_dispatch(ctx.pipeline(desc), {{out, Access::Write}}, groups, "peak_arith");
    d.push_constants(Push3{trips, 0.999f, 0.001f});  // converges to 1: no overflow, no denormals
    *ms = best_gpu_ms(ctx, d);
    return double(invocations) * trips * 8.0 * chains * 4.0 * 2.0 / (*ms * 1e6);
  };
  double ms = 0;
  const double probe = rate(4, 64, &ms);
  (void)probe;
  const uint32_t trips4 = static_cast<uint32_t>(std::clamp(64.0 * kTargetMs / ms, 16.0, double(kMaxTrips)));
  double best = 0;
  uint32_t best_chains = 0, best_trips = 0;
  for (uint32_t chains : {2u, 3u, 4u, 6u, 8u}) {
    const uint32_t trips = std::clamp<uint32_t>(trips4 * 4 / chains, 8, kMaxTrips);
    const double r = rate(chains, trips, &ms);
    if (r > best) best = r, best_chains = chains, best_trips = trips;
  }
  arena.release(out);
  *method = std::string(shaders::name(shader)) +
            fmt(": %.0f invocations x %.0f independent vec4 chains x 8 unrolled a*b+c x %.0f trips, 2 FLOP per "
                "scalar mul-add; best of 2/3/4/6/8 chains",
                invocations, best_chains, best_trips) +
            fmt(", best of %.0f dispatches (timestamps)", kReps);
  return best;
}

// Streams `bytes` of vec4s: read (a sum per invocation), copy, or texel fetch; the better of the
// two access patterns (CHUNKED 0: neighbours read neighbours; 1: a contiguous run per invocation).
double bandwidth_peak(Context& ctx, Arena& arena, ShaderId shader, bool texel, bool copy, VkDeviceSize bytes,
                      std::string* method) {
  const uint32_t n4 = static_cast<uint32_t>(bytes / 16);
  const uint32_t per = n4 >= (1u << 18) ? 64 : 8;  // vec4s per invocation, a multiple of the kernels' 8
  const uint32_t threads = n4 / per, groups = std::max(1u, threads / 64);
  const uint32_t used4 = groups * 64 * per;  // what the dispatch touches
  const BufferRange src = arena.allocate(VkDeviceSize(n4) * 16);
  const BufferRange dst = arena.allocate(copy ? VkDeviceSize(n4) * 16 : VkDeviceSize(groups) * 64 * 16);
  const BindKind kind = texel ? BindKind::UniformTexel : BindKind::Storage;
  double best_ms = 1e300;
  uint32_t best_layout = 0;
  for (uint32_t chunked : {0u, 1u}) {
    PipelineDesc desc{shader, {kind, BindKind::Storage}, {}, 4};
    desc.constant(0, chunked);
    Dispatch d = make_dispatch(ctx.pipeline(desc), {{src, Access::Read}, {dst, Access::Write}}, groups, "peak_memory");
    d.push_constants(per);
    const double ms = best_gpu_ms(ctx, d);
    if (ms < best_ms) best_ms = ms, best_layout = chunked;
  }
  const double moved = double(used4) * 16 + (copy ? double(used4) * 16 : double(groups) * 64 * 16);
  arena.release(src);
  arena.release(dst);
  *method = std::string(shaders::name(shader)) +
            fmt(": %.1f MiB of vec4s, %.0f per invocation, 8 per trip; ", double(used4) * 16 / 1048576.0, per) +
            (copy ? "bytes read + written" : "bytes read + one vec4 written per invocation") +
            "; the better of neighbours-read-neighbours and a contiguous run per invocation (here " +
            (best_layout ? "contiguous run" : "neighbours") + ")" + fmt("; best of %.0f dispatches (timestamps)", kReps);
  return moved / (best_ms * 1e6);
}

double shared_peak(Context& ctx, Arena& arena, std::string* method) {
  const uint32_t groups = 256, invocations = groups * 128;
  const BufferRange out = arena.allocate(VkDeviceSize(invocations) * 16);
  Dispatch d = make_dispatch(ctx.pipeline({ShaderId::peak_shared, {BindKind::Storage}, {}, 4}),
                             {{out, Access::Write}}, groups, "peak_shared");
  d.push_constants(uint32_t{64});
  const double probe_ms = best_gpu_ms(ctx, d, 2);
  const uint32_t trips = static_cast<uint32_t>(std::clamp(64.0 * kTargetMs / probe_ms, 16.0, double(kMaxTrips)));
  d.push_constants(trips);
  const double ms = best_gpu_ms(ctx, d);
  arena.release(out);
  *method = fmt("peak_shared: %.0f invocations (workgroups of 128 over a 2 KiB tile) x 8 unrolled vec4 reads x %.0f "
                "trips, 16 B per read; best of %.0f dispatches (timestamps)",
                invocations, trips, kReps);
  return double(invocations) * trips * 8.0 * 16.0 / (ms * 1e6);
}

// Host time of N near-empty dispatches minus that of one, per dispatch; and of N writing the same
// word (a barrier before each but the first) minus N writing distinct words, per barrier.
void overhead_peaks(Context& ctx, Arena& arena, DevicePeaks& p, std::string* dispatch_method,
                    std::string* barrier_method) {
  constexpr uint32_t N = 256;
  const VkDeviceSize align = std::max<VkDeviceSize>(ctx.binding_alignment(), 16);
  const BufferRange buf = arena.allocate(align * N);
  const Pipeline& pipe = ctx.pipeline({ShaderId::peak_tiny, {BindKind::Storage}, {}, 4});
  auto record = [&](Recording& rec, uint32_t count, bool same) {
    for (uint32_t i = 0; i < count; ++i) {
      Dispatch d = make_dispatch(pipe, {{buf.sub(same ? 0 : align * i, 16), Access::Write}}, 1, "peak_tiny");
      d.push_constants(i);
      rec.dispatch(d);
    }
  };
  Recording one(ctx), many(ctx), fenced(ctx);
  record(one, 1, false);
  record(many, N, false);
  record(fenced, N, true);
  if (many.barrier_count() != 0 || fenced.barrier_count() != N - 1)
    throw Error(ErrorKind::Internal, "device peaks: the overhead recordings have " +
                                         std::to_string(many.barrier_count()) + " and " +
                                         std::to_string(fenced.barrier_count()) + " barriers");
  constexpr int reps = 9;
  const double t1 = best_submit_ms(one, reps), tn = best_submit_ms(many, reps), tb = best_submit_ms(fenced, reps);
  arena.release(buf);
  p.dispatch_us = std::max(0.0, (tn - t1) / (N - 1) * 1000.0);
  p.barrier_us = std::max(0.0, (tb - tn) / (N - 1) * 1000.0);
  const bool below_noise = tb <= tn;
  *dispatch_method = fmt("peak_tiny (1 invocation writes 1 word): host time of a submission of %.0f dispatches minus "
                         "one of 1, per extra dispatch; best of %.0f submissions each",
                         N, reps);
  *barrier_method = fmt("%.0f peak_tiny dispatches all writing one word (%.0f barriers) minus %.0f writing distinct "
                        "words (none), per barrier; best of %.0f submissions each",
                        N, N - 1, N, reps);
  if (below_noise) *barrier_method += " (the difference was <= 0: below this measurement's noise)";
}

}  // namespace

DevicePeaks measure_device_peaks(Context& ctx) {
  const DeviceCaps& caps = ctx.caps();
  if (!caps.timestamps)
    throw Error(ErrorKind::MissingFeature,
                "measuring device peaks needs GPU timestamps, which device '" + caps.name + "' lacks");
  Arena arena(ctx, "device_peaks", VkDeviceSize(32) << 20);
  DevicePeaks p;
  std::string m;
  p.fp32_gflops = arithmetic_peak(ctx, arena, ShaderId::peak_fp32, &m);
  p.lines.push_back({"fp32", p.fp32_gflops, "GFLOP/s", m});
  if (caps.fp16_arithmetic) {
    p.fp16_gflops = arithmetic_peak(ctx, arena, ShaderId::peak_fp16, &m);
    p.lines.push_back({"fp16", p.fp16_gflops, "GFLOP/s", m});
  } else {
    p.lines.push_back({"fp16", 0, "GFLOP/s", "not measured: the device has no shaderFloat16"});
  }
  const VkDeviceSize stream = std::min<VkDeviceSize>(VkDeviceSize(64) << 20, caps.max_storage_buffer_range / 2);
  p.read_gbps = bandwidth_peak(ctx, arena, ShaderId::peak_read, false, false, stream, &m);
  p.lines.push_back({"read", p.read_gbps, "GB/s", m});
  p.copy_gbps = bandwidth_peak(ctx, arena, ShaderId::peak_copy, false, true, stream, &m);
  p.lines.push_back({"copy", p.copy_gbps, "GB/s", m});
  const VkDeviceSize texel_bytes = std::min<VkDeviceSize>(stream, caps.max_texel_buffer_elements * 16);
  p.texel_gbps = bandwidth_peak(ctx, arena, ShaderId::peak_texel, true, false, texel_bytes, &m);
  if (texel_bytes < stream) m += " (the texel buffer is limited to maxTexelBufferElements, so it may sit in cache)";
  p.lines.push_back({"texel", p.texel_gbps, "GB/s", m});
  p.shared_gbps = shared_peak(ctx, arena, &m);
  p.lines.push_back({"shared", p.shared_gbps, "GB/s", m});
  std::string bm;
  overhead_peaks(ctx, arena, p, &m, &bm);
  p.lines.push_back({"dispatch", p.dispatch_us, "us", m});
  p.lines.push_back({"barrier", p.barrier_us, "us", bm});
  return p;
}

std::string DevicePeaks::table_markdown() const {
  std::string out = "| peak | value | unit | method |\n|---|---|---|---|\n";
  for (const auto& l : lines) {
    char v[64];
    if (l.value > 0 || l.unit == "us")
      std::snprintf(v, sizeof v, l.value >= 100 ? "%.0f" : l.value >= 10 ? "%.1f" : "%.2f", l.value);
    else
      std::snprintf(v, sizeof v, "-");
    out += "| " + l.name + " | " + v + " | " + l.unit + " | " + l.method + " |\n";
  }
  return out;
}

}  // namespace pagc
