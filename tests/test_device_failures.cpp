// The machine failing under the engine: no Vulkan driver (a child process whose loader finds no
// ICD), a device lacking what pagc needs (the requirement check on synthetic caps), device memory
// exhausted (PAGC_ARENA_CAP_MB: a clear OutOfDeviceMemory naming the arena, and the process stays
// usable), and bad values in the environment switches. (A corrupt pipeline cache:
// test_pipeline_cache.cpp.)
// pagc-sanitize: engine failure paths
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/arena.h"
#include "engine/context.h"
#include "base/error.h"
#include "api/model_input.h"
#include "panorama/image_input.h"
#include "network/pagcnet_runtime.h"
#include "test_support.h"

extern char** environ;

using namespace pagc;

namespace {

std::string tiny_dir() { return test::source_dir() + "/tests/data/golden_tiny"; }

struct ChildResult {
  int exit_code = -1;  // -1: killed by a signal
  int signal = 0;
  std::string output;  // stdout and stderr
};

// Runs this test executable again with only `test` (a DeviceFailuresChild case) and the extra
// environment `env` ("NAME=value"), and returns its exit status and output.
ChildResult run_child(const std::string& test, const std::vector<std::string>& env) {
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) throw std::runtime_error("readlink /proc/self/exe failed");
  exe[n] = '\0';
  const char* bin = std::getenv("PAGC_BINARY_DIR");
  const std::string out_path =
      std::string(bin ? bin : "/tmp") + "/test_device_failures_child_" + std::to_string(getpid()) + ".log";
  std::vector<std::string> vars;
  for (char** e = environ; *e; ++e) vars.emplace_back(*e);
  vars.push_back("PAGC_CHILD_CASE=1");
  for (const auto& v : env) vars.push_back(v);
  std::vector<char*> envp;
  for (auto& v : vars) envp.push_back(v.data());
  envp.push_back(nullptr);
  std::string filter = "--gtest_filter=DeviceFailuresChild." + test;
  std::vector<char*> argv = {exe, filter.data(), nullptr};

  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe, &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error(std::string("posix_spawn failed: ") + std::strerror(rc));
  int status = 0;
  waitpid(pid, &status, 0);
  ChildResult r;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  std::ifstream f(out_path);
  std::stringstream ss;
  ss << f.rdbuf();
  r.output = ss.str();
  unlink(out_path.c_str());
  return r;
}

bool in_child() { return std::getenv("PAGC_CHILD_CASE") != nullptr; }

// Prints "<what>: <kind>: <message>" for the parent to check.
template <typename F>
void report(const char* what, F&& f) {
  try {
    f();
    std::printf("%s: no error\n", what);
  } catch (const Error& e) {
    std::printf("%s: %s: %s\n", what, to_string(e.kind()), e.what());
  }
  std::fflush(stdout);
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Sets an environment variable for one scope.
struct ScopedEnv {
  std::string name;
  std::string old;
  bool had;
  ScopedEnv(const char* n, const char* value) : name(n) {
    const char* o = std::getenv(n);
    had = o != nullptr;
    if (had) old = o;
    setenv(n, value, 1);
  }
  ~ScopedEnv() {
    if (had) setenv(name.c_str(), old.c_str(), 1);
    else unsetenv(name.c_str());
  }
};

}  // namespace

// ---- cases run only inside a child process (skipped in the normal run) ----

TEST(DeviceFailuresChild, NoDriver) {
  if (!in_child()) GTEST_SKIP() << "runs as a child of DeviceFailures.NoVulkanDriverIsAClearErrorNotACrash";
  ContextOptions o;
  o.quiet = true;
  o.cache_dir = "-";
  report("context", [&] { Context c(o); });
  o.validation = 0;
  report("context without validation", [&] { Context c(o); });
  report("list_devices", [] { Context::list_devices(); });
  // The loader itself reports "found no drivers" through the validation messenger: expected here.
  test::absorb_validation_messages();
}

// ---- the parent tests ----

TEST(DeviceFailures, NoVulkanDriverIsAClearErrorNotACrash) {
  const std::string none = "/nonexistent/pagc_no_such_icd.json";
  const ChildResult r = run_child("NoDriver", {"VK_ICD_FILENAMES=" + none, "VK_DRIVER_FILES=" + none});
  EXPECT_EQ(r.signal, 0) << "the child crashed:\n" << r.output;
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const char* what : {"context: ", "context without validation: "})
    EXPECT_TRUE(contains(r.output, std::string(what) +
                                       "no device: no usable Vulkan driver (vkCreateInstance: VK_ERROR_INCOMPATIBLE_DRIVER): "
                                       "install one, e.g. 'apt-get install mesa-vulkan-drivers'"))
        << r.output;
  EXPECT_TRUE(contains(r.output, "list_devices: no device: vkCreateInstance failed: VK_ERROR_INCOMPATIBLE_DRIVER"))
      << r.output;
  EXPECT_TRUE(contains(r.output, "[  PASSED  ] 1 test")) << r.output;
}

