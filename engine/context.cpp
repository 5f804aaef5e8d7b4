#include "engine/context.h"

#include <algorithm>
#include <chrono>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "base/error.h"
#include "engine/caps_adjustment.h"
#include "engine/limits_profile.h"
#include "base/log.h"
#include "engine/pipeline_cache_file.h"
#include "engine/shader_registry.h"
#include "engine/spirv_local_size.h"
#include "engine/validation.h"
#include "engine/vk_check.h"

namespace pagc {
namespace {

bool env_flag(const char* name, bool fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  return v[0] == '1' || v[0] == 'y' || v[0] == 'Y' || v[0] == 't' || v[0] == 'T';
}

void ensure_loader() {
  static const VkResult r = volkInitialize();
  if (r != VK_SUCCESS)
    throw Error(ErrorKind::NoDevice,
                "no Vulkan loader found (libvulkan.so.1): install one with "
                "'apt-get install libvulkan1 mesa-vulkan-drivers'");
}

VKAPI_ATTR VkBool32 VKAPI_CALL on_validation_message(
    VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
    const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
  const bool is_error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  const std::string msg = data && data->pMessage ? data->pMessage : "(no message)";
  validation::record(is_error, msg);
  log_warning(std::string("validation ") + (is_error ? "error: " : "warning: ") + msg);
  return VK_FALSE;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

int type_rank(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
    default: return 0;
  }
}

bool has_extension(VkPhysicalDevice pd, const char* name) {
  uint32_t n = 0;
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> exts(n);
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, exts.data());
  for (const auto& e : exts)
    if (std::strcmp(e.extensionName, name) == 0) return true;
  return false;
}

bool instance_has_extension(const char* name) {
  uint32_t n = 0;
  vkEnumerateInstanceExtensionProperties(nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> exts(n);
  vkEnumerateInstanceExtensionProperties(nullptr, &n, exts.data());
  for (const auto& e : exts)
    if (std::strcmp(e.extensionName, name) == 0) return true;
  return false;
}

// Fills everything that can be read from a physical device alone.
DeviceCaps query_caps(VkPhysicalDevice pd) {
  DeviceCaps c;
  VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
  VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  props2.pNext = &subgroup;
  const bool driver_props = has_extension(pd, VK_KHR_DRIVER_PROPERTIES_EXTENSION_NAME);
  if (driver_props) subgroup.pNext = &driver;
  vkGetPhysicalDeviceProperties2(pd, &props2);
  const VkPhysicalDeviceProperties& p = props2.properties;
  c.name = p.deviceName;
  c.type = p.deviceType;
  c.vendor_id = p.vendorID;
  c.device_id = p.deviceID;
  c.driver_version = p.driverVersion;
  c.api_version = p.apiVersion;
  std::memcpy(c.pipeline_cache_uuid, p.pipelineCacheUUID, VK_UUID_SIZE);
  if (driver_props) {
    c.driver_id = driver.driverID;
    c.driver_name = driver.driverName;
    c.driver_info = driver.driverInfo;
  }
  // Measured on lavapipe: shaders/attention_softmax.comp, ops/reduce_mean.cpp (DeviceQuirks).
  if (c.driver_id == VK_DRIVER_ID_MESA_LLVMPIPE) c.quirks.loop_iteration_cap = 65535;
  // Measured on lavapipe 22.3: repeated first-dispatch compiles (DeviceQuirks).
  if (c.driver_id == VK_DRIVER_ID_MESA_LLVMPIPE) c.quirks.texel_view_keyed_compiles = true;
  c.max_storage_buffer_range = p.limits.maxStorageBufferRange;
  c.max_texel_buffer_elements = p.limits.maxTexelBufferElements;
  c.min_storage_buffer_offset_alignment = p.limits.minStorageBufferOffsetAlignment;
  c.min_texel_buffer_offset_alignment = p.limits.minTexelBufferOffsetAlignment;
  c.max_compute_shared_memory = p.limits.maxComputeSharedMemorySize;
  c.max_workgroup_invocations = p.limits.maxComputeWorkGroupInvocations;
  for (int i = 0; i < 3; ++i) {
    c.max_workgroup_count[i] = p.limits.maxComputeWorkGroupCount[i];
    c.max_workgroup_size[i] = p.limits.maxComputeWorkGroupSize[i];
  }
  c.max_push_constants_size = p.limits.maxPushConstantsSize;
  c.timestamp_period_ns = p.limits.timestampPeriod;
  c.subgroup_size = subgroup.subgroupSize;
  c.subgroup_arithmetic = (subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) &&
                          (subgroup.supportedOperations & VK_SUBGROUP_FEATURE_ARITHMETIC_BIT);
  c.subgroup_shuffle = (subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) &&
                       (subgroup.supportedOperations & VK_SUBGROUP_FEATURE_SHUFFLE_BIT);

  VkPhysicalDeviceMaintenance3Properties m3{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &m3};
  vkGetPhysicalDeviceProperties2(pd, &p2);
  c.max_memory_allocation_size = m3.maxMemoryAllocationSize;

  VkPhysicalDevice16BitStorageFeatures s16{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_16BIT_STORAGE_FEATURES};
  VkPhysicalDeviceShaderFloat16Int8Features f16{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_FLOAT16_INT8_FEATURES};
  VkPhysicalDevice8BitStorageFeatures s8{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_8BIT_STORAGE_FEATURES};
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &s16};
  const bool has_f16 = has_extension(pd, VK_KHR_SHADER_FLOAT16_INT8_EXTENSION_NAME);
  const bool has_s8 = has_extension(pd, VK_KHR_8BIT_STORAGE_EXTENSION_NAME);
  void** tail = &s16.pNext;
  if (has_f16) { *tail = &f16; tail = &f16.pNext; }
  if (has_s8) { *tail = &s8; tail = &s8.pNext; }
  vkGetPhysicalDeviceFeatures2(pd, &f2);
  c.storage_16bit = s16.storageBuffer16BitAccess;
  VkFormatProperties half4{};
  vkGetPhysicalDeviceFormatProperties(pd, VK_FORMAT_R16G16B16A16_SFLOAT, &half4);
  c.fp16_texel_buffers = (half4.bufferFeatures & VK_FORMAT_FEATURE_UNIFORM_TEXEL_BUFFER_BIT) != 0;
  c.fp16_arithmetic = has_f16 && f16.shaderFloat16;
  c.int8_arithmetic = has_f16 && f16.shaderInt8;
  c.storage_8bit = has_s8 && s8.storageBuffer8BitAccess;
  c.push_descriptors = has_extension(pd, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);
  c.pipeline_statistics = f2.features.pipelineStatisticsQuery;
  if (has_extension(pd, VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME)) {
    VkPhysicalDevicePipelineExecutablePropertiesFeaturesKHR pe{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PIPELINE_EXECUTABLE_PROPERTIES_FEATURES_KHR};
    VkPhysicalDeviceFeatures2 fe{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &pe};
    vkGetPhysicalDeviceFeatures2(pd, &fe);
    c.pipeline_executable_info = pe.pipelineExecutableInfo;
  }

  VkPhysicalDeviceMemoryProperties mem{};
  vkGetPhysicalDeviceMemoryProperties(pd, &mem);
  uint64_t local = 0, local_mappable_heap = 0;
  for (uint32_t h = 0; h < mem.memoryHeapCount; ++h)
    if (mem.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
      local = std::max<uint64_t>(local, mem.memoryHeaps[h].size);
  for (uint32_t t = 0; t < mem.memoryTypeCount; ++t) {
    const auto f = mem.memoryTypes[t].propertyFlags;
    const auto want = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                      VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    if ((f & want) == want)
      local_mappable_heap = std::max<uint64_t>(local_mappable_heap,
                                               mem.memoryHeaps[mem.memoryTypes[t].heapIndex].size);
  }
  c.device_local_bytes = local;
  // Unified when the largest device-local heap is mappable (not a small BAR window).
  c.unified_memory = local_mappable_heap > 0 && local_mappable_heap >= local;

  uint32_t nq = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &nq, nullptr);
  std::vector<VkQueueFamilyProperties> qf(nq);
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &nq, qf.data());
  for (const auto& q : qf)
    if (q.queueFlags & VK_QUEUE_COMPUTE_BIT) {
      c.timestamp_valid_bits = q.timestampValidBits;
      c.compute_queue = true;
      break;
    }
  c.timestamps = c.timestamp_valid_bits > 0 && p.limits.timestampComputeAndGraphics;
  return c;
}

}  // namespace

