#pragma once
// Device memory in a few large blocks, sub-allocated (never one vkAllocateMemory per tensor).
// Each block is one VkBuffer over one allocation; ranges are aligned for every binding kind.
// On unified memory the blocks are persistently mapped.
#include <volk.h>

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "engine/buffer.h"

namespace pagc {

class Context;

class Arena {
 public:
  // block_bytes: size of each block (a larger request gets a block of its own).
  // cap_bytes: total limit (0 = $PAGC_ARENA_CAP_MB if set, else unlimited), to test exhaustion.
  Arena(Context& ctx, std::string name, VkDeviceSize block_bytes = VkDeviceSize(256) << 20,
        VkDeviceSize cap_bytes = 0);
  ~Arena();
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;

  // `bytes` (plus allocation_pad() spare bytes after them, not part of the range).
  BufferRange allocate(VkDeviceSize bytes);
  // Spare bytes every allocation keeps after it (DeviceQuirks::allocation_pad).
  VkDeviceSize allocation_pad() const;
  void release(const BufferRange& range);

  VkDeviceSize reserved_bytes() const;  // sum of block sizes
  VkDeviceSize used_bytes() const;      // currently allocated
  VkDeviceSize peak_bytes() const;      // high-water mark of used_bytes
  size_t block_count() const;
  const std::string& name() const { return name_; }

 private:
  struct Block {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize size = 0;
    uint8_t* mapped = nullptr;
    std::map<VkDeviceSize, VkDeviceSize> free;  // offset -> size, coalesced
  };
  Block& new_block(VkDeviceSize bytes);

  Context& ctx_;
  std::string name_;
  VkDeviceSize block_bytes_, cap_bytes_;
  std::vector<Block> blocks_;
  VkDeviceSize used_ = 0, peak_ = 0, reserved_ = 0;
  mutable std::mutex mutex_;
};

}  // namespace pagc
