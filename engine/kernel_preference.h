#pragma once
// Which of two correct kernel families an op prefers where the device can run both: the one
// that runs fastest once compiled (fully unrolled bodies specialised per layer shape), or the
// one that starts fastest (rolled loops, shapes as push constants, one pipeline per epilogue).
// On a CPU driver the first costs seconds of JIT per pipeline (docs/PERFORMANCE.md); a process
// that runs one image pays that once and never wins it back.
//
// A preference only: every op still chooses within the device's limits and features, and an op
// without a fast-start variant ignores it. Selected by ContextOptions::kernels, else
// $PAGC_KERNELS; default fast-start on CPU drivers (where the JIT bill is paid per process and
// is larger than many runs' savings, docs/PERFORMANCE.md), fast-run elsewhere.
#include <string>

namespace pagc {

enum class KernelPreference { FastRun, FastStart };

const char* to_string(KernelPreference k);  // "fast-run", "fast-start"
// "fast-run" or "fast-start"; anything else is an InvalidArgument error naming both.
KernelPreference parse_kernel_preference(const std::string& name);
// `requested` if non-empty, else $PAGC_KERNELS if set, else FastStart on a CPU driver and
// FastRun on other devices.
KernelPreference requested_kernel_preference(const std::string& requested, bool cpu_driver);

}  // namespace pagc