std::string requirement_message(const DeviceCaps& caps) {
  const auto unmet = caps.unmet_requirements();
  if (unmet.empty()) return "device '" + caps.name + "' meets pagc's requirements";
  std::string s = "device '" + caps.name + "' lacks ";
  for (size_t i = 0; i < unmet.size(); ++i) s += (i ? ", " : "") + unmet[i];
  return s;
}

Context::Context(const ContextOptions& options) {
  ensure_loader();
  const bool want_validation =
      options.validation < 0 ? env_flag("PAGC_VALIDATION", false) : options.validation == 1;
  requested_kernel_preference(options.kernels, false);  // a bad name fails before any Vulkan work
  check_precision_name(options.precision);
  try {
    create_instance(want_validation);
    std::string selector = options.device;
    if (selector.empty())
      if (const char* e = std::getenv("PAGC_DEVICE")) selector = e;
    pick_device(selector, requested_limits_profile(options.limits_profile));
    fill_caps();
    if (options.adjust_caps) {
      const DeviceCaps reported = caps_;
      options.adjust_caps(caps_);
      const std::string problems = caps_adjustment_problems(reported, caps_);
      if (!problems.empty())
        throw Error(ErrorKind::InvalidArgument, "ContextOptions::adjust_caps may only lower what device '" +
                                                    reported.name + "' reported, but it " + problems);
      if (!caps_.unmet_requirements().empty())
        throw Error(ErrorKind::InvalidArgument, "after ContextOptions::adjust_caps, " + requirement_message(caps_));
    }
    kernels_ = requested_kernel_preference(options.kernels, caps_.is_cpu_driver());
    storage_ = requested_precision(options.precision, caps_);
    create_device();
    load_pipeline_cache(options.cache_dir);
  } catch (...) {
    destroy();
    throw;
  }
  if (!options.quiet) log_info("device: " + caps_.banner());
}

