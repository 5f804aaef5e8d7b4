#include "tools/pagc/exit_codes.h"

namespace pagc::cli {

const char* exit_code_help() {
  return "Exit codes:\n"
         "  0  success\n"
         "  1  some images failed (the batch went on; the others are written)\n"
         "  2  bad command line\n"
         "  3  bad input file (model, image, depth or list missing, unreadable or invalid)\n"
         "  4  device error (no usable Vulkan device, --device not found, Vulkan failure)\n"
         "  5  output not writable\n"
         "  6  internal error, or validation-layer errors with PAGC_VALIDATION=1\n"
         "Errors are one line on stderr: 'pagc: <message>'.";
}

int exit_code_for(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::InvalidArgument:
    case ErrorKind::BadFile:
    case ErrorKind::Unsupported:
      return kBadInput;
    case ErrorKind::NoDevice:
    case ErrorKind::MissingFeature:
    case ErrorKind::OutOfDeviceMemory:
    case ErrorKind::DeviceLost:
    case ErrorKind::Vulkan:
      return kDevice;
    case ErrorKind::Internal:
      break;
  }
  return kInternal;
}

}  // namespace pagc::cli
