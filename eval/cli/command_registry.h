// Subcommands of the binpick executable. Each eval/cli/<name>_command.cc registers one
// with a static BINPICK_REGISTER_COMMAND, so adding a command touches no shared file.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace binpick::eval::cli {

/// Adds the subcommand's options to `app` and sets its callback. The callback runs the
/// command; it throws core::InputError for bad input and std::exception for failures.
using CommandSetup = std::function<void(CLI::App& app)>;

struct Command {
  std::string name;
  std::string description;
  CommandSetup setup;
};

std::vector<Command>& CommandRegistry();

inline bool RegisterCommand(Command command) {
  CommandRegistry().push_back(std::move(command));
  return true;
}

}  // namespace binpick::eval::cli

#define BINPICK_REGISTER_COMMAND(ident, name, description, setup)                 \
  [[maybe_unused]] static const bool binpick_command_registered_##ident =         \
      ::binpick::eval::cli::RegisterCommand({name, description, setup})
