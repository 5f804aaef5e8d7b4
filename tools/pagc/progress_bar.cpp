#include "tools/pagc/progress_bar.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>

namespace pagc::cli {
namespace {

int terminal_columns() {
  winsize ws{};
  if (::ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col >= 20) return ws.ws_col;
  return 80;
}

double seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

ProgressBar::ProgressBar(size_t total, bool force, const std::string& label) : total_(total), label_(label) {
  tty_ = ::isatty(STDERR_FILENO) == 1;
  active_ = total >= 2 && (tty_ || force);
  t0_ = item_t0_ = std::chrono::steady_clock::now();
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::start(size_t index, const std::string& name) {
  current_ = index;
  name_ = name;
  item_t0_ = std::chrono::steady_clock::now();
  if (active_ && tty_) draw();
}

void ProgressBar::done(bool ok) {
  ++finished_;
  failed_ += !ok;
  if (!active_) return;
  if (tty_) {
    draw();
  } else {
    std::fprintf(stderr, "pagc: %s [%zu/%zu] %s %s (%.1f s)\n", label_.c_str(), finished_, total_,
                 name_.c_str(), ok ? "ok" : "failed", seconds(std::chrono::steady_clock::now() - item_t0_));
    std::fflush(stderr);
  }
}

void ProgressBar::println(std::FILE* out, const std::string& line) {
  std::fflush(stdout);
  if (active_ && tty_) clear();
  std::fprintf(out, "%s\n", line.c_str());
  std::fflush(out);
  if (active_ && tty_ && finished_ < total_) draw();
}

void ProgressBar::finish() {
  if (active_ && tty_) clear();
  active_ = false;
}

void ProgressBar::clear() {
  if (!drawn_) return;
  std::fputs("\r\033[K", stderr);
  std::fflush(stderr);
  drawn_ = false;
}

void ProgressBar::draw() {
  const double elapsed = seconds(std::chrono::steady_clock::now() - t0_);
  char tail[96];
  if (finished_ > 0 && finished_ < total_) {
    const double eta = elapsed / finished_ * (total_ - finished_);
    std::snprintf(tail, sizeof tail, " %zu/%zu%s  %.0f s, ~%.0f s left", finished_, total_,
                  failed_ ? (" (" + std::to_string(failed_) + " failed)").c_str() : "", elapsed, eta);
  } else {
    std::snprintf(tail, sizeof tail, " %zu/%zu  %.0f s", finished_, total_, elapsed);
  }
  const int cols = terminal_columns();
  const int bar = std::clamp(cols / 3, 10, 40);
  const int filled = total_ ? static_cast<int>(bar * finished_ / total_) : bar;
  std::string line = label_ + " [" + std::string(filled, '#') + std::string(bar - filled, '.') + "]" + tail;
  if (finished_ < total_ && !name_.empty()) line += "  " + name_;
  if (static_cast<int>(line.size()) > cols - 1) line.resize(std::max(0, cols - 1));
  std::fprintf(stderr, "\r%s\033[K", line.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace pagc::cli
