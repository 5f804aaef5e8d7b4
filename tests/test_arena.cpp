// Arenas: sub-allocation from large blocks, reuse after release, alignment, and a clear error
// when a capped arena runs out.
// pagc-sanitize: engine host code
// pagc-portability: allocation alignment, on every device configuration
#include <gtest/gtest.h>

#include "engine/arena.h"
#include "test_support.h"

using namespace pagc;

TEST(Arena, SubAllocatesFromOneBlockAndReusesFreedSpace) {
  auto& ctx = test::context();
  Arena arena(ctx, "t", 16 << 20);
  std::vector<BufferRange> rs;
  for (int i = 0; i < 100; ++i) rs.push_back(arena.allocate(1000 + i));
  EXPECT_EQ(arena.block_count(), 1u);
  for (size_t i = 0; i < rs.size(); ++i) {
    EXPECT_EQ(rs[i].offset % ctx.binding_alignment(), 0u);
    for (size_t j = i + 1; j < rs.size(); ++j) EXPECT_FALSE(rs[i].overlaps(rs[j]));
  }
  const auto peak = arena.used_bytes();
  for (auto& r : rs) arena.release(r);
  EXPECT_EQ(arena.used_bytes(), 0u);
  EXPECT_EQ(arena.peak_bytes(), peak);
  BufferRange big = arena.allocate(15 << 20);  // fits only if the free list coalesced
  EXPECT_EQ(arena.block_count(), 1u);
  arena.release(big);
}

TEST(Arena, CapGivesOutOfDeviceMemoryError) {
  auto& ctx = test::context();
  Arena arena(ctx, "capped", 1 << 20, 4 << 20);
  BufferRange a = arena.allocate(3 << 20);
  try {
    arena.allocate(2 << 20);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::OutOfDeviceMemory);
    EXPECT_NE(std::string(e.what()).find("out of device memory"), std::string::npos) << e.what();
  }
  arena.release(a);
}

TEST(Arena, MappedOnUnifiedMemory) {
  auto& ctx = test::context();
  Arena arena(ctx, "m", 1 << 20);
  BufferRange r = arena.allocate(64);
  EXPECT_EQ(r.mapped != nullptr, ctx.caps().unified_memory);
  arena.release(r);
}
