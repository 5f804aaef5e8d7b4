#pragma once
// A range of one device buffer: what every descriptor binding and every tensor refers to.
#include <volk.h>

#include <cstdint>

namespace pagc {

struct BufferRange {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceSize offset = 0;
  VkDeviceSize size = 0;
  uint8_t* mapped = nullptr;  // host pointer to `offset` when the memory is host-visible

  bool valid() const { return buffer != VK_NULL_HANDLE && size > 0; }
  // A sub-range; bytes relative to this range's start.
  BufferRange sub(VkDeviceSize rel_offset, VkDeviceSize bytes) const {
    BufferRange r = *this;
    r.offset += rel_offset;
    r.size = bytes;
    if (mapped) r.mapped = mapped + rel_offset;
    return r;
  }
  bool overlaps(const BufferRange& o) const {
    return buffer == o.buffer && offset < o.offset + o.size && o.offset < offset + size;
  }
};

}  // namespace pagc
