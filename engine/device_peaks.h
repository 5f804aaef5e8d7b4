#pragma once
// What this device can do, measured by small microkernels (shaders/peak_*.comp), so a profile
// can say how far each kernel is from it (engine/roofline.h). Every number comes with the method
// that produced it, so it can be checked.
#include <string>
#include <vector>

namespace pagc {

class Context;

struct PeakLine {
  std::string name;    // "fp32", "read", ...
  double value = 0;    // in `unit`; 0 when not measured
  std::string unit;    // "GFLOP/s", "GB/s", "us"
  std::string method;  // how: kernel, sizes, what is counted, repetitions
};

struct DevicePeaks {
  double fp32_gflops = 0;
  double fp16_gflops = 0;  // 0: the device has no shaderFloat16
  double read_gbps = 0;    // storage buffer, read only
  double copy_gbps = 0;    // storage buffer, read + write counted
  double texel_gbps = 0;   // RGBA32F uniform texel buffer fetches
  double shared_gbps = 0;  // shared-memory reads
  double dispatch_us = 0;  // one near-empty dispatch in a command buffer
  double barrier_us = 0;   // one buffer memory barrier between such dispatches
  std::vector<PeakLine> lines;  // the same numbers with their method, in the order above
  std::string key;              // device, driver and build (engine/device_peaks_cache.h)
  bool from_cache = false;

  // The bandwidth bound of a roofline: the better of storage read and texel fetch.
  double memory_gbps() const { return read_gbps > texel_gbps ? read_gbps : texel_gbps; }
  // Markdown table: | peak | value | unit | method |.
  std::string table_markdown() const;
};

// Runs every microkernel (a few seconds on lavapipe; best of several repetitions each, since a
// peak is what the device can reach, and other load only lowers it). Needs timestamps
// (MissingFeature otherwise).
DevicePeaks measure_device_peaks(Context& ctx);

}  // namespace pagc
