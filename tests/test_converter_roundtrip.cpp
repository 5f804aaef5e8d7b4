// The checkpoint converter end to end (tools/convert/pagc_convert.py, /usr/bin/python3 with
// Debian's python3-torch): a PyTorch .pth in, the engine's output out.
// - the project's reference: weights → reference model → torch.save(state_dict) wrapped the
//   DataParallel way → convert → the engine's outputs equal those from the original file bit for bit;
// - the official-module golden (shared/golden/tiny64/pagcnet.pth) → convert → the engine against
//   the official modules' own outputs (shared/golden/tiny64/run/*.npy), relative L2 ≤ 1e-5.
// pagc-portability: the converted checkpoints run by the engine, on every device configuration
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "api/model_input.h"
#include "panorama/image_input.h"
#include "panorama/output/npy_writer.h"
#include "network/pagcnet_runtime.h"
#include "network/weights/safetensors.h"
#include "test_support.h"

using namespace pagc;
namespace fs = std::filesystem;

namespace {

bool have_torch() {
  static const bool ok = std::system("/usr/bin/python3 -c 'import torch' > /dev/null 2>&1") == 0;
  return ok;
}

#define REQUIRE_TORCH()                                                                                  \
  if (!have_torch())                                                                                     \
  GTEST_SKIP() << "needs /usr/bin/python3 with PyTorch (apt-get install python3-torch); "                \
                  "tools/scripts/install_deps.sh --test installs it"

// One folder per CTest entry of this file: its @swiftshader and @vulkan-min runs go side by side
// under ctest -j, and each removes its folder first.
std::string entry_folder() {
  std::string name = "converter_roundtrip";
  for (const char* var : {"PAGC_EXPECT_DEVICE", "PAGC_DEVICE_LIMITS", "PAGC_KERNELS"})
    if (const char* v = std::getenv(var); v && *v) name += std::string("@") + v;
  return name;
}

fs::path scratch(const std::string& name) {
  const char* b = std::getenv("PAGC_BINARY_DIR");
  fs::path d = fs::path(b && *b ? b : fs::temp_directory_path().string()) / entry_folder() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

int run(const std::string& cmd) {
  std::printf("  $ %s\n", cmd.c_str());
  std::fflush(stdout);
  return std::system((cmd + " 2>&1").c_str());
}

NetworkOutputs infer(const std::string& weights, const std::string& png) {
  auto model = PagcnetRuntime::from_file(test::context(), weights);
  ModelOptions o;
  o.keep_stages = true;
  o.fusion = false;
  model->prepare(0, o);
  return model->run(normalise_rgb(load_panorama(png), model->config().input_norm));
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

}  // namespace

TEST(ConverterRoundTrip, ReferenceStateDictThroughPthGivesTheSameOutputs) {
  REQUIRE_TORCH();
  const std::string src = test::source_dir();
  const std::string golden = src + "/tests/data/golden_tiny";
  const fs::path d = scratch("reference");
  const std::string pth = (d / "tiny.pth").string(), out = (d / "tiny.safetensors").string();
  ASSERT_EQ(run("/usr/bin/python3 " + src + "/tools/reference/export_pth.py " + golden +
                "/weights.safetensors -o " + pth + " --wrap state_dict --module-prefix"),
            0);
  ASSERT_EQ(run("/usr/bin/python3 " + src + "/tools/convert/pagc_convert.py " + pth + " -o " + out), 0);
  const NetworkOutputs a = infer(golden + "/weights.safetensors", golden + "/image.png");
  const NetworkOutputs b = infer(out, golden + "/image.png");
  // Every tensor of the original comes back bit for bit; the .pth adds what torch saves beside
  // them (the TransEn `pos` buffers; num_batches_tracked is dropped by the converter).
  const SafeTensors orig = SafeTensors::open(golden + "/weights.safetensors");
  const SafeTensors conv = SafeTensors::open(out);
  size_t extra = 0;
  for (const auto& name : conv.names()) {
    if (!orig.has(name)) {
      EXPECT_NE(name.find(".pos"), std::string::npos) << "unexpected tensor " << name;
      ++extra;
      continue;
    }
    EXPECT_TRUE(same_bits(orig.float32(name), conv.float32(name))) << name;
  }
  EXPECT_EQ(conv.names().size(), orig.names().size() + extra);
  EXPECT_EQ(extra, 2u);  // layout and pose TransEn tables
  // The backbone and region heads read identical weights: identical outputs.
  EXPECT_TRUE(same_bits(a.depth, b.depth));
  EXPECT_TRUE(same_bits(a.seg_bg, b.seg_bg));
  EXPECT_TRUE(same_bits(a.seg_ir, b.seg_ir));
  // The layout and pose decoders now read torch's float32 `pos` table from the file instead of
  // the engine's own (sinusoidal_table, computed in double): last-bit differences only.
  EXPECT_LE(test::rel_l2(b.layout, a.layout), 1e-6);
  ASSERT_TRUE(b.has_pose);
  EXPECT_LE(test::rel_l2({b.pose[0], b.pose[1]}, {a.pose[0], a.pose[1]}), 1e-6);
}

TEST(ConverterRoundTrip, ConverterRefusesAMismatchUnlessTold) {
  REQUIRE_TORCH();
  const std::string src = test::source_dir();
  const fs::path d = scratch("refuse");
  const std::string pth = (d / "extra.pth").string();
  // A state dict with one unknown key: exit 2 (refused), then accepted with --drop-unknown.
  const std::string script = (d / "make_extra.py").string();
  {
    std::ofstream f(script);
    f << "import sys\nsys.path.insert(0, '" << src << "/tools/reference')\n"
      << "import torch, safetensors_io\n"
      << "sd = {k: torch.from_numpy(v) for k, v in safetensors_io.load('" << src
      << "/tests/data/golden_tiny/weights.safetensors').items()}\n"
      << "sd['head.extra.weight'] = torch.zeros(3)\n"
      << "torch.save(sd, '" << pth << "')\n";
  }
  ASSERT_EQ(run("/usr/bin/python3 " + script), 0);
  const std::string conv = "/usr/bin/python3 " + src + "/tools/convert/pagc_convert.py " + pth + " -o " +
                           (d / "out.safetensors").string();
  const int refused = run(conv);
  ASSERT_TRUE(WIFEXITED(refused));
  EXPECT_EQ(WEXITSTATUS(refused), 2);
  EXPECT_FALSE(fs::exists(d / "out.safetensors")) << "a refused conversion must not leave a file";
  EXPECT_EQ(run(conv + " --drop-unknown"), 0);
  EXPECT_TRUE(fs::exists(d / "out.safetensors"));
}

TEST(ConverterRoundTrip, OfficialModulesCheckpointMatchesTheirOutputs) {
  REQUIRE_TORCH();
  const std::string shared = test::shared_dir();
  if (shared.empty() || !fs::exists(shared + "/golden/tiny64/pagcnet.pth"))
    GTEST_SKIP() << "needs ../shared/golden/tiny64 (the official-module golden), not found";
  const std::string g = shared + "/golden/tiny64";
  const fs::path d = scratch("official");
  const std::string out = (d / "tiny64.safetensors").string();
  ASSERT_EQ(run("/usr/bin/python3 " + test::source_dir() + "/tools/convert/pagc_convert.py " + g +
                "/pagcnet.pth -o " + out),
            0);
  const NetworkOutputs o = infer(out, g + "/image.png");
  auto ref = [&](const std::string& n) { return output::read_npy_f32(g + "/run/" + n + ".npy").values; };
  auto expect = [&](const std::string& n, const std::vector<float>& got) {
    const double e = test::rel_l2(got, ref(n));
    std::printf("  %-10s rel L2 vs the official modules %.3g\n", n.c_str(), e);
    EXPECT_LE(e, 1e-5) << n;
  };
  expect("depth", o.depth);
  expect("seg_bg", o.seg_bg);
  expect("seg_ir", o.seg_ir);
  expect("layout", o.layout);
  expect("pose", {o.pose[0], o.pose[1]});
}
