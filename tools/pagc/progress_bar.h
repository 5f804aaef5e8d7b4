#pragma once
// A progress bar for batches (infer, eval) on stderr. Shown only when there are at least two
// items and stderr is a terminal, or when forced (--progress). On a terminal it redraws one line
// in place ("\r", erase to end of line); forced onto a pipe or file it writes one plain line per
// finished item instead, so a log never holds carriage returns or escape codes.
#include <chrono>
#include <cstdio>
#include <string>

namespace pagc::cli {

class ProgressBar {
 public:
  ProgressBar(size_t total, bool force, const std::string& label);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  bool active() const { return active_; }
  // Item `index` (0-based) begins: the bar shows its name.
  void start(size_t index, const std::string& name);
  // The current item ended (ok or not).
  void done(bool ok);
  // Prints a whole line to `out` without garbling the bar (clears it, prints, redraws).
  void println(std::FILE* out, const std::string& line);
  // Clears the bar for good (also done by the destructor).
  void finish();

 private:
  void draw();
  void clear();

  size_t total_ = 0, finished_ = 0, failed_ = 0, current_ = 0;
  std::string label_, name_;
  bool active_ = false, tty_ = false, drawn_ = false;
  std::chrono::steady_clock::time_point t0_, item_t0_;
};

}  // namespace pagc::cli
