// gtest main for every test executable: turns on VK_LAYER_KHRONOS_validation whenever it is
// installed and fails any test during which the layer reported an error or a warning.
#include <gtest/gtest.h>
#include <volk.h>

#include <cstdio>
#include <cstdlib>

#include "engine/validation.h"

namespace {

class ValidationListener : public testing::EmptyTestEventListener {
 public:
  void OnTestStart(const testing::TestInfo&) override {
    before_ = pagc::validation::counts();
    pagc::validation::clear_recent_messages();
  }
  void OnTestEnd(const testing::TestInfo& info) override {
    const auto now = pagc::validation::counts();
    const auto errors = now.errors - before_.errors, warnings = now.warnings - before_.warnings;
    if (errors || warnings) {
      std::string msgs;
      for (const auto& m : pagc::validation::recent_messages()) msgs += "\n  " + m;
      ADD_FAILURE() << "validation layer reported " << errors << " error(s) and " << warnings
                    << " warning(s) during " << info.test_suite_name() << "." << info.name() << msgs;
    }
  }
  void OnTestProgramEnd(const testing::UnitTest&) override {
    const auto c = pagc::validation::counts();
    std::printf("[validation] layer %s: %llu errors, %llu warnings\n", enabled_ ? "on" : "not installed",
                static_cast<unsigned long long>(c.errors), static_cast<unsigned long long>(c.warnings));
  }
  bool enabled_ = false;

 private:
  pagc::validation::Counts before_;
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
