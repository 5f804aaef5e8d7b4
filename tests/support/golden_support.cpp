#include "golden_support.h"

#include <stdexcept>

namespace pagc::test {

std::vector<float> avg_pool_hwc(const std::vector<float>& x, int H, int W, int C, int k) {
  const int h = H / k, w = W / k;
  std::vector<float> out(static_cast<size_t>(h) * w * C);
  for (int oy = 0; oy < h; ++oy)
    for (int ox = 0; ox < w; ++ox)
      for (int c = 0; c < C; ++c) {
        double s = 0;  // double: the fingerprint itself must not add error
        for (int dy = 0; dy < k; ++dy)
          for (int dx = 0; dx < k; ++dx)
            s += x[(static_cast<size_t>(oy * k + dy) * W + (ox * k + dx)) * C + c];
        out[(static_cast<size_t>(oy) * w + ox) * C + c] = static_cast<float>(s / (k * k));
      }
  return out;
}

std::vector<float> transpose_lc(const std::vector<float>& lc, size_t C) {
  const size_t L = lc.size() / C;
  std::vector<float> cl(lc.size());
  for (size_t l = 0; l < L; ++l)
    for (size_t c = 0; c < C; ++c) cl[c * L + l] = lc[l * C + c];
  return cl;
}

uint64_t fnv1a64(const std::vector<uint8_t>& bytes) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (uint8_t b : bytes) h = (h ^ b) * 0x100000001b3ULL;
  return h;
}

uint64_t parse_hex_u64(const std::string& s) {
  if (s.size() < 3 || s[0] != '0' || (s[1] != 'x' && s[1] != 'X'))
    throw std::invalid_argument("not a 0x hex number: '" + s + "'");
  size_t used = 0;
  const uint64_t v = std::stoull(s.substr(2), &used, 16);
  if (used != s.size() - 2) throw std::invalid_argument("not a 0x hex number: '" + s + "'");
  return v;
}

}  // namespace pagc::test
