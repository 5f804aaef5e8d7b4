#include "engine/arena.h"

#include <cerrno>
#include <cstdlib>

#include "engine/context.h"
#include "base/error.h"
#include "engine/vk_check.h"

namespace pagc {
namespace {
VkDeviceSize align_up(VkDeviceSize v, VkDeviceSize a) { return (v + a - 1) / a * a; }
std::string mib(VkDeviceSize b) { return std::to_string((b + (1 << 20) - 1) >> 20) + " MiB"; }
}  // namespace

Arena::Arena(Context& ctx, std::string name, VkDeviceSize block_bytes, VkDeviceSize cap_bytes)
    : ctx_(ctx), name_(std::move(name)), block_bytes_(block_bytes), cap_bytes_(cap_bytes) {
  if (cap_bytes_ == 0)
    if (const char* cap = std::getenv("PAGC_ARENA_CAP_MB"); cap && *cap) {
      char* end = nullptr;
      errno = 0;
      const unsigned long long mb = std::strtoull(cap, &end, 10);
      if (errno || *end || mb == 0 || mb > (1ull << 40) || cap[0] == '-' || cap[0] == '+')
        throw Error(ErrorKind::InvalidArgument, std::string("PAGC_ARENA_CAP_MB='") + cap +
                                                    "' is not a positive whole number of MiB");
      cap_bytes_ = VkDeviceSize(mb) << 20;
    }
}

Arena::~Arena() {
  for (Block& b : blocks_) {
    if (b.mapped) vkUnmapMemory(ctx_.device(), b.memory);
    vkDestroyBuffer(ctx_.device(), b.buffer, nullptr);
    vkFreeMemory(ctx_.device(), b.memory, nullptr);
  }
}

Arena::Block& Arena::new_block(VkDeviceSize bytes) {
  VkDeviceSize size = std::max(bytes, block_bytes_);
  if (ctx_.caps().max_memory_allocation_size)
    size = std::min<VkDeviceSize>(size, ctx_.caps().max_memory_allocation_size);
  if (size < bytes)
    throw Error(ErrorKind::OutOfDeviceMemory, "arena '" + name_ + "': " + mib(bytes) +
                                                  " exceeds the device's maxMemoryAllocationSize");
  if (cap_bytes_ && reserved_ + size > cap_bytes_) {
    size = std::max(bytes, cap_bytes_ > reserved_ ? cap_bytes_ - reserved_ : 0);
    if (reserved_ + size > cap_bytes_)
      throw Error(ErrorKind::OutOfDeviceMemory,
                  "arena '" + name_ + "': out of device memory: need " + mib(bytes) + " more, " +
                      mib(reserved_) + " of the " + mib(cap_bytes_) + " cap in use");
  }
  Block b;
  b.size = size;
  VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bci.size = ctx_.caps().quirks.buffer_bytes(size);  // DeviceQuirks::texel_view_keyed_compiles
  bci.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT |
              VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  vk_check(vkCreateBuffer(ctx_.device(), &bci, nullptr, &b.buffer), "vkCreateBuffer(arena)");
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(ctx_.device(), b.buffer, &req);
  VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  ai.allocationSize = req.size;
  ai.memoryTypeIndex = ctx_.arena_memory_type(req.memoryTypeBits);
  VkResult r = vkAllocateMemory(ctx_.device(), &ai, nullptr, &b.memory);
  if (r != VK_SUCCESS) {
    vkDestroyBuffer(ctx_.device(), b.buffer, nullptr);
    throw Error(ErrorKind::OutOfDeviceMemory, "arena '" + name_ + "': the device could not allocate " +
                                                  mib(size) + " (" + vk_result_name(r) + ")");
  }
  vk_check(vkBindBufferMemory(ctx_.device(), b.buffer, b.memory, 0), "vkBindBufferMemory");
  if (ctx_.arena_is_mapped()) {
    void* p = nullptr;
    vk_check(vkMapMemory(ctx_.device(), b.memory, 0, VK_WHOLE_SIZE, 0, &p), "vkMapMemory");
    b.mapped = static_cast<uint8_t*>(p);
  }
  b.free[0] = size;
  reserved_ += size;
  blocks_.push_back(std::move(b));
  return blocks_.back();
}

BufferRange Arena::allocate(VkDeviceSize bytes) {
  if (bytes == 0) throw Error(ErrorKind::Internal, "arena '" + name_ + "': zero-byte allocation");
  std::lock_guard<std::mutex> lock(mutex_);
  const VkDeviceSize align = ctx_.binding_alignment();
  // Spare bytes after the range for widened texel views (DeviceQuirks::allocation_pad).
  const VkDeviceSize need = align_up(bytes + allocation_pad(), align);
  auto take = [&](Block& b) -> BufferRange {
    for (auto it = b.free.begin(); it != b.free.end(); ++it) {
      if (it->second < need) continue;
      const VkDeviceSize off = it->first, rest = it->second - need;
      b.free.erase(it);
      if (rest) b.free[off + need] = rest;
      used_ += need;
      peak_ = std::max(peak_, used_);
      return {b.buffer, off, bytes, b.mapped ? b.mapped + off : nullptr};
    }
    return {};
  };
  for (Block& b : blocks_)
    if (BufferRange r = take(b); r.valid()) return r;
  BufferRange r = take(new_block(need));
  if (!r.valid()) throw Error(ErrorKind::Internal, "arena '" + name_ + "': fresh block too small");
  return r;
}

VkDeviceSize Arena::allocation_pad() const { return ctx_.caps().quirks.allocation_pad(); }

void Arena::release(const BufferRange& range) {
  if (!range.valid()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const VkDeviceSize need = align_up(range.size + allocation_pad(), ctx_.binding_alignment());
  for (Block& b : blocks_) {
    if (b.buffer != range.buffer) continue;
    auto [it, inserted] = b.free.emplace(range.offset, need);
    if (!inserted) throw Error(ErrorKind::Internal, "arena '" + name_ + "': double release");
    used_ -= need;
    auto next = std::next(it);
    if (next != b.free.end() && it->first + it->second == next->first) {
      it->second += next->second;
      b.free.erase(next);
    }
    if (it != b.free.begin()) {
      auto prev = std::prev(it);
      if (prev->first + prev->second == it->first) {
        prev->second += it->second;
        b.free.erase(it);
      }
    }
    return;
  }
  throw Error(ErrorKind::Internal, "arena '" + name_ + "': release of a range it does not own");
}

VkDeviceSize Arena::reserved_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return reserved_;
}
VkDeviceSize Arena::used_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return used_;
}
VkDeviceSize Arena::peak_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return peak_;
}
size_t Arena::block_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return blocks_.size();
}

}  // namespace pagc
