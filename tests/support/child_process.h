#pragma once
// Child processes for the tests that run a command line (the pagc binaries, cmake, chromium): a
// shell command run to its end with what it wrote captured, and quoting for building one.
#include <string>

namespace pagc::test {

// How a child ended and what it wrote.
struct RunResult {
  int exit_code = -1;  // its exit status; -1 when it did not exit (a signal ended it, or it never started)
  int signal = 0;      // the signal that ended it, 0 when none did
  std::string output;  // its stdout (and stderr, when merged)
  std::string error;   // its stderr ("" when merged into output)

  // "exit 3", "signal 11 (Segmentation fault)" or "not started": for failure messages and logs.
  std::string how_it_ended() const;
};

// Where the child's stderr goes.
enum class Stderr { separate, merged };

// Runs `command` through /bin/sh -c with this process's environment and stdin, waits for it, and
// returns its stdout and stderr (each captured in an unnamed temporary file, so a child that
// writes a lot never blocks and grandchildren that keep the streams open do not hang the test).
// The exit status is the shell's: a command the shell waited for that a signal ended reads as
// exit 128 + N, as in any shell script. When the child cannot be started (or its capture files
// cannot be made) the current test fails saying why, and the result has exit_code -1 and
// how_it_ended() "not started".
RunResult run_command(const std::string& command, Stderr stderr_to = Stderr::separate);

// `s` as one /bin/sh word: in single quotes, each ' written as '\''.
std::string shell_quote(const std::string& s);

}  // namespace pagc::test
