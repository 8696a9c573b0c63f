// `binpick pick [--scenario F] [--seed S] [--criterion NAME] [--json OUT]`: one complete
// pick trial (pile, silhouette, grasps, landing checks, execution) and its record.
#include <cstdint>
#include <cstdio>
#include <string>

#include "eval/cli/command_registry.h"
#include "eval/output_file.h"
#include "sim/pick_trial.h"
#include "sim/scenario.h"

namespace binpick::eval::cli {
namespace {

struct PickOptions {
  std::string scenario;
  std::uint64_t seed = 1;
  std::string criterion;
  std::string json_out;
};

void RunPick(const PickOptions& options) {
  const std::string file = options.scenario.empty() ? sim::DefaultScenarioPath() : options.scenario;
  const sim::Scenario scenario = sim::LoadScenario(file);
  const std::string criterion =
      options.criterion.empty() ? scenario.planner.criterion : options.criterion;
  sim::PickTrial trial(scenario);
  const std::vector<sim::PickTrialResult> results = trial.Run(options.seed, 0, {criterion});
  nlohmann::ordered_json record = sim::PickTrialResultToJson(results.at(0));
  record["scenario"] = file;
  record["seed"] = options.seed;
  const std::string text = record.dump(2) + "\n";
  if (!options.json_out.empty()) WriteFileAtomically(options.json_out, text);
  std::fputs(text.c_str(), stdout);
}

void SetupPick(CLI::App& app) {
  auto options = std::make_shared<PickOptions>();
  app.add_option("--scenario", options->scenario, "Scenario JSON (default: scenarios/paper.json)");
  app.add_option("--seed", options->seed, "Seed of the pile and the sensor noise (default 1)");
  app.add_option("--criterion", options->criterion,
                 "Ranking criterion (default: the scenario's planner.criterion)");
  app.add_option("--json", options->json_out, "Also write the record to this file");
  app.callback([options] { RunPick(*options); });
}

}  // namespace
BINPICK_REGISTER_COMMAND(pick, "pick", "Run one complete pick trial and print its record",
                         SetupPick);
}  // namespace binpick::eval::cli
