// The pagc command line.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "engine/context.h"
#include "engine/error.h"

namespace {

int cmd_info() {
  auto devices = pagc::Context::list_devices();
  std::printf("%zu Vulkan device(s)\n", devices.size());
  for (const auto& d : devices) std::printf("  [%u] %s\n", d.index, d.caps.banner().c_str());
  pagc::ContextOptions o;
  o.quiet = true;
  pagc::Context ctx(o);
  std::printf("selected: %s\n", ctx.caps().name.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pagc: PAGCNet panoramic depth on Vulkan compute"};
  app.require_subcommand(1);
  auto* info = app.add_subcommand("info", "list Vulkan devices and their capabilities");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*info) return cmd_info();
  } catch (const pagc::Error& e) {
    std::fprintf(stderr, "pagc: %s\n", e.what());
    return 3;
  }
  return 0;
}
