// The public C++ API (api/pagc.h) on the tiny golden model: what a run returns, that it
// agrees with the lower-level PagcnetRuntime, and the documented thread rules: one Engine shared by
// Models on several threads (parallel), and one Model called from several threads (serialised).
// pagc-sanitize: whole pipeline, threads
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "api/model_input.h"
#include "api/internal/pagc_internal.h"
#include "network/pagcnet_runtime.h"
#include "test_support.h"

using namespace pagc;

namespace {

std::string tiny_dir() { return test::source_dir() + "/tests/data/golden_tiny"; }

Engine& engine() {
  static Engine e;  // validation follows $PAGC_VALIDATION, which the test harness sets
  return e;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// The outputs of two runs, bit for bit (timings aside).
bool same_result(const Result& a, const Result& b) {
  const bool layout_same = a.layout.has_value() == b.layout.has_value() &&
                           (!a.layout || (same_bits(a.layout->phi_ceil, b.layout->phi_ceil) &&
                                          same_bits(a.layout->phi_floor, b.layout->phi_floor) &&
                                          same_bits(a.layout->corner_logit, b.layout->corner_logit)));
  return same_bits(a.predicted_depth, b.predicted_depth) && same_bits(a.fused_depth, b.fused_depth) &&
         same_bits(a.background_depth, b.background_depth) && same_bits(a.fusion_weight, b.fusion_weight) &&
         same_bits(a.background_prob, b.background_prob) && same_bits(a.irregular_prob, b.irregular_prob) &&
         layout_same && std::memcmp(&a.camera_height, &b.camera_height, sizeof(double)) == 0 &&
         a.pose_camera_height == b.pose_camera_height;
}

}  // namespace

TEST(Api, RunReturnsEveryOutputOfTheFullModel) {
  Model model(engine(), tiny_dir() + "/weights.safetensors");
  EXPECT_EQ(model.input_height(), 64);
  EXPECT_EQ(model.input_width(), 128);
  EXPECT_GT(model.flops(), 0u);
  EXPECT_GT(model.parameters(), 100000u);
  EXPECT_GT(model.device_bytes(), model.parameters() * 4);
  const Result r = model.run(tiny_dir() + "/image.png");
  const size_t n = 64 * 128;
  ASSERT_EQ(r.height, 64);
  ASSERT_EQ(r.width, 128);
  for (const auto* v : {&r.predicted_depth, &r.fused_depth, &r.background_depth, &r.background_valid,
                        &r.fusion_weight, &r.background_prob, &r.irregular_prob})
    ASSERT_EQ(v->size(), n);
  for (size_t i = 0; i < n; ++i) {
    ASSERT_TRUE(std::isfinite(r.fused_depth[i]));
    ASSERT_GE(r.fusion_weight[i], 0.0f);
    ASSERT_LE(r.fusion_weight[i], 1.0f);
    ASSERT_GT(r.background_prob[i], 0.0f);
    ASSERT_LT(r.background_prob[i], 1.0f);
    // D_f = w·D_b + (1 − w)·D_p, fp32 (docs/spec/GEOMETRY.md §5.1).
    const double want = r.fusion_weight[i] * double(r.background_depth[i]) +
                        (1.0 - r.fusion_weight[i]) * double(r.predicted_depth[i]);
    ASSERT_NEAR(r.fused_depth[i], want, 1e-5 * std::abs(want) + 1e-6) << i;
  }
  ASSERT_TRUE(r.layout.has_value());
  EXPECT_EQ(r.layout->phi_ceil.size(), 128u);
  ASSERT_TRUE(r.pose_camera_height.has_value());
  EXPECT_TRUE(std::isfinite(r.camera_height));
  EXPECT_GT(r.timings.gpu_ms, 0.0);
  EXPECT_GE(r.timings.total_ms, r.timings.gpu_ms);

  // The same numbers as the lower layer, bit for bit.
  auto low = PagcnetRuntime::from_file(internal::context(engine()), tiny_dir() + "/weights.safetensors");
  low->prepare();
  const NetworkOutputs o = low->run(normalise_rgb(load_panorama(tiny_dir() + "/image.png"), InputNorm::ImageNet));
  EXPECT_TRUE(same_bits(r.predicted_depth, o.depth));
  EXPECT_TRUE(same_bits(r.fused_depth, o.fused_depth()));
  ASSERT_TRUE(o.room.has_value());
  EXPECT_EQ(r.camera_height, o.room->h_c);
}

TEST(Api, AnyTwoToOneSizeIsResizedAndOtherShapesAreRefused) {
  Model model(engine(), tiny_dir() + "/weights.safetensors");
  RgbImage big = resize_rgb(load_panorama(tiny_dir() + "/image.png"), 256, 128);
  const Result r = model.run(big);
  EXPECT_EQ(r.width, 128);
  RgbImage broken = big;
  broken.rgb.resize(10);
  try {
    model.run(broken);
    FAIL() << "a truncated image was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
    EXPECT_NE(std::string(e.what()).find("not 8-bit RGB"), std::string::npos) << e.what();
  }
  EXPECT_THROW(model.run(std::string("/nonexistent/room.png")), Error);
}

// The layout decoding's peak window (HorizonNet's r) must be a fraction in (0, 0.5]; the model
// refuses anything else when it loads, naming the option.
TEST(Api, ACornerWindowOutsideItsRangeIsRefused) {
  for (double f : {0.0, -0.05, 0.75, double(NAN)}) {
    SCOPED_TRACE(f);
    ModelLoadOptions o;
    o.decode.peak_window_fraction = f;
    try {
      Model m(engine(), tiny_dir() + "/weights.safetensors", o);
      FAIL() << "corner window " << f << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
      EXPECT_NE(std::string(e.what()).find("corner window"), std::string::npos) << e.what();
    }
  }
}

TEST(Api, ModelsOnOneEngineRunInParallelThreads) {
  const RgbImage img = load_panorama(tiny_dir() + "/image.png");
  Model a(engine(), tiny_dir() + "/weights.safetensors");
  Model b(engine(), tiny_dir() + "/weights.safetensors");
  const Result want = a.run(img);
  // Every run of both threads (not only the last) gives the single-thread result, all outputs.
  std::vector<Result> ra(3), rb(3);
  std::thread ta([&] {
    for (auto& r : ra) r = a.run(img);
  });
  std::thread tb([&] {
    for (auto& r : rb) r = b.run(img);
  });
  ta.join();
  tb.join();
  for (size_t i = 0; i < ra.size(); ++i) {
    EXPECT_TRUE(same_result(ra[i], want)) << "thread a, run " << i;
    EXPECT_TRUE(same_result(rb[i], want)) << "thread b, run " << i;
  }
}

TEST(Api, OneModelCalledFromSeveralThreadsIsSerialised) {
  const RgbImage img = load_panorama(tiny_dir() + "/image.png");
  Model m(engine(), tiny_dir() + "/weights.safetensors");
  const Result want = m.run(img);
  std::vector<Result> got(4);
  std::vector<std::thread> ts;
  for (int t = 0; t < 4; ++t) ts.emplace_back([&, t] { got[t] = m.run(img); });
  for (auto& t : ts) t.join();
  for (const auto& r : got) EXPECT_TRUE(same_result(r, want));
}

// EngineOptions::limits_profile clamps what the engine believes of the device, whatever
// $PAGC_DEVICE_LIMITS says; an unknown profile is an InvalidArgument error naming the known ones.
TEST(Api, LimitsProfileClampsTheDevice) {
  EngineOptions o;
  o.limits_profile = "vulkan-min";
  Engine min(o);
  EXPECT_EQ(internal::device_caps(min).limits_profile, "vulkan-min");
  EXPECT_LE(internal::device_caps(min).max_texel_buffer_elements, 65536u);
  EXPECT_LE(internal::device_caps(min).max_compute_shared_memory, 16384u);
  EXPECT_LE(internal::device_caps(min).max_workgroup_invocations, 128u);
  EXPECT_GE(internal::device_caps(min).min_storage_buffer_offset_alignment, 256u);
  EXPECT_FALSE(internal::device_caps(min).storage_16bit);
  // The embedded-GPU profiles (engine/limits_profile.cpp): only lower what the driver reports.
  EngineOptions as_reported;
  as_reported.limits_profile = "none";
  const DeviceCaps real = internal::device_caps(Engine(as_reported));  // a copy: the engine goes
  o.limits_profile = "mali-g57";
  Engine mali(o);
  const DeviceCaps& m = internal::device_caps(mali);
  EXPECT_EQ(m.limits_profile, "mali-g57");
  EXPECT_LE(m.max_texel_buffer_elements, 65536u);
  EXPECT_LE(m.max_workgroup_invocations, 512u);
  EXPECT_LE(m.max_compute_shared_memory, 32768u);
  EXPECT_GE(m.min_storage_buffer_offset_alignment, 64u);
  EXPECT_EQ(m.storage_16bit, real.storage_16bit);  // Mali has 16-bit storage: kept as reported
  EXPECT_FALSE(m.push_descriptors);
  o.limits_profile = "adreno-610";
  Engine adreno(o);
  const DeviceCaps& a = internal::device_caps(adreno);
  EXPECT_LE(a.max_compute_shared_memory, 16384u);
  EXPECT_LE(a.max_workgroup_invocations, 1024u);
  EXPECT_LE(a.max_workgroup_size[2], 64u);
  EXPECT_GE(a.min_texel_buffer_offset_alignment, 64u);
  EXPECT_FALSE(a.storage_16bit);
  EXPECT_EQ(a.subgroup_shuffle, real.subgroup_shuffle);
  o.limits_profile = "none";
  Engine none(o);
  EXPECT_EQ(internal::device_caps(none).limits_profile, "");
  o.limits_profile = "adreno";
  try {
    Engine bad(o);
    ADD_FAILURE() << "an unknown profile was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
    EXPECT_NE(std::string(e.what()).find("unknown device limits profile 'adreno'"), std::string::npos) << e.what();
  }
}

// EngineOptions::kernels picks the kernel family; the default follows $PAGC_KERNELS, else the
// device type (fast-start on CPU drivers). Both families give the same outputs (the tiny golden
// model, relative L2 ≤ 1e-5: different summation orders in fp32); a bad name is an error.
TEST(Api, KernelPreferenceChoosesTheFamilyAndKeepsTheResult) {
  const char* env = std::getenv("PAGC_KERNELS");
  const bool cpu = internal::device_caps(engine()).type == VK_PHYSICAL_DEVICE_TYPE_CPU;
  EXPECT_EQ(engine().kernels(), env && *env ? std::string(env) : std::string(cpu ? "fast-start" : "fast-run"));
  std::vector<Result> results;
  for (const char* k : {"fast-start", "fast-run"}) {
    EngineOptions o;
    o.kernels = k;
    Engine e(o);
    EXPECT_EQ(e.kernels(), k);
    Model model(e, tiny_dir() + "/weights.safetensors");
    results.push_back(model.run(tiny_dir() + "/image.png"));
  }
  EXPECT_LE(test::rel_l2(results[0].predicted_depth, results[1].predicted_depth), 1e-5);
  EXPECT_LE(test::rel_l2(results[0].fused_depth, results[1].fused_depth), 1e-5);
  EngineOptions bad;
  bad.kernels = "fastest";
  try {
    Engine e(bad);
    ADD_FAILURE() << "an unknown kernel preference was accepted";
  } catch (const Error& ex) {
    EXPECT_EQ(ex.kind(), ErrorKind::InvalidArgument);
    EXPECT_NE(std::string(ex.what()).find("unknown kernel preference 'fastest'"), std::string::npos) << ex.what();
  }
}
