#pragma once
// Small measurement helpers shared by the pagc-bench subcommands.
#include <string>
#include <vector>

namespace pagc::bench {

// The median (mean of the middle two for an even count); 0 for none.
double median(std::vector<double> values);
// User + system CPU time of this process (all its threads, lavapipe's workers included), in ms.
double process_cpu_ms();
// /proc/cpuinfo's first "model name", or "unknown CPU".
std::string cpu_model();

}  // namespace pagc::bench
