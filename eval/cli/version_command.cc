// `binpick version`: the versions every result record carries.
#include <cstdio>

#include "eval/cli/command_registry.h"

namespace binpick::eval::cli {
namespace {

void SetupVersion(CLI::App& app) {
  app.callback([] { std::printf("{\"binpick\":\"%s\"}\n", BINPICK_VERSION); });
}

}  // namespace
BINPICK_REGISTER_COMMAND(version, "version", "Print the binpick version as JSON", SetupVersion);
}  // namespace binpick::eval::cli
