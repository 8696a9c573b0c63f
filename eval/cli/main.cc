// The binpick command line: one program, one subcommand per capability.
#include <algorithm>
#include <cstdio>
#include <exception>

#include "core/errors.h"
#include "eval/cli/command_registry.h"

namespace binpick::eval::cli {
std::vector<Command>& CommandRegistry() {
  static std::vector<Command> commands;
  return commands;
}
}  // namespace binpick::eval::cli

int main(int argc, char** argv) {
  using binpick::eval::cli::CommandRegistry;
  CLI::App app{"binpick: a physics-based testbed for model-free robotic bin picking"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("binpick ") + BINPICK_VERSION);

  // Register in name order so --help is stable whatever the link order.
  auto commands = CommandRegistry();
  std::sort(commands.begin(), commands.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  for (const auto& command : commands) {
    CLI::App* sub = app.add_subcommand(command.name, command.description);
    command.setup(*sub);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const binpick::core::InputError& e) {
    std::fprintf(stderr, "binpick: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "binpick: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
