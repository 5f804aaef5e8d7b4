// Packaging: `cmake --install` of this build into a temporary prefix, then tests/consumer (a
// separate project: find_package(pagc REQUIRED), links pagc::pagc) configured, built against that
// prefix and run on the tiny golden model with the validation layer on when it is installed.
// The installed headers are the public API only (cmake/PagcInstall.cmake): the test checks that
// the tree holds exactly those, that they include nothing but the standard library and each
// other, that the consumer compiles with the installed include directory alone (no Eigen,
// Vulkan or volk on its compile line) and that it computes what this build computes.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "api/pagc.h"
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

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The public API as cmake/PagcInstall.cmake installs it, relative to include/pagc.
const std::set<std::string> kPublicHeaders = {
    "api/pagc.h",
    "api/metric_scale.h",
    "base/dispatch_record.h",
    "base/error.h",
    "panorama/image_input.h",
    "panorama/result.h",
    "panorama/geometry/background_depth_options.h",
    "panorama/geometry/fusion_mode.h",
    "panorama/geometry/layout_decode_options.h",
};

// Every installed header: pagc includes ("...") must be installed too; system includes (<...>)
// must be standard C++ headers, which have neither a '/' nor a '.' (<Eigen/Core>, <volk.h>,
// <vulkan/vulkan.h>, <nlohmann/json.hpp> all fail).
void expect_self_contained(const fs::path& include_dir) {
  std::set<std::string> installed;
  for (const auto& e : fs::recursive_directory_iterator(include_dir))
    if (e.is_regular_file()) installed.insert(fs::relative(e.path(), include_dir).generic_string());
  EXPECT_EQ(installed, kPublicHeaders) << "the installed headers are not the public API";
  const std::regex include_re(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  for (const std::string& h : installed) {
    std::istringstream text(read_text(include_dir / h));
    std::string line;
    while (std::getline(text, line)) {
      std::smatch m;
      if (!std::regex_search(line, m, include_re)) continue;
      const std::string target = m[2];
      if (m[1] == "\"")
        EXPECT_TRUE(installed.count(target)) << h << " includes \"" << target << "\", which is not installed";
      else
        EXPECT_EQ(target.find_first_of("/."), std::string::npos)
            << h << " includes <" << target << ">, not a standard C++ header";
    }
  }
}

// The -I/-isystem directories of the consumer's compile line (compile_commands.json).
std::vector<std::string> include_dirs(const std::string& command) {
  std::vector<std::string> dirs;
  std::istringstream in(command);
  std::string arg;
  bool next = false;
  while (in >> arg) {
    if (next) dirs.push_back(arg), next = false;
    else if (arg == "-I" || arg == "-isystem") next = true;
    else if (arg.rfind("-I", 0) == 0) dirs.push_back(arg.substr(2));
    else if (arg.rfind("-isystem", 0) == 0) dirs.push_back(arg.substr(8));
  }
  return dirs;
}

// "name: 1.25 m" style values the consumer prints; NaN when absent.
double printed(const std::string& output, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(output, m, std::regex(pattern))) return NAN;
  return std::stod(m[1]);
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
  for (const char* f : {"include/pagc/api/pagc.h", "bin/pagc", "bin/pagc-bench", "bin/pagc-synth"})
    EXPECT_TRUE(fs::exists(prefix / f)) << "not installed: " << f;
  for (const char* f : {"include/pagc/engine", "include/pagc/ops", "include/pagc/network", "include/pagc/api/internal",
                        "include/pagc/shaders", "include/pagc/panorama/geometry/layout_decode.h"})
    EXPECT_FALSE(fs::exists(prefix / f)) << "installed, but not public: " << f;
  expect_self_contained(prefix / "include/pagc");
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
  // find_package(pagc) looked for none of the header-only dependencies.
  for (const char* key : {"Eigen3_DIR", "Vulkan_INCLUDE_DIR", "nlohmann_json_DIR", "PAGC_VOLK_INCLUDE_DIR"})
    EXPECT_EQ(cache_value(build / "CMakeCache.txt", key), "") << "the consumer's configure found " << key;

  // Its compile line: the installed include directory and nothing else, no Vulkan define.
  const nlohmann::json commands = nlohmann::json::parse(read_text(build / "compile_commands.json"));
  ASSERT_EQ(commands.size(), 1u);
  const std::string command = commands[0].at("command");
  std::printf("consumer compile line: %s\n", command.c_str());
  const std::vector<std::string> dirs = include_dirs(command);
  ASSERT_FALSE(dirs.empty());
  for (const std::string& d : dirs)
    EXPECT_EQ(fs::weakly_canonical(d), fs::weakly_canonical(prefix / "include/pagc")) << "include path " << d;
  for (const char* word : {"Eigen", "eigen3", "vulkan", "volk", "VK_NO_PROTOTYPES"})
    EXPECT_EQ(command.find(word), std::string::npos) << "the consumer's compile line names " << word;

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

  // The installed library computes what this build computes, on the same device.
  {
    pagc::Engine engine;
    pagc::Model model(engine, data + "weights.safetensors");
    const pagc::Result r = model.run(pagc::load_panorama(data + "image.png"));
    double sum = 0;
    for (float d : r.fused_depth) sum += d;
    const double mean = sum / double(r.fused_depth.size());
    const double consumer_mean = printed(consumer.output, R"(finite, mean ([-0-9.naif]+) m)");
    const double consumer_h = printed(consumer.output, R"(camera height: ([-0-9.naif]+) m)");
    EXPECT_GT(mean, 0.1);  // a room's depth, in metres
    EXPECT_LT(mean, 20.0);
    EXPECT_NEAR(consumer_mean, mean, 1e-5 + 1e-5 * mean) << "mean fused depth";
    ASSERT_TRUE(std::isfinite(r.camera_height));
    EXPECT_NEAR(consumer_h, r.camera_height, 1e-5 + 1e-5 * r.camera_height) << "camera height";
    ASSERT_TRUE(r.layout.has_value());
    const std::string layout = std::string("layout: ") + (r.layout->decoded.valid ? "valid" : "invalid") + ", " +
                               std::to_string(r.layout->decoded.corners.corners.size()) + " corners";
    EXPECT_NE(consumer.output.find(layout), std::string::npos) << "expected the line '" << layout << "'";
  }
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
