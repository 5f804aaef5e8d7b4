// pagc_consumer MODEL.safetensors IMAGE: runs one panorama through the public API of an
// installed pagc and prints what it got. It includes api/pagc.h and nothing else of pagc, and is
// compiled with only the installed include directory on its path (no Vulkan, volk or Eigen):
// tests/test_install_consumer.cpp checks both and the values printed. Exit 0 only when the fused
// depth is H×W and finite; a pagc::Error prints its message and exits 1.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "api/pagc.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s MODEL.safetensors IMAGE\n", argv[0]);
    return 2;
  }
  int rc = 0;
  bool validation = false;
  try {
    pagc::Engine engine;  // device and validation layer follow $PAGC_DEVICE / $PAGC_VALIDATION
    validation = engine.validation_enabled();
    pagc::Model model(engine, argv[1]);
    const pagc::Result r = model.run(pagc::load_panorama(argv[2]));
    const size_t n = static_cast<size_t>(r.height) * static_cast<size_t>(r.width);
    size_t finite = 0;
    double sum = 0;
    for (float d : r.fused_depth)
      if (std::isfinite(d)) ++finite, sum += d;
    std::printf("device: %s\n", engine.device_name().c_str());
    std::printf("fused depth: %dx%d, %zu values, %zu finite, mean %.6f m\n", r.height, r.width,
                r.fused_depth.size(), finite, finite ? sum / double(finite) : NAN);
    std::printf("camera height: %.6f m, gpu %.2f ms\n", r.camera_height, r.timings.gpu_ms);
    if (r.layout)
      std::printf("layout: %s, %zu corners\n", r.layout->decoded.valid ? "valid" : "invalid",
                  r.layout->decoded.corners.corners.size());
    if (n == 0 || r.fused_depth.size() != n || finite != n) {
      std::fprintf(stderr, "pagc_consumer: fused depth is not %dx%d finite values\n", r.height, r.width);
      rc = 1;
    } else {
      std::printf("consumer ok\n");
    }
  } catch (const pagc::Error& e) {
    std::fprintf(stderr, "pagc error: %s\n", e.what());
    rc = 1;
  }
  // After the engine is gone, so messages raised while tearing down count too.
  const pagc::ValidationCounts c = pagc::validation_counts();
  std::printf("validation: %s, %llu errors, %llu warnings\n", validation ? "on" : "off",
              static_cast<unsigned long long>(c.errors), static_cast<unsigned long long>(c.warnings));
  return rc;
}
