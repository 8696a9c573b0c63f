// `binpick planner-check --planner [NAME=]exec:COMMAND [--scenario F] [--seed S]
// [--captures K] [--planner-timeout S]`: runs the settled piles of trials 0..K-1 of seed
// S through the planner protocol, exactly as `binpick trials` would, and prints per reply
// what binpick would do with each grasp (executable, or skipped and why), so a planner's
// wrapper can be debugged without running trials. Exit 1 when the planner failed the
// protocol on any capture (timeout, crash, malformed reply), 2 for bad options.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "core/errors.h"
#include "eval/cli/command_registry.h"
#include "eval/cli/options.h"
#include "sim/pick/external_planner.h"
#include "sim/pick/grasp_source.h"
#include "sim/pick/pick_trial.h"
#include "sim/pick/silhouette_trial.h"
#include "sim/scene/scenario.h"
#include "sim/sensor/depth_camera.h"

namespace binpick::eval::cli {
namespace {

struct PlannerCheckArgs {
  SceneOptions scene;
  std::string planner;
  std::int64_t captures = 3;
  double timeout = 30.0;
};

// One grasp's verdict: "executable (part P, ...)" or "skipped: why".
std::string Verdict(const sim::PickTrial& trial, const mjData& state, const sim::SourcePlan& plan,
                    const sim::PlannedGrasp& grasp) {
  const sim::GripperDef& gripper = trial.scene().scenario().gripper;
  std::string why;
  const std::optional<sim::PickRequest> request =
      sim::ToPickRequest(grasp, gripper, sim::PartTopFromDepth(plan.depth, grasp, gripper), &why);
  if (!request) return "skipped: " + why;
  const int part = sim::TargetPartAt(trial.scene(), state, grasp);
  if (part < 0) return "skipped: aimed at no part";
  const double pre = std::isnan(grasp.pre_grasp_opening)
                         ? std::min(grasp.opening + 2.0 * gripper.approach_margin,
                                    gripper.max_opening)
                         : grasp.pre_grasp_opening;
  char text[160];
  std::snprintf(text, sizeof text, "executable (part %d, opening %.4f m, pre-grasp %.4f m, tip_z %.4f m)",
                part, grasp.opening, pre, request->tip_z);
  return text;
}

void RunPlannerCheck(const PlannerCheckArgs& args) {
  core::ThrowUnless(sim::IsGraspSourceName(args.planner) &&
                        sim::GraspSourceLabel(args.planner) != "dense-antipodal",
                    "--planner: expected exec:COMMAND or NAME=exec:COMMAND, got '" +
                        args.planner + "'");
  const sim::Scenario scenario = sim::LoadScenario(ScenarioFile(args.scene));
  const std::unique_ptr<sim::GraspSource> source =
      sim::MakeGraspSource(args.planner, scenario, args.timeout);
  sim::PickTrial trial(scenario);
  int failed = 0;
  for (std::int64_t i = 0; i < args.captures; ++i) {
    const sim::PileResult pile = trial.SettledPile(args.scene.seed, i);
    std::printf("capture %lld (seed %llu, index %lld): ", static_cast<long long>(i),
                static_cast<unsigned long long>(args.scene.seed), static_cast<long long>(i));
    if (pile.status == sim::PileStatus::kExploded) {
      std::printf("pile exploded, not sent (%s)\n", pile.detail.c_str());
      continue;
    }
    const sim::SourcePlan plan = source->Plan(
        trial.scene(), *pile.data,
        sim::TrialStreamSeed(args.scene.seed, i, sim::kDepthCameraStream));
    std::printf("planning %.3f s wall, %.3f s cpu\n", plan.planning_time_s,
                plan.planning_cpu_time_s.value_or(-1.0));
    if (!plan.error.empty()) {
      ++failed;
      std::printf("  protocol failure: %s\n", plan.error.c_str());
    } else {
      if (plan.request_protocol != sim::kPlannerProtocol) {
        std::printf("  refused the %s request; asked again as %s\n", sim::kPlannerProtocol,
                    plan.request_protocol.c_str());
      }
      std::printf("  reply read as %s: %zu grasps%s\n", plan.reply_protocol.c_str(),
                  plan.grasps.size(), plan.info.is_null() ? "" : ", info kept");
    }
    for (size_t g = 0; g < plan.grasps.size(); ++g) {
      std::printf("  grasp %zu (score %g): %s\n", g, plan.grasps[g].score,
                  Verdict(trial, *pile.data, plan, plan.grasps[g]).c_str());
    }
    if (!plan.stderr_log.empty()) {
      std::string e = plan.stderr_log;
      while (!e.empty() && e.back() == '\n') e.pop_back();
      std::printf("  stderr (last %zu bytes): %s\n", e.size(),
                  e.substr(e.size() > 300 ? e.size() - 300 : 0).c_str());
    }
  }
  std::printf("%s: %lld of %lld replies failed the protocol\n", failed > 0 ? "FAIL" : "ok",
              static_cast<long long>(failed), static_cast<long long>(args.captures));
  if (failed > 0) throw CLI::RuntimeError(1);
}

void SetupPlannerCheck(CLI::App& app) {
  auto args = std::make_shared<PlannerCheckArgs>();
  SceneOptionsHelp help;
  help.seed = "Master seed: the piles of trials 0..K-1 of `binpick trials --seed S` (default 1)";
  help.index_names = "";
  AddSceneOptions(app, &args->scene, help);
  app.add_option("--planner", args->planner, "exec:COMMAND or NAME=exec:COMMAND")->required();
  AddIntOption(app, "--captures", &args->captures, IntBetween(1, 1000),
               "Captures sent to the planner (default 3)");
  AddNumberOption(app, "--planner-timeout", &args->timeout, Above(0.0, "seconds"),
                  "Seconds the planner may take to reply (default 30)");
  app.callback([args] { RunPlannerCheck(*args); });
}

}  // namespace
BINPICK_REGISTER_COMMAND(planner_check, "planner-check",
                         "Send a few captures to an exec: planner and show what binpick would do "
                         "with each grasp",
                         SetupPlannerCheck);
}  // namespace binpick::eval::cli
