// Device selection and the capability banner.
// pagc-sanitize: engine host code
#include <gtest/gtest.h>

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
