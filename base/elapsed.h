#pragma once
// Milliseconds since a steady-clock time point: the wall times that summaries, reports and check
// mode print.
#include <chrono>

namespace pagc {

using SteadyClock = std::chrono::steady_clock;

inline double ms_since(SteadyClock::time_point t0) {
  return std::chrono::duration<double, std::milli>(SteadyClock::now() - t0).count();
}

}  // namespace pagc
