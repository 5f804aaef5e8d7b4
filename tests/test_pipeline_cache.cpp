// The pipeline cache on disk: saved, reused, and a corrupt or stale file is ignored and rebuilt.
// pagc-sanitize: engine host code
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "base/log.h"
#include "engine/pipeline_cache_file.h"
#include "ops/elementwise.h"
#include "test_support.h"

using namespace pagc;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("pagc_cache_test_" + name + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Builds one pipeline in a fresh context using `dir`, runs it, returns whether the cache loaded.
bool use_context(const fs::path& dir, std::vector<std::string>* warnings) {
  auto old = set_log_sink([&](const std::string& m) {
    if (warnings) warnings->push_back(m);
  });
  bool loaded;
  {
    ContextOptions o;
    o.cache_dir = dir.string();
    o.quiet = true;
    Context ctx(o);
    loaded = ctx.pipeline_cache_loaded();
    ops::Elementwise op(ctx, {ops::Elementwise::Kind::Affine, ops::Activation::None, 2.0f, 1.0f});
    Arena arena(ctx, "cache-test", 1 << 20);
    Tensor t{arena.allocate(64), {16}};
    upload(ctx, t, std::vector<float>(16, 1.0f));
    Recording rec(ctx);
    op.record(rec, t, t, t);
    rec.submit();
    EXPECT_EQ(download(ctx, t), std::vector<float>(16, 3.0f));
    arena.release(t.range);
  }
  set_log_sink(old);
  return loaded;
}

}  // namespace

TEST(PipelineCache, SavedThenReused) {
  fs::path dir = fresh_dir("reuse");
  EXPECT_FALSE(use_context(dir, nullptr));
  ASSERT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  EXPECT_TRUE(use_context(dir, nullptr));
  fs::remove_all(dir);
}

TEST(PipelineCache, CorruptFileIsIgnoredWithAWarningAndRebuilt) {
  fs::path dir = fresh_dir("corrupt");
  use_context(dir, nullptr);
  fs::path file = fs::directory_iterator(dir)->path();
  const auto size = fs::file_size(file);
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size - 5));
    f.write("XXXXX", 5);  // payload bytes changed: checksum must catch it
  }
  std::vector<std::string> warnings;
  EXPECT_FALSE(use_context(dir, &warnings));
  ASSERT_FALSE(warnings.empty());
  EXPECT_NE(warnings[0].find("checksum"), std::string::npos) << warnings[0];
  // Rebuilt: the next context accepts it again.
  EXPECT_TRUE(use_context(dir, nullptr));
  fs::remove_all(dir);
}

TEST(PipelineCache, TruncatedAndGarbageFilesAreRejected) {
  fs::path dir = fresh_dir("garbage");
  use_context(dir, nullptr);
  fs::path file = fs::directory_iterator(dir)->path();
  for (const std::string& content : {std::string("garbage that is not a cache"), std::string(10, '\0')}) {
    { std::ofstream(file, std::ios::binary | std::ios::trunc) << content; }
    std::vector<std::string> warnings;
    EXPECT_FALSE(use_context(dir, &warnings));
    ASSERT_FALSE(warnings.empty());
    EXPECT_NE(warnings[0].find("ignoring pipeline cache"), std::string::npos);
  }
  fs::resize_file(file, fs::file_size(file) / 2);
  std::vector<std::string> warnings;
  EXPECT_FALSE(use_context(dir, &warnings));
  ASSERT_FALSE(warnings.empty());
  fs::remove_all(dir);
}

TEST(PipelineCache, StaleBuildHashIsRejected) {
  auto& ctx = test::context();
  fs::path dir = fresh_dir("stale");
  const std::string path = PipelineCacheFile::path_for(dir.string(), ctx.caps());
  std::string why;
  ASSERT_TRUE(PipelineCacheFile::save(path, ctx.caps(), shader_build_hash() ^ 1, {1, 2, 3}, &why)) << why;
  auto payload = PipelineCacheFile::load(path, ctx.caps(), shader_build_hash(), &why);
  EXPECT_TRUE(payload.empty());
  EXPECT_EQ(why, "made by another pagc build");
  DeviceCaps other = ctx.caps();
  other.driver_version += 1;
  ASSERT_TRUE(PipelineCacheFile::save(path, other, shader_build_hash(), {1, 2, 3}, &why));
  EXPECT_TRUE(PipelineCacheFile::load(path, ctx.caps(), shader_build_hash(), &why).empty());
  EXPECT_EQ(why, "made by another driver version");
  fs::remove_all(dir);
}