Context::~Context() { destroy(); }

void Context::destroy() {
  if (device_) {
    vkDeviceWaitIdle(device_);
    save_pipeline_cache();
    for (auto& [key, p] : pipelines_) {
      vkDestroyPipeline(device_, p->pipeline, nullptr);
      vkDestroyPipelineLayout(device_, p->layout, nullptr);
      vkDestroyDescriptorSetLayout(device_, p->set_layout, nullptr);
    }
    pipelines_.clear();
    if (cache_) vkDestroyPipelineCache(device_, cache_, nullptr);
    if (pool_) vkDestroyCommandPool(device_, pool_, nullptr);
    vkDestroyDevice(device_, nullptr);
    device_ = VK_NULL_HANDLE;
  }
  if (messenger_) vkDestroyDebugUtilsMessengerEXT(instance_, messenger_, nullptr);
  messenger_ = VK_NULL_HANDLE;
  if (instance_) vkDestroyInstance(instance_, nullptr);
  instance_ = VK_NULL_HANDLE;
}

std::vector<DeviceSummary> Context::list_devices(const std::string& limits_profile) {
  ensure_loader();
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "pagc";
  app.apiVersion = VK_API_VERSION_1_1;
  VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ci.pApplicationInfo = &app;
  VkInstance inst = VK_NULL_HANDLE;
  vk_check(vkCreateInstance(&ci, nullptr, &inst), "vkCreateInstance");
  volkLoadInstanceOnly(inst);
  uint32_t n = 0;
  vkEnumeratePhysicalDevices(inst, &n, nullptr);
  std::vector<VkPhysicalDevice> pds(n);
  vkEnumeratePhysicalDevices(inst, &n, pds.data());
  std::vector<DeviceSummary> out;
  const std::string profile = requested_limits_profile(limits_profile);
  for (uint32_t i = 0; i < n; ++i) {
    DeviceCaps caps = query_caps(pds[i]);
    try {
      apply_limits_profile(caps, profile);
    } catch (...) {
      vkDestroyInstance(inst, nullptr);
      throw;
    }
    out.push_back({i, std::move(caps)});
  }
  vkDestroyInstance(inst, nullptr);
  return out;
}

