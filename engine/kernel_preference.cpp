#include "engine/kernel_preference.h"

#include <cstdlib>

#include "base/error.h"

namespace pagc {

const char* to_string(KernelPreference k) { return k == KernelPreference::FastStart ? "fast-start" : "fast-run"; }

KernelPreference parse_kernel_preference(const std::string& name) {
  if (name == "fast-run") return KernelPreference::FastRun;
  if (name == "fast-start") return KernelPreference::FastStart;
  throw Error(ErrorKind::InvalidArgument,
              "unknown kernel preference '" + name + "' (PAGC_KERNELS / --kernels): expected fast-run or fast-start");
}

KernelPreference requested_kernel_preference(const std::string& requested, bool cpu_driver) {
  if (!requested.empty()) return parse_kernel_preference(requested);
  const char* e = std::getenv("PAGC_KERNELS");
  if (e && *e) return parse_kernel_preference(e);
  return cpu_driver ? KernelPreference::FastStart : KernelPreference::FastRun;
}

}  // namespace pagc
