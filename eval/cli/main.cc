// The binpick command line: one program, one subcommand per capability.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "core/errors.h"
#include "eval/cli/command_registry.h"

namespace binpick::eval::cli {
std::vector<Command>& CommandRegistry() {
  static std::vector<Command> commands;
  return commands;
}
}  // namespace binpick::eval::cli

namespace {

// CLI11's message as one line in binpick's voice, with where to look for the options.
std::string ParseErrorLine(const CLI::App& app, const CLI::ParseError& e) {
  std::string text = e.what();
  std::replace(text.begin(), text.end(), '\n', ' ');
  while (!text.empty() && text.back() == ' ') text.pop_back();
  if (text.size() > 1 && std::isupper(static_cast<unsigned char>(text[0])) &&
      !std::isupper(static_cast<unsigned char>(text[1]))) {
    text[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(text[0])));
  }
  const std::vector<CLI::App*> commands = app.get_subcommands();
  const std::string help =
      commands.empty() ? "binpick --help" : "binpick " + commands[0]->get_name() + " --help";
  return text + " (" + help + " lists the options)";
}

}  // namespace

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
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a command's own exit status (trials stopped by a signal)
  } catch (const CLI::ParseError& e) {
    // --help and --version print and succeed; any other parse error is bad input.
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    std::fprintf(stderr, "binpick: error: %s\n", ParseErrorLine(app, e).c_str());
    return 2;
  } catch (const binpick::core::InputError& e) {
    std::fprintf(stderr, "binpick: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "binpick: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
