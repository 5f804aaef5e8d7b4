#pragma once
// `pagc-bench upsample`: the host-side resampling that `pagc infer --output-size original` runs
// after the network (docs/RESAMPLING.md), timed on a rendered room: the edge-aware (joint
// bilateral) depth upsampler against the plain bilinear one as the baseline, interleaved in
// every round so both see the same machine load.
#include <string>

namespace pagc::bench {

struct UpsampleBenchOptions {
  std::string from = "256x128";  // the model's output size (the default model's)
  std::string to = "2048x1024";  // the photo's size
  int runs = 5, warmup = 1, rounds = 3;
  uint64_t seed = 5;             // the rendered room
};

int cmd_upsample(const UpsampleBenchOptions& o);

}  // namespace pagc::bench
