#pragma once
// The one exception type the library throws. Every message is a single line that names what is
// wrong and what was expected or what to try.
#include <stdexcept>
#include <string>

namespace pagc {

enum class ErrorKind {
  InvalidArgument,    // a caller passed something unusable (shape, option, flag)
  BadFile,            // a file is missing, unreadable or malformed
  Unsupported,        // valid input the engine does not handle
  NoDevice,           // no Vulkan loader, or no usable device
  MissingFeature,     // the device lacks something required
  OutOfDeviceMemory,  // an allocation failed or an arena cap was hit
  DeviceLost,         // VK_ERROR_DEVICE_LOST
  Vulkan,             // any other Vulkan failure
  Internal            // a bug in pagc
};

const char* to_string(ErrorKind kind);

class Error : public std::runtime_error {
 public:
  Error(ErrorKind k, const std::string& msg) : std::runtime_error(msg), kind_(k) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

}  // namespace pagc
