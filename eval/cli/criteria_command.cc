// `binpick criteria`: the grasp ranking criteria, as JSON.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "core/planner/ranking.h"
#include "eval/cli/command_registry.h"

namespace binpick::eval::cli {
namespace {

void SetupCriteria(CLI::App& app) {
  app.callback([] {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& c : core::Criteria()) {
      list.push_back({{"name", c.name}, {"description", c.description}});
    }
    std::printf("%s\n", nlohmann::json{{"criteria", list}}.dump().c_str());
  });
}

}  // namespace
BINPICK_REGISTER_COMMAND(criteria, "criteria", "List the grasp ranking criteria as JSON",
                         SetupCriteria);
}  // namespace binpick::eval::cli
