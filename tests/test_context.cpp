// Device selection and the capability banner.
// pagc-sanitize: engine host code
#include <gtest/gtest.h>

#include "engine/caps_adjustment.h"
#include "test_support.h"

using namespace pagc;

TEST(Context, CapabilitiesAreFilled) {
  auto& ctx = test::context();
  const DeviceCaps& c = ctx.caps();
  EXPECT_FALSE(c.name.empty());
  EXPECT_GE(c.max_storage_buffer_range, 1u << 27);  // 128 MiB on lavapipe; more elsewhere
  EXPECT_GE(c.subgroup_size, 1u);
  EXPECT_GE(c.max_compute_shared_memory, 16384u);
  const std::string banner = c.banner();
  EXPECT_NE(banner.find("maxStorageBufferRange"), std::string::npos);
  EXPECT_NE(banner.find("subgroup"), std::string::npos);
  EXPECT_EQ(banner.find('\n'), std::string::npos);  // one line
}

TEST(Context, ListsDevicesAndSelectsByNameOrIndex) {
  auto devices = Context::list_devices();
  ASSERT_FALSE(devices.empty());
  ContextOptions o;
  o.quiet = true;
  o.cache_dir = "-";
  o.device = "0";
  { Context c(o); EXPECT_EQ(c.caps().name, devices[0].caps.name); }
  o.device = devices[0].caps.name.substr(0, 4);
  { Context c(o); EXPECT_NE(c.caps().name.find(o.device), std::string::npos); }
}

TEST(Context, UnknownDeviceIsAClearError) {
  ContextOptions o;
  o.quiet = true;
  o.device = "no-such-gpu-xyz";
  try {
    Context c(o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
    EXPECT_NE(std::string(e.what()).find("no device name contains 'no-such-gpu-xyz'"), std::string::npos);
  }
  o.device = "99";
  EXPECT_THROW({ Context c(o); }, Error);
}

// ContextOptions::adjust_caps may only lower what the driver reported (engine/caps_adjustment.h).
TEST(CapsAdjustment, OnlyLoweringIsAccepted) {
  DeviceCaps r;
  r.name = "dev";
  r.max_texel_buffer_elements = 65536;
  r.max_workgroup_count[1] = 65535;
  r.min_storage_buffer_offset_alignment = 16;
  r.subgroup_shuffle = true;
  r.push_descriptors = false;
  r.subgroup_size = 8;
  DeviceCaps a = r;
  a.max_texel_buffer_elements = 1024;
  a.max_workgroup_count[1] = 1;
  a.min_storage_buffer_offset_alignment = 256;
  a.subgroup_shuffle = false;
  a.quirks.loop_iteration_cap = 7;  // workarounds may change either way
  EXPECT_EQ(caps_adjustment_problems(r, a), "");

  a = r;
  a.max_texel_buffer_elements = 65537;
  EXPECT_EQ(caps_adjustment_problems(r, a), "raised max_texel_buffer_elements from 65536 to 65537");
  a = r;
  a.max_workgroup_count[1] = 70000;
  a.push_descriptors = true;
  EXPECT_EQ(caps_adjustment_problems(r, a),
            "raised max_workgroup_count[1] from 65535 to 70000, turned push_descriptors on");
  a = r;
  a.min_storage_buffer_offset_alignment = 48;  // a multiple of 16, but no power of two
  EXPECT_EQ(caps_adjustment_problems(r, a), "set min_storage_buffer_offset_alignment to 48, not a power of two");
  a = r;
  a.min_storage_buffer_offset_alignment = 8;
  EXPECT_EQ(caps_adjustment_problems(r, a), "lowered min_storage_buffer_offset_alignment from 16 to 8");
  r.quirks.loop_iteration_cap = 65535;  // lavapipe's
  a = r;
  a.quirks.loop_iteration_cap = 1000;  // tighter: fine
  EXPECT_EQ(caps_adjustment_problems(r, a), "");
  a.quirks.loop_iteration_cap = 0;
  EXPECT_EQ(caps_adjustment_problems(r, a), "raised quirks.loop_iteration_cap from 65535 to none");
  r.quirks.loop_iteration_cap = 0;
  a = r;
  a.type = VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU;  // would change the kernel family chosen
  a.subgroup_size = 32;
  EXPECT_EQ(caps_adjustment_problems(r, a), "changed the device type, changed the subgroup size");
}

TEST(CapsAdjustment, TheContextRefusesARaiseAndAppliesALowering) {
  const DeviceCaps reported = test::context().caps();
  ContextOptions o;
  o.quiet = true;
  o.cache_dir = "-";
  o.adjust_caps = [](DeviceCaps& c) { c.max_texel_buffer_elements /= 2; };
  {
    Context c(o);
    EXPECT_EQ(c.caps().max_texel_buffer_elements, reported.max_texel_buffer_elements / 2);
  }
  // Lowered below what pagc needs of every device: refused as the device itself would be.
  o.adjust_caps = [](DeviceCaps& c) { c.compute_queue = false; };
  try {
    Context c(o);
    FAIL() << "a context without a compute queue was made";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
    EXPECT_EQ(std::string(e.what()).rfind("after ContextOptions::adjust_caps, device '" + reported.name + "' lacks ", 0), 0u)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("compute"), std::string::npos) << e.what();
  }
  o.adjust_caps = [](DeviceCaps& c) { c.max_texel_buffer_elements += 1; };
  try {
    Context c(o);
    FAIL() << "a raised limit was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
    EXPECT_EQ(std::string(e.what()),
              "ContextOptions::adjust_caps may only lower what device '" + reported.name +
                  "' reported, but it raised max_texel_buffer_elements from " +
                  std::to_string(reported.max_texel_buffer_elements) + " to " +
                  std::to_string(reported.max_texel_buffer_elements + 1));
  }
}
