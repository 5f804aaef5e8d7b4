#pragma once
// Warnings the library wants a person to see (stale cache, missing layer...). Sent to stderr by
// default; an application or a test can redirect them.
#include <functional>
#include <string>

namespace pagc {

using LogSink = std::function<void(const std::string&)>;

void log_warning(const std::string& msg);
void log_info(const std::string& msg);
// Replaces the sink; returns the previous one. Pass nullptr to restore stderr.
LogSink set_log_sink(LogSink sink);

}  // namespace pagc
