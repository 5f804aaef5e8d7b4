// gtest main for every test executable: turns on VK_LAYER_KHRONOS_validation whenever it is
// installed and fails any test during which the layer reported an error or a warning. Messages
// that come after the last test, while process-wide objects (test::context(), static engines) are
// destroyed, such as the object tracker's report of undestroyed objects at vkDestroyDevice, make
// the process exit with status 1.
#include <gtest/gtest.h>
#include <volk.h>

#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>

#include "engine/context.h"
#include "base/error.h"
#include "engine/validation.h"

namespace pagc::test {
extern uint64_t g_absorbed_errors, g_absorbed_warnings;
}

namespace {

// Constructed at the start of main, so destroyed after every static object made later (the shared
// contexts): its destructor sees the messages their destruction raised.
struct ExitCheck {
  pagc::validation::Counts at_end;
  bool armed = false;
  ~ExitCheck() {
    if (!armed) return;
    const auto now = pagc::validation::counts();
    const auto errors = now.errors - at_end.errors, warnings = now.warnings - at_end.warnings;
    if (!errors && !warnings) return;
    std::fprintf(stderr, "[validation] %llu error(s) and %llu warning(s) after the last test, while shared objects "
                 "were destroyed:\n", static_cast<unsigned long long>(errors), static_cast<unsigned long long>(warnings));
    for (const auto& m : pagc::validation::recent_messages()) std::fprintf(stderr, "  %s\n", m.c_str());
    std::fflush(stderr);
    std::_Exit(1);
  }
};
ExitCheck* g_exit_check = nullptr;

class ValidationListener : public testing::EmptyTestEventListener {
 public:
  void OnTestStart(const testing::TestInfo&) override {
    before_ = pagc::validation::counts();
    pagc::test::g_absorbed_errors = before_.errors;
    pagc::test::g_absorbed_warnings = before_.warnings;
    pagc::validation::clear_recent_messages();
  }
  void OnTestEnd(const testing::TestInfo& info) override {
    const auto now = pagc::validation::counts();
    total_absorbed_ += (pagc::test::g_absorbed_errors - before_.errors) +
                       (pagc::test::g_absorbed_warnings - before_.warnings);
    // Messages a test provoked on purpose and absorbed do not count.
    const auto errors = now.errors - pagc::test::g_absorbed_errors;
    const auto warnings = now.warnings - pagc::test::g_absorbed_warnings;
    if (errors || warnings) {
      std::string msgs;
      for (const auto& m : pagc::validation::recent_messages()) msgs += "\n  " + m;
      ADD_FAILURE() << "validation layer reported " << errors << " error(s) and " << warnings
                    << " warning(s) during " << info.test_suite_name() << "." << info.name() << msgs;
    }
  }
  void OnTestProgramEnd(const testing::UnitTest&) override {
    const auto c = pagc::validation::counts();
    std::printf("[validation] layer %s: %llu errors, %llu warnings (%llu provoked on purpose)\n",
                enabled_ ? "on" : "not installed", static_cast<unsigned long long>(c.errors),
                static_cast<unsigned long long>(c.warnings), static_cast<unsigned long long>(absorbed_total()));
    if (g_exit_check) {
      g_exit_check->at_end = c;
      g_exit_check->armed = true;
      pagc::validation::clear_recent_messages();
    }
  }
  bool enabled_ = false;

 private:
  pagc::validation::Counts before_;
  uint64_t total_absorbed_ = 0;
  uint64_t absorbed_total() const { return total_absorbed_; }
};

}  // namespace

// Under AddressSanitizer: keep the Vulkan driver and layer libraries loaded to the end (the loader
// dlcloses them at vkDestroyInstance), so that LeakSanitizer, which runs at exit, can name them
// and tests/sanitize/lsan.supp can suppress what they leak by library name. Without this their
// frames print as "<unknown module>".
void pin_vulkan_libraries() {
#if defined(PAGC_ASAN)  // the PAGC_SANITIZE build (CMakeLists.txt)
  for (const char* lib : {"libvulkan_lvp.so", "libVkLayer_khronos_validation.so"})
    (void)dlopen(lib, RTLD_LAZY | RTLD_NODELETE);
#endif
}

// PAGC_EXPECT_DEVICE (set by the @swiftshader / @vulkan-min CTest entries): every device this
// process can see must have that in its name, so a missing ICD fails instead of silently
// testing another driver.
bool device_is_as_expected() {
  const char* want = std::getenv("PAGC_EXPECT_DEVICE");
  if (!want || !*want) return true;
  try {
    const auto devices = pagc::Context::list_devices();
    for (const auto& d : devices)
      std::printf("[device] %s, limits profile %s\n", d.caps.name.c_str(),
                  d.caps.limits_profile.empty() ? "none" : d.caps.limits_profile.c_str());
    bool ok = !devices.empty();
    for (const auto& d : devices) ok = ok && d.caps.name.find(want) != std::string::npos;
    if (!ok)
      std::fprintf(stderr, "PAGC_EXPECT_DEVICE=%s, but the devices are not (VK_ICD_FILENAMES=%s)\n", want,
                   std::getenv("VK_ICD_FILENAMES") ? std::getenv("VK_ICD_FILENAMES") : "unset");
    return ok;
  } catch (const pagc::Error& e) {
    std::fprintf(stderr, "PAGC_EXPECT_DEVICE=%s, but listing devices failed: %s\n", want, e.what());
    return false;
  }
}

int main(int argc, char** argv) {
  pin_vulkan_libraries();
  static ExitCheck exit_check;
  g_exit_check = &exit_check;
  testing::InitGoogleTest(&argc, argv);
  auto* listener = new ValidationListener;
  if (volkInitialize() == VK_SUCCESS && pagc::validation::layer_available()) {
    if (!std::getenv("PAGC_VALIDATION")) setenv("PAGC_VALIDATION", "1", 1);
    listener->enabled_ = std::getenv("PAGC_VALIDATION")[0] == '1';
  }
  if (!std::getenv("PAGC_QUIET")) setenv("PAGC_QUIET", "1", 1);
  if (!std::getenv("LP_NUM_THREADS")) setenv("LP_NUM_THREADS", "2", 1);
  testing::UnitTest::GetInstance()->listeners().Append(listener);
  if (!device_is_as_expected()) return 1;
  return RUN_ALL_TESTS();
}
