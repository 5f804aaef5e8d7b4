// gtest main for every test executable: turns on VK_LAYER_KHRONOS_validation whenever it is
// installed and fails any test during which the layer reported an error or a warning.
#include <gtest/gtest.h>
#include <volk.h>

#include <cstdio>
#include <cstdlib>

#include "engine/validation.h"

namespace pagc::test {
extern uint64_t g_absorbed_errors, g_absorbed_warnings;
}

namespace {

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
  }
  bool enabled_ = false;

 private:
  pagc::validation::Counts before_;
  uint64_t total_absorbed_ = 0;
  uint64_t absorbed_total() const { return total_absorbed_; }
};

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  auto* listener = new ValidationListener;
  if (volkInitialize() == VK_SUCCESS && pagc::validation::layer_available()) {
    if (!std::getenv("PAGC_VALIDATION")) setenv("PAGC_VALIDATION", "1", 1);
    listener->enabled_ = std::getenv("PAGC_VALIDATION")[0] == '1';
  }
  if (!std::getenv("PAGC_QUIET")) setenv("PAGC_QUIET", "1", 1);
  if (!std::getenv("LP_NUM_THREADS")) setenv("LP_NUM_THREADS", "2", 1);
  testing::UnitTest::GetInstance()->listeners().Append(listener);
  return RUN_ALL_TESTS();
}