void Context::create_instance(bool validation) {
  uint32_t loader_version = VK_API_VERSION_1_0;
  if (vkEnumerateInstanceVersion) vkEnumerateInstanceVersion(&loader_version);
  if (loader_version < VK_API_VERSION_1_1)
    throw Error(ErrorKind::NoDevice, "the Vulkan loader is older than 1.1: install libvulkan1 >= 1.1");

  std::vector<const char*> layers, exts;
  validation_ = false;
  if (validation) {
    if (validation::layer_available()) {
      layers.push_back("VK_LAYER_KHRONOS_validation");
      validation_ = true;
    } else {
      log_warning("PAGC_VALIDATION is set but VK_LAYER_KHRONOS_validation is not installed "
                  "(apt-get install vulkan-validationlayers); running without it");
    }
  }
  caps_.debug_utils = instance_has_extension(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  if (caps_.debug_utils) exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "pagc";
  app.pEngineName = "pagc";
  app.apiVersion = VK_API_VERSION_1_1;
  VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ci.pApplicationInfo = &app;
  ci.enabledLayerCount = static_cast<uint32_t>(layers.size());
  ci.ppEnabledLayerNames = layers.data();
  ci.enabledExtensionCount = static_cast<uint32_t>(exts.size());
  ci.ppEnabledExtensionNames = exts.data();

  // Synchronization validation catches missing barriers; on by default with validation.
  VkValidationFeatureEnableEXT sync = VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = &sync;
  VkDebugUtilsMessengerCreateInfoEXT mci{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  mci.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  mci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                    VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                    VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  mci.pfnUserCallback = on_validation_message;
  if (validation_) {
    if (env_flag("PAGC_VALIDATION_SYNC", true)) {
      features.pNext = ci.pNext;
      ci.pNext = &features;
    }
    if (caps_.debug_utils) {
      mci.pNext = ci.pNext;
      ci.pNext = &mci;  // also catches messages from vkCreateInstance itself
    }
  }
  VkResult r = vkCreateInstance(&ci, nullptr, &instance_);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED)
    throw Error(ErrorKind::NoDevice, std::string("no usable Vulkan driver (vkCreateInstance: ") +
                                         vk_result_name(r) +
                                         "): install one, e.g. 'apt-get install mesa-vulkan-drivers'");
  vk_check(r, "vkCreateInstance");
  volkLoadInstance(instance_);
  if (validation_ && caps_.debug_utils) {
    mci.pNext = nullptr;
    vk_check(vkCreateDebugUtilsMessengerEXT(instance_, &mci, nullptr, &messenger_),
             "vkCreateDebugUtilsMessengerEXT");
  }
}

void Context::pick_device(const std::string& selector, const std::string& profile) {
  uint32_t n = 0;
  vkEnumeratePhysicalDevices(instance_, &n, nullptr);
  if (n == 0)
    throw Error(ErrorKind::NoDevice,
                "no Vulkan device found: install a driver, e.g. 'apt-get install mesa-vulkan-drivers' (lavapipe)");
  std::vector<VkPhysicalDevice> pds(n);
  vkEnumeratePhysicalDevices(instance_, &n, pds.data());
  std::vector<DeviceCaps> all;
  for (auto pd : pds) {
    all.push_back(query_caps(pd));
    apply_limits_profile(all.back(), profile);
  }

  auto names = [&] {
    std::string s;
    for (uint32_t i = 0; i < n; ++i) s += (i ? ", " : "") + std::to_string(i) + ": " + all[i].name;
    return s;
  };
  int chosen = -1;
  if (!selector.empty()) {
    const bool numeric = std::all_of(selector.begin(), selector.end(), ::isdigit);
    if (numeric) {
      // Too many digits for an index is out of range too (std::stoul would throw out_of_range).
      const unsigned long idx = selector.size() > 9 ? n : std::stoul(selector);
      if (idx >= n)
        throw Error(ErrorKind::InvalidArgument,
                    "device index " + selector + " out of range; devices are " + names());
      chosen = static_cast<int>(idx);
    } else {
      for (uint32_t i = 0; i < n && chosen < 0; ++i)
        if (lower(all[i].name).find(lower(selector)) != std::string::npos) chosen = static_cast<int>(i);
      if (chosen < 0)
        throw Error(ErrorKind::InvalidArgument,
                    "no device name contains '" + selector + "'; devices are " + names());
    }
  } else {
    for (uint32_t i = 0; i < n; ++i)
      if (all[i].unmet_requirements().empty() &&
          (chosen < 0 || type_rank(all[i].type) > type_rank(all[chosen].type)))
        chosen = static_cast<int>(i);
    if (chosen < 0) {
      std::string why;
      for (uint32_t i = 0; i < n; ++i) why += (i ? "; " : "") + requirement_message(all[i]);
      throw Error(ErrorKind::NoDevice, "no usable Vulkan device: " + why);
    }
  }
  if (const auto unmet = all[chosen].unmet_requirements(); !unmet.empty())
    throw Error(ErrorKind::MissingFeature, requirement_message(all[chosen]));
  physical_ = pds[chosen];
  const bool utils = caps_.debug_utils;
  caps_ = all[chosen];
  caps_.debug_utils = utils;
}

void Context::fill_caps() {
  vkGetPhysicalDeviceMemoryProperties(physical_, &mem_props_);
  uint32_t nq = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &nq, nullptr);
  std::vector<VkQueueFamilyProperties> qf(nq);
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &nq, qf.data());
  int family = -1;
  // Prefer a compute-only family (async compute), else any with compute.
  for (uint32_t i = 0; i < nq; ++i)
    if ((qf[i].queueFlags & VK_QUEUE_COMPUTE_BIT) && !(qf[i].queueFlags & VK_QUEUE_GRAPHICS_BIT)) {
      family = static_cast<int>(i);
      break;
    }
  if (family < 0)
    for (uint32_t i = 0; i < nq; ++i)
      if (qf[i].queueFlags & VK_QUEUE_COMPUTE_BIT) {
        family = static_cast<int>(i);
        break;
      }
  if (family < 0)
    throw Error(ErrorKind::MissingFeature, "device '" + caps_.name + "' has no compute queue");
  queue_family_ = static_cast<uint32_t>(family);
  caps_.timestamp_valid_bits = qf[family].timestampValidBits;
  caps_.timestamps = caps_.timestamps && caps_.timestamp_valid_bits > 0;
}