TEST(DeviceFailures, RequirementsAreCheckedOnTheCaps) {
  const DeviceCaps& real = test::context().caps();
  EXPECT_TRUE(real.unmet_requirements().empty()) << requirement_message(real);
  EXPECT_TRUE(real.compute_queue);
  EXPECT_EQ(requirement_message(real), "device '" + real.name + "' meets pagc's requirements");

  DeviceCaps c = real;
  c.name = "Old GPU";
  c.api_version = VK_MAKE_API_VERSION(0, 1, 0, 61);
  EXPECT_EQ(requirement_message(c), "device 'Old GPU' lacks Vulkan 1.1 (it has 1.0.61)");
  c.compute_queue = false;
  c.max_workgroup_invocations = 64;
  c.max_compute_shared_memory = 8192;
  c.max_push_constants_size = 64;
  c.max_storage_buffer_range = 1 << 20;
  const auto unmet = c.unmet_requirements();
  ASSERT_EQ(unmet.size(), 6u);
  EXPECT_EQ(requirement_message(c),
            "device 'Old GPU' lacks Vulkan 1.1 (it has 1.0.61), a compute queue (it has none), "
            "maxComputeWorkGroupInvocations >= 128 (it has 64), maxComputeSharedMemorySize >= 16384 (it has 8192), "
            "maxPushConstantsSize >= 128 (it has 64), maxStorageBufferRange >= 134217728 (it has 1048576)");
  // Each requirement alone.
  DeviceCaps d = real;
  d.max_workgroup_invocations = 127;  // the spec minimum is 128: every kernel fits it
  ASSERT_EQ(d.unmet_requirements().size(), 1u);
  EXPECT_EQ(d.unmet_requirements()[0], "maxComputeWorkGroupInvocations >= 128 (it has 127)");
}

TEST(DeviceFailures, BadDeviceSelectorsAreClearErrors) {
  ContextOptions o;
  o.quiet = true;
  o.cache_dir = "-";
  for (const char* sel : {"99", "99999999999999999999999999"}) {
    o.device = sel;
    try {
      Context c(o);
      ADD_FAILURE() << sel << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument) << e.what();
      EXPECT_TRUE(contains(e.what(), std::string("device index ") + sel + " out of range; devices are 0: "))
          << e.what();
    }
  }
}

TEST(DeviceFailures, BadArenaCapValueIsAClearError) {
  for (const char* v : {"abc", "0", "-5", "1.5", "12MB", "99999999999999999999999"}) {
    ScopedEnv cap("PAGC_ARENA_CAP_MB", v);
    try {
      Arena a(test::context(), "bad-cap", 1 << 20);
      ADD_FAILURE() << "PAGC_ARENA_CAP_MB=" << v << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
      EXPECT_EQ(std::string(e.what()), std::string("PAGC_ARENA_CAP_MB='") + v + "' is not a positive whole number of MiB");
    }
  }
}

TEST(DeviceFailures, ModelUnderATinyArenaCapIsOutOfMemoryAndTheProcessStaysUsable) {
  const std::vector<float> input =
      normalise_rgb(load_panorama(tiny_dir() + "/image.png"), InputNorm::ImageNet);
  // Own context, destroyed inside this test: the validation layer's object tracker then reports
  // anything left undestroyed after the failures as a message that fails this test.
  ContextOptions o;
  o.quiet = true;
  Context ctx(o);
  std::vector<float> want;
  {
    auto m = PagcnetRuntime::from_file(ctx, tiny_dir() + "/weights.safetensors");
    want = m->run(input).fused_depth();
  }
  {
    auto m = PagcnetRuntime::from_file(ctx, tiny_dir() + "/weights.safetensors");
    m->prepare();
    ASSERT_GT(m->weight_bytes(), 1u << 20) << "the weights no longer exceed the 1 MiB cap below";
    ASSERT_LT(m->weight_bytes(), 6u << 20) << "the weights no longer fit the 8 MiB cap below";
    ASSERT_LT(m->activation_bytes(), 6u << 20) << "the activations no longer fit the 8 MiB cap below";
  }

  {
    std::unique_ptr<PagcnetRuntime> m;
    {
      ScopedEnv cap("PAGC_ARENA_CAP_MB", "1");  // read when the model's arenas are made
      m = PagcnetRuntime::from_file(ctx, tiny_dir() + "/weights.safetensors");
    }
    for (int attempt = 0; attempt < 2; ++attempt) {  // the same failure again, no other error
      try {
        m->prepare();
        ADD_FAILURE() << "prepare() succeeded under the cap";
      } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::OutOfDeviceMemory) << e.what();
        const std::string msg = e.what();
        EXPECT_TRUE(contains(msg, "arena 'weights': out of device memory: need ")) << msg;
        EXPECT_TRUE(contains(msg, " of the 1 MiB cap in use")) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos);
      }
      EXPECT_FALSE(m->prepared());
    }
    // run() prepares on demand: the same clear error, not a crash or a half-built model.
    try {
      m->run(input);
      ADD_FAILURE() << "run() succeeded under the cap";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::OutOfDeviceMemory) << e.what();
    }
  }
  {
    // A cap the model fits under changes nothing.
    std::unique_ptr<PagcnetRuntime> m;
    {
      ScopedEnv cap("PAGC_ARENA_CAP_MB", "8");
      m = PagcnetRuntime::from_file(ctx, tiny_dir() + "/weights.safetensors");
    }
    const std::vector<float> got = m->run(input).fused_depth();
    ASSERT_EQ(got.size(), want.size());
    EXPECT_EQ(std::memcmp(got.data(), want.data(), got.size() * sizeof(float)), 0);
  }
  // The process is still usable: a model without the cap gives the same bits as before.
  auto m = PagcnetRuntime::from_file(ctx, tiny_dir() + "/weights.safetensors");
  const std::vector<float> got = m->run(input).fused_depth();
  ASSERT_EQ(got.size(), want.size());
  EXPECT_EQ(std::memcmp(got.data(), want.data(), got.size() * sizeof(float)), 0);
}
