#pragma once
// The Vulkan runtime: instance (through volk), the chosen device and its capabilities, one
// compute queue, the pipeline cache, and host<->device transfers. Thread-safe: pipelines may be
// requested and work submitted from several threads.
#include <volk.h>

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "engine/buffer.h"
#include "engine/device_caps.h"
#include "engine/kernel_preference.h"
#include "engine/pipeline.h"
#include "engine/storage_precision.h"

namespace pagc {

struct ContextOptions {
  // Device index or case-insensitive name substring; empty = $PAGC_DEVICE, else the best device
  // (discrete > integrated > virtual > CPU).
  std::string device;
  // -1: $PAGC_VALIDATION ("1" on); 0 off; 1 on.
  int validation = -1;
  // Pipeline-cache directory; empty = PipelineCacheFile::default_directory(). "-" disables it.
  std::string cache_dir;
  bool quiet = false;  // no banner line
  // Clamp the device's limits to a named profile (engine/limits_profile.h); empty =
  // $PAGC_DEVICE_LIMITS, "none" = as reported.
  std::string limits_profile;
  // Kernel family where an op has two (engine/kernel_preference.h): "fast-run" or "fast-start";
  // empty = $PAGC_KERNELS, else fast-start on CPU drivers and fast-run elsewhere.
  std::string kernels;
  // Storage type of tensors (engine/storage_precision.h): "fp32" or "fp16"; empty =
  // $PAGC_PRECISION, else fp16 where the device has 16-bit storage and is no CPU driver.
  std::string precision;
  // Applied to the chosen device's capabilities after the limits profile, before the kernel
  // family, the precision and every kernel are chosen from them (the device itself was picked
  // and its requirements checked before): tests turn off a feature the device has (e.g.
  // fp16_texel_buffers) to run the fallback a device without it would. Like a profile it may
  // only lower what the driver reported: anything raised is an InvalidArgument error naming it
  // (engine/caps_adjustment.h).
  std::function<void(DeviceCaps&)> adjust_caps;
};

// "device 'X' lacks Vulkan 1.1 (it has 1.0.0), a compute queue (it has none)": the message a
// Context gives (MissingFeature) for a chosen device with unmet requirements (DeviceCaps).
std::string requirement_message(const DeviceCaps& caps);

struct DeviceSummary {
  uint32_t index;
  DeviceCaps caps;
};

class Context {
 public:
  explicit Context(const ContextOptions& options = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  // Every Vulkan device the loader sees, in enumeration order.
  // Every device's caps, clamped to `limits_profile` (empty = $PAGC_DEVICE_LIMITS) as a Context would.
  static std::vector<DeviceSummary> list_devices(const std::string& limits_profile = "");

  const DeviceCaps& caps() const { return caps_; }
  KernelPreference kernel_preference() const { return kernels_; }
  // The storage type of this context's weights and activations: ops build their pipelines for it
  // (pipeline()), and tensors for them are allocated with it.
  StorageType storage_type() const { return storage_; }
  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physical_device() const { return physical_; }
  VkDevice device() const { return device_; }
  uint32_t queue_family() const { return queue_family_; }
  bool validation_enabled() const { return validation_; }
  bool debug_utils() const { return caps_.debug_utils; }

  // Built once per distinct description, then shared. Under fp16 storage a shader that has an
  // .fp16 build gets it (with_fp16_storage), through storage buffers where the device cannot
  // read RGBA16F texel buffers; a desc already built for a storage type is kept as it is.
  const Pipeline& pipeline(const PipelineDesc& desc);
  size_t pipeline_count() const;
  // Every pipeline built so far (stable addresses; they live as long as the context).
  std::vector<const Pipeline*> pipelines() const;

  // Memory type for arenas: device-local, host-visible when the device has unified memory.
  uint32_t arena_memory_type(uint32_t type_bits) const;
  bool arena_is_mapped() const { return caps_.unified_memory; }
  // Alignment every sub-allocation respects (offset alignments of all binding kinds).
  VkDeviceSize binding_alignment() const;

  // Host<->device copies (memcpy on unified memory, else through a staging buffer).
  void upload(const BufferRange& dst, const void* src, size_t bytes, size_t dst_offset = 0);
  void download(const BufferRange& src, void* dst, size_t bytes, size_t src_offset = 0);

  // Submit a recorded command buffer and wait for it.
  void submit_and_wait(VkCommandBuffer cmd);
  VkCommandPool command_pool() const { return pool_; }
  std::mutex& pool_mutex() { return pool_mutex_; }

  // Writes the pipeline cache to disk now (also done on destruction).
  void save_pipeline_cache();
  const std::string& pipeline_cache_path() const { return cache_path_; }
  // True when the cache file was accepted at start-up.
  bool pipeline_cache_loaded() const { return cache_loaded_; }

 private:
  void destroy();
  void create_instance(bool validation);
  void pick_device(const std::string& selector, const std::string& profile);
  void fill_caps();
  void create_device();
  void load_pipeline_cache(const std::string& dir);
  void staging_copy(const BufferRange& range, void* host, size_t bytes, size_t offset, bool to_device);

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queue_family_ = 0;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkPipelineCache cache_ = VK_NULL_HANDLE;
  VkPhysicalDeviceMemoryProperties mem_props_{};
  DeviceCaps caps_;
  KernelPreference kernels_ = KernelPreference::FastRun;
  StorageType storage_ = StorageType::F32;
  bool validation_ = false;
  bool cache_loaded_ = false;
  std::string cache_path_;

  mutable std::mutex pipelines_mutex_;
  std::map<std::string, std::unique_ptr<Pipeline>> pipelines_;
  std::mutex queue_mutex_;
  std::mutex pool_mutex_;
};

}  // namespace pagc