void Context::create_device() {
  float prio = 1.0f;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qci.queueFamilyIndex = queue_family_;
  qci.queueCount = 1;
  qci.pQueuePriorities = &prio;

  std::vector<const char*> exts;
  VkPhysicalDevice16BitStorageFeatures s16{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_16BIT_STORAGE_FEATURES};
  VkPhysicalDeviceShaderFloat16Int8Features f16{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_FLOAT16_INT8_FEATURES};
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &s16};
  s16.storageBuffer16BitAccess = caps_.storage_16bit;
  if (caps_.fp16_arithmetic || caps_.int8_arithmetic) {
    exts.push_back(VK_KHR_SHADER_FLOAT16_INT8_EXTENSION_NAME);
    f16.shaderFloat16 = caps_.fp16_arithmetic;
    f16.shaderInt8 = caps_.int8_arithmetic;
    s16.pNext = &f16;
  }
  if (caps_.push_descriptors) exts.push_back(VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);
  if (has_extension(physical_, VK_KHR_DRIVER_PROPERTIES_EXTENSION_NAME))
    exts.push_back(VK_KHR_DRIVER_PROPERTIES_EXTENSION_NAME);
  f2.features.pipelineStatisticsQuery = caps_.pipeline_statistics;
  VkPhysicalDevicePipelineExecutablePropertiesFeaturesKHR pe{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PIPELINE_EXECUTABLE_PROPERTIES_FEATURES_KHR};
  if (caps_.pipeline_executable_info) {
    exts.push_back(VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME);
    pe.pipelineExecutableInfo = VK_TRUE;
    pe.pNext = f2.pNext;
    f2.pNext = &pe;
  }

  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &f2};
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  dci.enabledExtensionCount = static_cast<uint32_t>(exts.size());
  dci.ppEnabledExtensionNames = exts.data();
  vk_check(vkCreateDevice(physical_, &dci, nullptr, &device_), "vkCreateDevice");
  volkLoadDevice(device_);
  vkGetDeviceQueue(device_, queue_family_, 0, &queue_);

  VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pci.queueFamilyIndex = queue_family_;
  vk_check(vkCreateCommandPool(device_, &pci, nullptr, &pool_), "vkCreateCommandPool");
}

