// Packaging: `cmake --install` of this build into a temporary prefix, then tests/consumer (a
// separate project: find_package(pagc REQUIRED), links pagc::pagc) configured, built against that
// prefix and run on the tiny golden model with the validation layer on when it is installed.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "child_process.h"

namespace fs = std::filesystem;
using pagc::test::shell_quote;

namespace {

// A command's result and how long it took.
struct Command : pagc::test::RunResult {
  double seconds = 0;
};

// Prints the command, runs it through the shell (stderr into the output), and prints what it wrote.
Command run(const std::string& cmd) {
  std::printf("$ %s\n", cmd.c_str());
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  Command r{pagc::test::run_command(cmd, pagc::test::Stderr::merged)};
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s[%s, %.1f s]\n", r.output.c_str(), r.how_it_ended().c_str(), r.seconds);
  std::fflush(stdout);
  return r;
}

std::string cache_value(const fs::path& cache, const std::string& key) {
  std::ifstream in(cache);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ":", 0) == 0) return line.substr(line.find('=') + 1);
  return "";
}

bool under(const fs::path& p, const fs::path& dir) {
  const std::string a = fs::weakly_canonical(p).string(), b = fs::weakly_canonical(dir).string();
  return a.rfind(b + "/", 0) == 0;
}

}  // namespace

TEST(InstallConsumer, InstalledPackageBuildsAndRunsAConsumer) {
  const char* bin = std::getenv("PAGC_BINARY_DIR");
  const char* src = std::getenv("PAGC_SOURCE_DIR");
  if (!bin || !src) GTEST_SKIP() << "PAGC_BINARY_DIR/PAGC_SOURCE_DIR not set (run it under CTest)";
  const std::string cmake = PAGC_CMAKE_COMMAND, config = PAGC_BUILD_CONFIG;

  std::string tmpl = (fs::temp_directory_path() / "pagc-install-XXXXXX").string();
  ASSERT_NE(mkdtemp(tmpl.data()), nullptr) << "mkdtemp " << tmpl;
  const fs::path tmp = tmpl, prefix = tmp / "prefix", build = tmp / "consumer";

  const Command install = run(shell_quote(cmake) + " --install " + shell_quote(bin) + " --prefix " +
                              shell_quote(prefix) + (config.empty() ? "" : " --config " + shell_quote(config)));
  ASSERT_EQ(install.exit_code, 0) << "cmake --install failed";
  for (const char* f : {"include/pagc/api/pagc.h", "include/pagc/engine/context.h",
                        "include/pagc/ops/gemm.h", "include/pagc/panorama/geometry/layout_decode.h",
                        "bin/pagc", "bin/pagc-bench", "bin/pagc-synth"})
    EXPECT_TRUE(fs::exists(prefix / f)) << "not installed: " << f;
  fs::path lib, config_file;
  for (const auto& e : fs::recursive_directory_iterator(prefix)) {
    if (e.path().filename() == "libpagc.a") lib = e.path();
    if (e.path().filename() == "pagcConfig.cmake") config_file = e.path();
  }
  EXPECT_FALSE(lib.empty()) << "libpagc.a not installed";
  ASSERT_FALSE(config_file.empty()) << "pagcConfig.cmake not installed";
  for (const char* f : {"pagcConfigVersion.cmake", "pagcTargets.cmake"})
    EXPECT_TRUE(fs::exists(config_file.parent_path() / f)) << "not installed: " << f;

  const Command configure = run(shell_quote(cmake) + " -S " + shell_quote(std::string(src) + "/tests/consumer") +
                                " -B " + shell_quote(build) + " -G " + shell_quote(PAGC_CMAKE_GENERATOR) +
                                " -DCMAKE_CXX_COMPILER=" + shell_quote(PAGC_CXX_COMPILER) +
                                (config.empty() ? "" : " -DCMAKE_BUILD_TYPE=" + shell_quote(config)) +
                                " -DCMAKE_PREFIX_PATH=" + shell_quote(prefix));
  ASSERT_EQ(configure.exit_code, 0) << "configuring tests/consumer failed";
  const std::string found = cache_value(build / "CMakeCache.txt", "pagc_DIR");
  EXPECT_TRUE(under(found, prefix)) << "find_package(pagc) used " << found << ", not the install in " << prefix;

  const Command compile = run(shell_quote(cmake) + " --build " + shell_quote(build) +
                              (config.empty() ? "" : " --config " + shell_quote(config)));
  ASSERT_EQ(compile.exit_code, 0) << "building tests/consumer failed";
  fs::path exe = build / "pagc_consumer";
  if (!fs::exists(exe) && !config.empty()) exe = build / config / "pagc_consumer";  // multi-config
  ASSERT_TRUE(fs::exists(exe));

  // The test main sets PAGC_VALIDATION=1 when the layer is installed; the child inherits it.
  const char* v = std::getenv("PAGC_VALIDATION");
  const bool validation = v && v[0] == '1';
  const std::string data = std::string(src) + "/tests/data/golden_tiny/";
  const Command consumer =
      run(shell_quote(exe) + " " + shell_quote(data + "weights.safetensors") + " " + shell_quote(data + "image.png"));
  EXPECT_EQ(consumer.exit_code, 0);
  EXPECT_NE(consumer.output.find("fused depth: 64x128, 8192 values, 8192 finite"), std::string::npos);
  EXPECT_NE(consumer.output.find("consumer ok"), std::string::npos);
  const std::string clean = std::string("validation: ") + (validation ? "on" : "off") + ", 0 errors, 0 warnings";
  EXPECT_NE(consumer.output.find(clean), std::string::npos) << "expected the line '" << clean << "'";

  // A pagc::Error reaches the application as its one-line message and a nonzero exit.
  const Command missing = run(shell_quote(exe) + " " + shell_quote(data + "no_such_model.safetensors") + " " +
                              shell_quote(data + "image.png"));
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.output.find("pagc error: "), std::string::npos);
  EXPECT_NE(missing.output.find("no_such_model.safetensors"), std::string::npos);

  std::printf("install %.1f s, consumer configure %.1f s, build %.1f s, run %.1f s\n", install.seconds,
              configure.seconds, compile.seconds, consumer.seconds);
  if (!HasFailure()) fs::remove_all(tmp);
  else std::printf("kept %s for inspection\n", tmp.c_str());
}
