// The child-process helper the command-line tests share (tests/support/child_process.h): exit
// codes and signals told apart, stdout and stderr captured apart or merged in order, shell
// quoting that survives the shell, and a child that cannot be started failing the test, not
// crashing it.
// pagc-sanitize: test support
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "child_process.h"

using namespace pagc;

namespace {

// Sets an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    const char* old = std::getenv(name);
    had_ = old != nullptr;
    if (had_) old_ = old;
    ::setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (had_) ::setenv(name_.c_str(), old_.c_str(), 1);
    else ::unsetenv(name_.c_str());
  }

 private:
  std::string name_, old_;
  bool had_ = false;
};

}  // namespace

TEST(ChildProcess, ExitCodeAndSeparateStreams) {
  const test::RunResult r = test::run_command("printf 'to out'; printf 'to err' >&2; exit 3");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.output, "to out");
  EXPECT_EQ(r.error, "to err");
  EXPECT_EQ(r.how_it_ended(), "exit 3");
  EXPECT_EQ(test::run_command("true").exit_code, 0);
}

TEST(ChildProcess, MergedStreamsKeepTheirOrder) {
  const test::RunResult r = test::run_command("printf a; printf b >&2; printf c; printf d >&2", test::Stderr::merged);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, "abcd");
  EXPECT_EQ(r.error, "");
}

TEST(ChildProcess, ASignalIsNotAnExitCode) {
  // The shell itself killed: no exit status at all.
  const test::RunResult killed = test::run_command("kill -KILL $$");
  EXPECT_EQ(killed.exit_code, -1);
  EXPECT_EQ(killed.signal, 9);
  EXPECT_EQ(killed.how_it_ended().rfind("signal 9 (", 0), 0u) << killed.how_it_ended();
  // A command the shell waited for killed: the shell's own exit status says so (128 + 9).
  const test::RunResult waited = test::run_command("/bin/sh -c 'kill -KILL $$'; exit $?");
  EXPECT_EQ(waited.exit_code, 137);
  EXPECT_EQ(waited.signal, 0);
}

TEST(ChildProcess, QuotedWordsReachTheChildUnchanged) {
  for (const std::string s : {"", "plain", "two words", "it's", "'", "''\\'", "$HOME `id` $(id) * ? ~ ; & | < > \" \\",
                              "line one\nline two", "-n"}) {
    const test::RunResult r = test::run_command("printf '%s' " + test::shell_quote(s));
    EXPECT_EQ(r.exit_code, 0) << s;
    EXPECT_EQ(r.output, s);
  }
}

TEST(ChildProcess, LargeOutputIsCapturedWhole) {
  const test::RunResult r = test::run_command("head -c 3000000 /dev/zero; head -c 2000000 /dev/zero >&2");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output.size(), 3000000u);
  EXPECT_EQ(r.error.size(), 2000000u);
}

TEST(ChildProcess, AChildThatCannotStartFailsTheTest) {
  // The capture files go to $TMPDIR: a missing one means nothing can be started.
  const ScopedEnv tmpdir("TMPDIR", "/nonexistent/pagc-test-no-such-dir");
  static test::RunResult r;
  r.exit_code = 99;  // so that the -1 below comes from run_command
  EXPECT_NONFATAL_FAILURE(r = test::run_command("true"), "could not start the child process");
  EXPECT_EQ(r.exit_code, -1);
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.how_it_ended(), "not started");
}
