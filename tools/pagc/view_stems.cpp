#include "tools/pagc/view_stems.h"

#include <algorithm>
#include <filesystem>

#include "tools/pagc/exit_codes.h"

namespace fs = std::filesystem;

namespace pagc::cli {
namespace {

constexpr const char* kSummarySuffix = ".summary.json";

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

std::vector<std::string> result_stems(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw CliError(kBadInput, "'" + dir + "' is not a directory (expected an output directory of pagc infer)");
  std::vector<std::string> stems;
  const std::string suffix = kSummarySuffix;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0 &&
        it->is_regular_file(ec))
      stems.push_back(name.substr(0, name.size() - suffix.size()));
  }
  if (ec) throw CliError(kBadInput, "directory '" + dir + "' cannot be read: " + ec.message());
  std::sort(stems.begin(), stems.end());
  return stems;
}

std::string choose_stem(const std::string& dir, const std::string& requested) {
  const auto stems = result_stems(dir);
  if (stems.empty())
    throw CliError(kBadInput, "no result in '" + dir + "' (no <stem>" + kSummarySuffix + "; run 'pagc infer MODEL IMAGE -o " +
                                  dir + "' first)");
  if (!requested.empty()) {
    if (std::find(stems.begin(), stems.end(), requested) == stems.end())
      throw CliError(kBadInput, "no result '" + requested + "' in '" + dir + "' (it holds: " + joined(stems) + ")");
    return requested;
  }
  if (stems.size() > 1)
    throw CliError(kUsage, "'" + dir + "' holds " + std::to_string(stems.size()) + " results (" + joined(stems) +
                               "); pick one with --stem NAME");
  return stems.front();
}

}  // namespace pagc::cli
