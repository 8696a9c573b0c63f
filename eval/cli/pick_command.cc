// `binpick pick [--scenario F] [--seed S] [--index I] [--criterion NAME | --planner P]
// [--planner-timeout S] [--json OUT]`: one complete pick trial (pile, silhouette, grasps,
// landing checks, execution) and its record; trial I of a `binpick trials --seed S` run.
#include <cstdint>
#include <cstdio>
#include <string>

#include "core/errors.h"
#include "eval/cli/command_registry.h"
#include "eval/cli/options.h"
#include "eval/io/output_file.h"
#include "eval/run/pick_trial_worker.h"
#include "sim/pick/grasp_source.h"
#include "sim/pick/pick_trial.h"
#include "sim/scene/scenario.h"

namespace binpick::eval::cli {
namespace {

struct PickOptions {
  SceneOptions scene;
  std::string criterion;
  std::string planner;
  double planner_timeout = 30.0;
  std::string json_out;
};

void RunPick(const PickOptions& options) {
  const std::string file = ScenarioFile(options.scene);
  const sim::Scenario scenario = sim::LoadScenario(file);
  core::ThrowUnless(options.planner.empty() || options.criterion.empty(),
                    "--planner and --criterion both given: a pick uses one");
  core::ThrowUnless(
      options.planner.empty() || sim::IsGraspSourceName(options.planner),
      "--planner: expected dense-antipodal or exec:COMMAND, got '" + options.planner + "'");
  const std::string criterion = !options.planner.empty()
                                    ? sim::GraspSourceLabel(options.planner)
                                : options.criterion.empty() ? scenario.planner.criterion
                                                            : options.criterion;
  if (options.planner.empty()) CheckCriteriaExist({criterion});
  sim::PickTrial trial(scenario);
  trial.set_planner_timeout(options.planner_timeout);
  if (criterion != options.planner && !options.planner.empty()) {  // NAME=exec:COMMAND
    trial.AddGraspSource(sim::MakeGraspSource(options.planner, scenario, options.planner_timeout));
  }
  const std::vector<sim::PickTrialResult> results =
      trial.Run(options.scene.seed, options.scene.index, {criterion});
  nlohmann::ordered_json record = sim::PickTrialResultToJson(results.at(0));
  record["scenario"] = file;
  record["seed"] = options.scene.seed;
  record["index"] = options.scene.index;
  const std::string text = record.dump(2) + "\n";
  if (!options.json_out.empty()) WriteFileAtomically(options.json_out, text);
  std::fputs(text.c_str(), stdout);
}

void SetupPick(CLI::App& app) {
  auto options = std::make_shared<PickOptions>();
  SceneOptionsHelp help;
  help.seed = "Seed of the pile and the sensor noise (default 1)";
  help.index = "Trial index: the pile of trial I of a trials run with the same seed (default 0)";
  AddSceneOptions(app, &options->scene, help);
  app.add_option("--criterion", options->criterion,
                 "Ranking criterion (default: the scenario's planner.criterion)");
  app.add_option("--planner", options->planner,
                 "Pick with a grasp source instead: dense-antipodal, exec:COMMAND or "
                 "NAME=exec:COMMAND");
  AddNumberOption(app, "--planner-timeout", &options->planner_timeout, Above(0.0, "seconds"),
                  "Seconds an exec: planner may take to reply (default 30)");
  app.add_option("--json", options->json_out, "Also write the record to this file");
  app.callback([options] { RunPick(*options); });
}

}  // namespace
BINPICK_REGISTER_COMMAND(pick, "pick", "Run one complete pick trial and print its record",
                         SetupPick);
}  // namespace binpick::eval::cli
