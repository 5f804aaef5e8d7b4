#include "ops/sinusoidal_table.h"

#include <cmath>
#include <string>

#include "ops/op_util.h"

namespace pagc::ops {
namespace {
void check(int64_t d, int64_t L) {
  require(d > 0 && d % 2 == 0, "sinusoidal_table", "width d must be positive and even, got " + std::to_string(d));
  require(L > 0, "sinusoidal_table", "length L must be positive, got " + std::to_string(L));
}

double angle(int64_t p, int64_t c, int64_t d) {
  const double rate = std::exp(static_cast<double>(c - c % 2) * (-std::log(10000.0) / static_cast<double>(d)));
  return static_cast<double>(p) * rate;
}

float value(int64_t p, int64_t c, int64_t d) {
  const double a = angle(p, c, d);
  return static_cast<float>(c % 2 == 0 ? std::sin(a) : std::cos(a));
}
}  // namespace

std::vector<float> sinusoidal_table(int64_t d, int64_t L) {
  check(d, L);
  std::vector<float> t(static_cast<size_t>(d * L));
  for (int64_t c = 0; c < d; ++c)
    for (int64_t p = 0; p < L; ++p) t[c * L + p] = value(p, c, d);
  return t;
}

std::vector<float> sinusoidal_table_tokens(int64_t L, int64_t d) {
  check(d, L);
  std::vector<float> t(static_cast<size_t>(d * L));
  for (int64_t p = 0; p < L; ++p)
    for (int64_t c = 0; c < d; ++c) t[p * d + c] = value(p, c, d);
  return t;
}

}  // namespace pagc::ops
