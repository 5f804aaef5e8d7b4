#pragma once
// The deterministic H×2H test panorama of tools/reference/make_goldens.py (synthetic_panorama),
// integer arithmetic only, so the engine, its benchmarks and the PyTorch reference feed the
// network the same bytes (tests/data/README.md gives the formula and its FNV-1a digest).
#include "panorama/image_input.h"

namespace pagc {

RgbImage synthetic_test_panorama(int height);

}  // namespace pagc
