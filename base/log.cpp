#include "base/log.h"

#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace pagc {
namespace {
std::mutex g_mutex;
LogSink g_sink;

void emit(const char* level, const std::string& msg) {
  std::lock_guard<std::mutex> lock(g_mutex);
  std::string line = std::string("pagc: ") + level + msg;
  if (g_sink)
    g_sink(line);
  else
    std::fprintf(stderr, "%s\n", line.c_str());
}
}  // namespace

void log_warning(const std::string& msg) { emit("warning: ", msg); }

void log_info(const std::string& msg) {
  static const bool quiet = [] {
    const char* q = std::getenv("PAGC_QUIET");
    return q && q[0] == '1';
  }();
  if (!quiet) emit("", msg);
}

LogSink set_log_sink(LogSink sink) {
  std::lock_guard<std::mutex> lock(g_mutex);
  LogSink old = std::move(g_sink);
  g_sink = std::move(sink);
  return old;
}

}  // namespace pagc
