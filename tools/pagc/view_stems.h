#pragma once
// Which results an output directory of `pagc infer` holds: one per "<stem>.summary.json" (the file
// infer writes last for an image), and the choice `pagc view` makes among them.
#include <string>
#include <vector>

namespace pagc::cli {

// The stems in `dir`, sorted. CliError(kBadInput) when `dir` is not a readable directory.
std::vector<std::string> result_stems(const std::string& dir);

// `requested` when given (CliError(kBadInput) listing the stems when it is not there), else the
// only stem (CliError(kBadInput) when there is none, CliError(kUsage) listing them when there are
// several).
std::string choose_stem(const std::string& dir, const std::string& requested);

}  // namespace pagc::cli
