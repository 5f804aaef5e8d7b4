#include "pagc_cli.h"

#include <cstdlib>
#include <regex>
#include <sstream>

#include "child_process.h"

namespace pagc::test {

std::string pagc_binary() {
  const char* b = std::getenv("PAGC_BINARY_DIR");
  return std::string(b ? b : "build") + "/bin/pagc";
}

CliRun run_cli(const std::string& command) {
  RunResult run = run_command(command);
  CliRun r{run.exit_code, std::move(run.output), std::move(run.error), {}, {}};
  static const std::regex report("pagc: validation: (\\d+) errors, (\\d+) warnings");
  std::istringstream ss(r.err);
  for (std::string line; std::getline(ss, line);) {
    std::smatch m;
    if (std::regex_match(line, m, report))
      r.validation_reports.emplace_back(m[1].str(), m[2].str());
    else
      r.err_lines.push_back(line);
  }
  return r;
}

CliRun run_pagc(const std::string& args, const std::string& env) {
  return run_cli((env.empty() ? "" : env + " ") + shell_quote(pagc_binary()) + " " + args);
}

}  // namespace pagc::test