void Context::load_pipeline_cache(const std::string& dir_option) {
  const std::string dir = dir_option.empty() ? PipelineCacheFile::default_directory() : dir_option;
  std::vector<uint8_t> payload;
  if (dir != "-" && !dir.empty()) {
    cache_path_ = PipelineCacheFile::path_for(dir, caps_);
    std::string why;
    payload = PipelineCacheFile::load(cache_path_, caps_, shader_build_hash(), &why);
    if (!why.empty())
      log_warning("ignoring pipeline cache " + cache_path_ + ": " + why + "; it will be rebuilt");
  }
  VkPipelineCacheCreateInfo ci{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
  ci.initialDataSize = payload.size();
  ci.pInitialData = payload.empty() ? nullptr : payload.data();
  VkResult r = vkCreatePipelineCache(device_, &ci, nullptr, &cache_);
  if (r != VK_SUCCESS && !payload.empty()) {
    log_warning("driver rejected pipeline cache " + cache_path_ + "; starting empty");
    ci.initialDataSize = 0;
    ci.pInitialData = nullptr;
    payload.clear();
    r = vkCreatePipelineCache(device_, &ci, nullptr, &cache_);
  }
  vk_check(r, "vkCreatePipelineCache");
  cache_loaded_ = !payload.empty();
}

void Context::save_pipeline_cache() {
  if (!cache_ || cache_path_.empty()) return;
  size_t size = 0;
  if (vkGetPipelineCacheData(device_, cache_, &size, nullptr) != VK_SUCCESS || size == 0) return;
  std::vector<uint8_t> data(size);
  if (vkGetPipelineCacheData(device_, cache_, &size, data.data()) != VK_SUCCESS) return;
  data.resize(size);
  std::string why;
  if (!PipelineCacheFile::save(cache_path_, caps_, shader_build_hash(), data, &why))
    log_warning("could not save pipeline cache: " + why);
}

const Pipeline& Context::pipeline(const PipelineDesc& requested) {
  PipelineDesc desc = requested;
  if (storage_ == StorageType::F16 && !shaders::is_fp16(desc.shader) && shaders::fp16_build(desc.shader) != ShaderId::count) {
    desc = with_fp16_storage(desc);
    if (!caps_.fp16_texel_buffers) desc = with_storage_reads(desc);
  }
  const std::string key = desc.key();
  std::lock_guard<std::mutex> lock(pipelines_mutex_);
  if (auto it = pipelines_.find(key); it != pipelines_.end()) return *it->second;

  if (desc.shader >= ShaderId::count) throw Error(ErrorKind::Internal, "a pipeline description without a shader");
  const shaders::ShaderBlob* blob = &shaders::blob(desc.shader);
  auto p = std::make_unique<Pipeline>();
  p->desc = desc;

  std::vector<VkDescriptorSetLayoutBinding> binds;
  for (uint32_t i = 0; i < desc.bindings.size(); ++i) {
    VkDescriptorSetLayoutBinding b{};
    b.binding = i;
    b.descriptorCount = 1;
    b.stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    b.descriptorType = desc.bindings[i] == BindKind::Storage ? VK_DESCRIPTOR_TYPE_STORAGE_BUFFER
                                                             : VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    binds.push_back(b);
  }
  VkDescriptorSetLayoutCreateInfo sci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  sci.bindingCount = static_cast<uint32_t>(binds.size());
  sci.pBindings = binds.data();
  vk_check(vkCreateDescriptorSetLayout(device_, &sci, nullptr, &p->set_layout),
           "vkCreateDescriptorSetLayout");

  VkPushConstantRange pcr{VK_SHADER_STAGE_COMPUTE_BIT, 0, desc.push_size};
  VkPipelineLayoutCreateInfo lci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  lci.setLayoutCount = 1;
  lci.pSetLayouts = &p->set_layout;
  lci.pushConstantRangeCount = desc.push_size ? 1 : 0;
  lci.pPushConstantRanges = desc.push_size ? &pcr : nullptr;
  vk_check(vkCreatePipelineLayout(device_, &lci, nullptr, &p->layout), "vkCreatePipelineLayout");

  VkShaderModuleCreateInfo mci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  mci.codeSize = blob->word_count * 4;
  mci.pCode = blob->words;
  VkShaderModule module;
  vk_check(vkCreateShaderModule(device_, &mci, nullptr, &module), "vkCreateShaderModule");

  std::vector<VkSpecializationMapEntry> entries;
  std::vector<uint32_t> values;
  for (const auto& [id, v] : desc.spec) {
    entries.push_back({id, static_cast<uint32_t>(values.size() * 4), 4});
    values.push_back(v);
  }
  VkSpecializationInfo spec{static_cast<uint32_t>(entries.size()), entries.data(), values.size() * 4,
                            values.data()};
  VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  ci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  ci.stage.module = module;
  ci.stage.pName = "main";
  ci.stage.pSpecializationInfo = entries.empty() ? nullptr : &spec;
  ci.layout = p->layout;
  // Where the driver reports per-pipeline compiler statistics (engine/pipeline_executable_stats.h).
  if (caps_.pipeline_executable_info) ci.flags |= VK_PIPELINE_CREATE_CAPTURE_STATISTICS_BIT_KHR;
  const auto t0 = std::chrono::steady_clock::now();
  VkResult r = vkCreateComputePipelines(device_, cache_, 1, &ci, nullptr, &p->pipeline);
  p->create_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  vkDestroyShaderModule(device_, module, nullptr);
  vk_check(r, (std::string("vkCreateComputePipelines(") + desc.shader_name() + ")").c_str());
  const auto local = spirv_local_size(blob->words, blob->word_count, desc.spec);
  for (int i = 0; i < 3; ++i) p->local_size[i] = local[i];
  if (env_flag("PAGC_LOG_PIPELINES", false))
    std::fprintf(stderr, "pagc: pipeline %s: %.0f ms\n", key.c_str(), p->create_ms);
  const Pipeline& ref = *p;
  pipelines_.emplace(key, std::move(p));
  return ref;
}

std::vector<const Pipeline*> Context::pipelines() const {
  std::lock_guard<std::mutex> lock(pipelines_mutex_);
  std::vector<const Pipeline*> out;
  for (const auto& [key, p] : pipelines_) out.push_back(p.get());
  return out;
}

size_t Context::pipeline_count() const {
  std::lock_guard<std::mutex> lock(pipelines_mutex_);
  return pipelines_.size();
}

uint32_t Context::arena_memory_type(uint32_t type_bits) const {
  auto find = [&](VkMemoryPropertyFlags want) -> int {
    for (uint32_t t = 0; t < mem_props_.memoryTypeCount; ++t)
      if ((type_bits & (1u << t)) && (mem_props_.memoryTypes[t].propertyFlags & want) == want)
        return static_cast<int>(t);
    return -1;
  };
  int t = -1;
  if (caps_.unified_memory)
    t = find(VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
             VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  if (t < 0) t = find(VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  if (t < 0) t = find(0);
  if (t < 0) throw Error(ErrorKind::MissingFeature, "no memory type for storage buffers");
  return static_cast<uint32_t>(t);
}

VkDeviceSize Context::binding_alignment() const {
  VkDeviceSize a = 256;
  a = std::max<VkDeviceSize>(a, caps_.min_storage_buffer_offset_alignment);
  a = std::max<VkDeviceSize>(a, caps_.min_texel_buffer_offset_alignment);
  return a;
}

void Context::upload(const BufferRange& dst, const void* src, size_t bytes, size_t dst_offset) {
  if (dst_offset + bytes > dst.size)
    throw Error(ErrorKind::Internal, "upload of " + std::to_string(bytes) + " bytes overruns a " +
                                         std::to_string(dst.size) + "-byte range");
  if (dst.mapped) {
    std::memcpy(dst.mapped + dst_offset, src, bytes);
    return;
  }
  staging_copy(dst, const_cast<void*>(src), bytes, dst_offset, true);
}

void Context::download(const BufferRange& src, void* dst, size_t bytes, size_t src_offset) {
  if (src_offset + bytes > src.size)
    throw Error(ErrorKind::Internal, "download of " + std::to_string(bytes) + " bytes overruns a " +
                                         std::to_string(src.size) + "-byte range");
  if (src.mapped) {
    std::memcpy(dst, src.mapped + src_offset, bytes);
    return;
  }
  staging_copy(src, dst, bytes, src_offset, false);
}

void Context::staging_copy(const BufferRange& range, void* host, size_t bytes, size_t offset,
                           bool to_device) {
  if (bytes == 0) return;
  VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bci.size = bytes;
  bci.usage = VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  VkBuffer staging;
  vk_check(vkCreateBuffer(device_, &bci, nullptr, &staging), "vkCreateBuffer(staging)");
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(device_, staging, &req);
  int type = -1;
  const VkMemoryPropertyFlags want = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  for (uint32_t t = 0; t < mem_props_.memoryTypeCount && type < 0; ++t)
    if ((req.memoryTypeBits & (1u << t)) && (mem_props_.memoryTypes[t].propertyFlags & want) == want)
      type = static_cast<int>(t);
  VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  ai.allocationSize = req.size;
  ai.memoryTypeIndex = static_cast<uint32_t>(type);
  VkDeviceMemory mem;
  VkResult r = vkAllocateMemory(device_, &ai, nullptr, &mem);
  if (r != VK_SUCCESS) {
    vkDestroyBuffer(device_, staging, nullptr);
    vk_check(r, "vkAllocateMemory(staging)");
  }
  vkBindBufferMemory(device_, staging, mem, 0);
  void* ptr = nullptr;
  vkMapMemory(device_, mem, 0, bytes, 0, &ptr);
  if (to_device) std::memcpy(ptr, host, bytes);

  VkCommandBuffer cmd;
  {
    std::lock_guard<std::mutex> lock(pool_mutex_);
    VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cai.commandPool = pool_;
    cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cai.commandBufferCount = 1;
    vk_check(vkAllocateCommandBuffers(device_, &cai, &cmd), "vkAllocateCommandBuffers");
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vkBeginCommandBuffer(cmd, &bi);
    VkBufferCopy region{};
    region.size = bytes;
    if (to_device) {
      region.dstOffset = range.offset + offset;
      vkCmdCopyBuffer(cmd, staging, range.buffer, 1, &region);
    } else {
      region.srcOffset = range.offset + offset;
      VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
      mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
      mb.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
      vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                           0, 1, &mb, 0, nullptr, 0, nullptr);
      vkCmdCopyBuffer(cmd, range.buffer, staging, 1, &region);
    }
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT,
                         VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0,
                         nullptr, 0, nullptr);
    vkEndCommandBuffer(cmd);
  }
  submit_and_wait(cmd);
  {
    std::lock_guard<std::mutex> lock(pool_mutex_);
    vkFreeCommandBuffers(device_, pool_, 1, &cmd);
  }
  if (!to_device) std::memcpy(host, ptr, bytes);
  vkUnmapMemory(device_, mem);
  vkDestroyBuffer(device_, staging, nullptr);
  vkFreeMemory(device_, mem, nullptr);
}

void Context::submit_and_wait(VkCommandBuffer cmd) {
  VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence;
  vk_check(vkCreateFence(device_, &fci, nullptr, &fence), "vkCreateFence");
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd;
  VkResult r;
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    r = vkQueueSubmit(queue_, 1, &si, fence);
  }
  if (r == VK_SUCCESS) r = vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX);
  vkDestroyFence(device_, fence, nullptr);
  vk_check(r, "vkQueueSubmit/vkWaitForFences");
}

}  // namespace pagc
