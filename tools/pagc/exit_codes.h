#pragma once
// The exit codes of `pagc` (also in README.md "Command line" and the `pagc --help` footer), and
// the one exception the commands throw to end with a specific code.
#include <stdexcept>
#include <string>

#include "base/error.h"

namespace pagc::cli {

enum ExitCode : int {
  kOk = 0,
  kSomeFailed = 1,   // a batch (infer/eval) went on past an image that failed; the others are written
  kUsage = 2,        // bad command line (unknown option, missing or malformed argument)
  kBadInput = 3,     // a model, image, depth or list file is missing, unreadable or invalid
  kDevice = 4,       // no usable Vulkan device, the --device asked for is absent, a Vulkan failure
  kOutput = 5,       // an output file or directory cannot be written
  kInternal = 6,     // a bug in pagc, or validation-layer errors with PAGC_VALIDATION=1
};

// The text of the `pagc --help` footer.
const char* exit_code_help();

// A failure with the exit code it ends with. The message is one line.
class CliError : public std::runtime_error {
 public:
  CliError(int code, const std::string& msg) : std::runtime_error(msg), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

// The code a library error ends with when nothing more specific is known: file and argument
// problems are bad input, device-side kinds are device errors.
int exit_code_for(ErrorKind kind);

}  // namespace pagc::cli
