#include "child_process.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

extern char** environ;

namespace pagc::test {

namespace {

// A file descriptor closed on scope exit.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }

 private:
  int fd_;
};

// An unnamed temporary file for one captured stream in $TMPDIR (or /tmp): unlinked at once
// (nothing to clean up, even when the test dies) and close-on-exec (the child sees it only where
// it is dup'ed to 1 or 2). -1 with `why` set when it cannot be made.
int open_capture_file(std::string& why) {
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::temp_directory_path(ec);
  if (ec) {
    why = "no temporary directory: " + ec.message();
    return -1;
  }
  std::string path = (dir / "pagc_test_child_XXXXXX").string();
  const int fd = ::mkostemp(path.data(), O_CLOEXEC);
  if (fd < 0) why = "cannot create " + path + ": " + std::strerror(errno);
  else ::unlink(path.c_str());
  return fd;
}

std::string read_from_start(int fd) {
  std::string s;
  if (::lseek(fd, 0, SEEK_SET) != 0) return s;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n > 0) s.append(buf, size_t(n));
    else if (n == 0 || errno != EINTR) break;
  }
  return s;
}

RunResult not_started(const std::string& command, const std::string& why) {
  ADD_FAILURE() << "could not start the child process (" << why << "): " << command;
  return RunResult{};
}

}  // namespace

std::string RunResult::how_it_ended() const {
  if (exit_code >= 0) return "exit " + std::to_string(exit_code);
  if (signal > 0) return "signal " + std::to_string(signal) + " (" + ::strsignal(signal) + ")";
  return "not started";
}

RunResult run_command(const std::string& command, Stderr stderr_to) {
  std::string why;
  const Fd out(open_capture_file(why));
  if (out.get() < 0) return not_started(command, why);
  const Fd err(stderr_to == Stderr::separate ? open_capture_file(why) : -1);
  if (stderr_to == Stderr::separate && err.get() < 0) return not_started(command, why);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out.get(), STDOUT_FILENO);
  // Merged: both streams on one file description (one offset), so their order is kept.
  posix_spawn_file_actions_adddup2(&actions, stderr_to == Stderr::separate ? err.get() : out.get(), STDERR_FILENO);
  std::string sh = "/bin/sh", dash_c = "-c", cmd = command;
  char* argv[] = {sh.data(), dash_c.data(), cmd.data(), nullptr};
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, "/bin/sh", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return not_started(command, std::string("posix_spawn /bin/sh: ") + std::strerror(rc));

  int status = 0;
  pid_t waited;
  do waited = ::waitpid(pid, &status, 0);
  while (waited < 0 && errno == EINTR);
  RunResult r;
  if (waited != pid) {
    ADD_FAILURE() << "waitpid failed (" << std::strerror(errno) << "): " << command;
    return r;
  }
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.output = read_from_start(out.get());
  if (stderr_to == Stderr::separate) r.error = read_from_start(err.get());
  return r;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace pagc::test
