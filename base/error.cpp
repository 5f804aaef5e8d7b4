#include "base/error.h"

namespace pagc {

const char* to_string(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::InvalidArgument: return "invalid argument";
    case ErrorKind::BadFile: return "bad file";
    case ErrorKind::Unsupported: return "unsupported";
    case ErrorKind::NoDevice: return "no device";
    case ErrorKind::MissingFeature: return "missing feature";
    case ErrorKind::OutOfDeviceMemory: return "out of device memory";
    case ErrorKind::DeviceLost: return "device lost";
    case ErrorKind::Vulkan: return "vulkan error";
    case ErrorKind::Internal: return "internal error";
  }
  return "error";
}

}  // namespace pagc
