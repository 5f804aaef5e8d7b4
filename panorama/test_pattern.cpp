#include "panorama/test_pattern.h"

#include <cstdlib>

#include "base/error.h"

namespace pagc {

RgbImage synthetic_test_panorama(int h) {
  if (h < 2 || h % 16 != 0 || h > 16384)
    throw Error(ErrorKind::InvalidArgument, "test panorama height must be a multiple of 16 in [16, 16384], got " +
                                                std::to_string(h));
  const int64_t H = h, W = 2 * h;
  // T(n, P) = |2·(n mod P) − P|, a triangle wave in [0, P]; every period divides W (seamless).
  auto tri = [](int64_t n, int64_t p) { return std::llabs(2 * (n % p) - p); };
  RgbImage img;
  img.height = h;
  img.width = static_cast<int>(W);
  img.rgb.resize(static_cast<size_t>(H * W * 3));
  for (int64_t y = 0; y < H; ++y)
    for (int64_t x = 0; x < W; ++x) {
      uint8_t* p = &img.rgb[static_cast<size_t>((y * W + x) * 3)];
      p[0] = static_cast<uint8_t>(16 + tri(x, W) * 160 / W + tri(y, H / 2) * 64 / (H / 2));
      p[1] = static_cast<uint8_t>(24 + tri(x + 3 * y, W / 8) * 192 / (W / 8));
      p[2] = static_cast<uint8_t>(32 + tri(2 * x + y, W / 4) * 96 / (W / 4) + y * 96 / H);
    }
  return img;
}

}  // namespace pagc
