// `binpick render [--scenario F] [--seed S] [--index I] [--criterion NAME[,NAME...]]
//                 --out DIR [--width W] [--height H] [--top-camera ...] [--oblique-camera
//                 ...] [--table-camera ...] [--shadows] [--replay]`: replays one trial (exactly the
// pile, silhouette and grasps that `binpick pick --scenario F --seed S` sees for I = 0,
// and trial I of `binpick trials`) and writes its views as PNG files, rendered
// off-screen (eval/snapshots.h lists the files); with --replay, also its 3D replay
// (OUT/replay.html, docs/replay.md).
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/planner/ranking.h"
#include "eval/cli/command_registry.h"
#include "eval/cli/options.h"
#include "eval/report/replay_html.h"
#include "eval/report/snapshots.h"
#include "sim/pick/pick_trial.h"
#include "sim/scene/scenario.h"

namespace binpick::eval::cli {
namespace {

struct RenderArgs {
  SceneOptions scene;
  std::vector<std::string> criteria;
  std::string out;
  int width = 1280;
  int height = 960;
  std::string top_camera, oblique_camera, table_camera;
  bool shadows = false;
  bool replay = false;
};

// "EX,EY,EZ,TX,TY,TZ[,FOVY]": eye and target in the world frame (m), vertical field of
// view (degrees, default 45). Up is world +z, or +y for a camera looking straight down.
std::optional<sim::RenderCamera> ParseCamera(const std::string& option, const std::string& text) {
  if (text.empty()) return std::nullopt;
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(x)) {
      throw core::InputError(option + ": expected EX,EY,EZ,TX,TY,TZ[,FOVY] (numbers), got \"" +
                             text + "\"");
    }
    v.push_back(x);
  }
  if (v.size() != 6 && v.size() != 7) {
    throw core::InputError(option + ": expected 6 or 7 numbers EX,EY,EZ,TX,TY,TZ[,FOVY], got \"" +
                           text + "\"");
  }
  sim::RenderCamera c;
  c.eye_W = Eigen::Vector3d(v[0], v[1], v[2]);
  c.target_W = Eigen::Vector3d(v[3], v[4], v[5]);
  c.fovy_deg = v.size() == 7 ? v[6] : 45.0;
  const Eigen::Vector3d d = c.target_W - c.eye_W;
  if (d.norm() < 1e-9)
    throw core::InputError(option + ": eye and target coincide: \"" + text + "\"");
  if (!(c.fovy_deg > 0.0 && c.fovy_deg < 180.0)) {
    throw core::InputError(option + ": FOVY must be in (0, 180) degrees, got " +
                           std::to_string(c.fovy_deg));
  }
  c.up_W = d.normalized().cross(Eigen::Vector3d::UnitZ()).norm() < 1e-6 ? Eigen::Vector3d::UnitY()
                                                                        : Eigen::Vector3d::UnitZ();
  return c;
}

void RunRender(const RenderArgs& args) {
  SnapshotOptions options;
  options.width = args.width;
  options.height = args.height;
  options.shadows = args.shadows;
  options.top = ParseCamera("--top-camera", args.top_camera);
  options.oblique = ParseCamera("--oblique-camera", args.oblique_camera);
  options.table = ParseCamera("--table-camera", args.table_camera);

  const std::string file = ScenarioFile(args.scene);
  const sim::Scenario scenario = sim::LoadScenario(file);
  std::vector<std::string> criteria = args.criteria;
  if (criteria.empty()) criteria.push_back(scenario.planner.criterion);
  for (const std::string& c : criteria) core::FindCriterion(c);  // InputError if unknown

  const auto start = std::chrono::steady_clock::now();
  sim::PickTrial trial(scenario);
  TrialSnapshotter snapshotter(trial.scene().model(), trial.scene().scenario(), options);
  std::unique_ptr<sim::ReplayRecorder> recorder;
  if (args.replay) recorder = std::make_unique<sim::ReplayRecorder>(trial.scene().model());
  std::size_t replay_bytes = 0;
  const std::vector<sim::PickTrialResult> results = RenderTrial(
      &trial, &snapshotter, args.out, args.scene.seed, args.scene.index, criteria, recorder.get(),
      &replay_bytes);

  nlohmann::ordered_json out;
  out["scenario"] = file;
  out["seed"] = args.scene.seed;
  out["index"] = args.scene.index;
  out["out"] = args.out;
  nlohmann::ordered_json outcomes = nlohmann::ordered_json::object();
  for (const sim::PickTrialResult& r : results)
    outcomes[r.criterion] = sim::PickOutcomeName(r.outcome);
  out["outcomes"] = outcomes;
  out["files"] = snapshotter.files();
  out["width"] = options.width;
  out["height"] = options.height;
  out["frames"] = snapshotter.frames();
  if (args.replay) {
    out["replay"] = args.out + "/" + kReplayFile;
    out["replay_bytes"] = replay_bytes;
  }
  out["render_time_per_frame_s"] =
      snapshotter.frames() > 0 ? snapshotter.render_seconds() / snapshotter.frames() : 0.0;
  out["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%s\n", out.dump(2).c_str());
}

void SetupRender(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  SceneOptionsHelp help;
  help.index = "Trial index (default 0: the trial of binpick pick)";
  AddSceneOptions(app, &args->scene, help);
  app.add_option("--criterion,--criteria", args->criteria,
                 "Ranking criterion; a comma list replays a multi-criterion run in its order "
                 "(default: the scenario's planner.criterion)")
      ->delimiter(',');
  AddOutputFolder(app, &args->out, "Output folder (created)")->required();
  const IntRange size = IntBetween(1, sim::kMaxRenderSize);
  AddIntOption(app, "--width", &args->width, size, "Picture width, pixels (default 1280)");
  AddIntOption(app, "--height", &args->height, size, "Picture height, pixels (default 960)");
  app.add_option("--top-camera", args->top_camera,
                 "Top view: EX,EY,EZ,TX,TY,TZ[,FOVY] (default: straight down over the bin)");
  app.add_option(
      "--oblique-camera", args->oblique_camera,
      "Pile view: EX,EY,EZ,TX,TY,TZ[,FOVY] (default: the bin from the front, 55 deg up)");
  app.add_option("--table-camera", args->table_camera,
                 "Table view: EX,EY,EZ,TX,TY,TZ[,FOVY] (default: the table from its front)");
  app.add_flag("--shadows", args->shadows, "Render shadows (about 3 times slower)");
  app.add_flag("--replay", args->replay,
               "Also record the trial and write OUT/replay.html, a 3D replay for any browser");
  app.callback([args] { RunRender(*args); });
}

}  // namespace
BINPICK_REGISTER_COMMAND(render, "render",
                         "Replay one trial and write off-screen pictures of it (PNG)", SetupRender);
}  // namespace binpick::eval::cli
