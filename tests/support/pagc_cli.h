#pragma once
// The built `pagc` binary ($PAGC_BINARY_DIR/bin/pagc) as a child process, for the tests of its
// command line: exit code, stdout, stderr, and stderr's lines without the validation report
// ("pagc: validation: N errors, M warnings", printed when PAGC_VALIDATION=1), which is kept apart.
#include <string>
#include <utility>
#include <vector>

namespace pagc::test {

// $PAGC_BINARY_DIR/bin/pagc ("build/bin/pagc" when PAGC_BINARY_DIR is unset).
std::string pagc_binary();

struct CliRun {
  int rc = -1;  // RunResult::exit_code
  std::string out, err;
  std::vector<std::string> err_lines;  // stderr's lines without the validation report line(s)
  // {N, M} of each "pagc: validation: N errors, M warnings" line, in order, as printed. The
  // helper checks nothing: a test that wants 0 and 0 (or a report at all) says so.
  std::vector<std::pair<std::string, std::string>> validation_reports;
};

// Runs `command` through the shell (test::run_command, stderr separate) and splits its stderr as
// above: for any command line (an installed pagc, `env ... pagc`, another program).
CliRun run_cli(const std::string& command);

// Runs `pagc_binary() <args>`; `args` are shell words, quoted by the caller. `env`, when not
// empty, goes before the binary (e.g. "PAGC_VIEWER_DIR=/x" or "env -u PAGC_VIEWER_DIR").
CliRun run_pagc(const std::string& args, const std::string& env = "");

}  // namespace pagc::test
