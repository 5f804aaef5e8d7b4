// The pagc command line: wiring only. Each subcommand lives in its own cmd_*.cpp; exit codes in
// exit_codes.h; shared helpers in cli_common.h.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <vector>

#include "tools/pagc/cli_common.h"

int main(int argc, char** argv) {
  using namespace pagc::cli;
  CLI::App app{"pagc: PAGCNet panoramic depth on Vulkan compute"};
  app.name("pagc");
  app.require_subcommand(1);
  app.footer(std::string("Run 'pagc <command> --help' for a command's options.\n\n") + exit_code_help());
  std::vector<Command> commands = {add_infer_command(app), add_eval_command(app), add_profile_command(app),
                                   add_info_command(app), add_view_command(app),
                                   add_align_command(app)};
  // CLI11 would say "a subcommand is required" for a misspelt one; name it instead.
  bool known = argc < 2 || argv[1][0] == '-';
  for (const auto& c : commands) known = known || c.app->get_name() == argv[1];
  if (!known) {
    print_error(std::string("unknown command '") + argv[1] + "'; commands are infer, eval, profile, info, view, align (see 'pagc --help')");
    return report_validation(kUsage);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return report_validation(app.exit(e));  // --help, --help-all
    std::string help = "pagc --help";
    for (const auto& c : commands)
      if (c.app->parsed()) help = "pagc " + c.app->get_name() + " --help";
    print_error(std::string(e.what()) + " (see '" + help + "')");
    return report_validation(kUsage);
  }
  int rc = kOk;
  for (const auto& c : commands)
    if (c.app->parsed()) {
      rc = run_guarded(c.run);
      break;
    }
  return report_validation(rc);
}
