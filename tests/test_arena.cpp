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

// DeviceQuirks::texel_view_keyed_compiles: arena buffers are never a power of two bytes long,
// every allocation keeps spare bytes after it, and texel views widened into them have non-zero
// bits 8-15 of their byte size, so lavapipe's compile key is the same for every binding.
TEST(Arena, TexelViewKeyedCompilesSizes) {
  DeviceQuirks q;
  EXPECT_EQ(q.buffer_bytes(1 << 20), uint64_t(1) << 20);  // flag off: unchanged
  EXPECT_EQ(q.texel_view_bytes(65536), 65536u);
  EXPECT_EQ(q.allocation_pad(), 0u);
  q.texel_view_keyed_compiles = true;
  for (uint64_t usable : {uint64_t(16), uint64_t(4096), uint64_t(1) << 20, (uint64_t(1) << 20) - 4096, uint64_t(12345 * 16)}) {
    const uint64_t b = q.buffer_bytes(usable);
    EXPECT_NE(b & (b - 1), 0u) << usable << " -> " << b << " is a power of two";
    EXPECT_GE(b, usable) << usable;
  }
  for (uint64_t bytes : {uint64_t(16), uint64_t(256), uint64_t(65536), uint64_t(65536 + 16), uint64_t(1) << 24, uint64_t(3 << 16)}) {
    const uint64_t v = q.texel_view_bytes(bytes);
    EXPECT_NE((v >> 8) & 0xff, 0u) << bytes << " -> " << v;
    EXPECT_GE(v, bytes);
    EXPECT_LE(v, bytes + q.allocation_pad());
    EXPECT_EQ(v % 16, 0u);
  }
  // The context sets it on lavapipe only; two allocations never share the padding.
  auto& ctx = test::context();
  EXPECT_EQ(ctx.caps().quirks.texel_view_keyed_compiles, ctx.caps().driver_id == VK_DRIVER_ID_MESA_LLVMPIPE);
  Arena arena(ctx, "pad", 1 << 20);
  const BufferRange a = arena.allocate(65536), b = arena.allocate(65536);
  ASSERT_EQ(a.buffer, b.buffer);
  const VkDeviceSize lo = std::min(a.offset, b.offset), hi = std::max(a.offset, b.offset);
  EXPECT_GE(hi - lo, 65536 + arena.allocation_pad());
  arena.release(a);
  arena.release(b);
  EXPECT_EQ(arena.used_bytes(), 0u);
}
