// `binpick capture [--scenario F] [--seed S] [--index I] --out DIR`: one frame of the
// scenario's depth camera over the settled pile of trial I (the pile `binpick pick` and
// `binpick trials` pick from), written as depth.png, camera.json, cloud.ply, cloud.pcd and cloud_organized.pcd
// (sim/capture_io.h). Prints a JSON summary.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "core/errors.h"
#include "eval/cli/command_registry.h"
#include "eval/cli/options.h"
#include "sim/pick/pick_trial.h"
#include "sim/pick/silhouette_trial.h"
#include "sim/scene/pile.h"
#include "sim/scene/scenario.h"
#include "sim/sensor/capture_io.h"
#include "sim/sensor/depth_camera.h"

namespace binpick::eval::cli {
namespace {

struct CaptureOptions {
  SceneOptions scene;
  std::string out;
};

void RunCapture(const CaptureOptions& o) {
  const std::uint64_t seed = o.scene.seed;
  const std::int64_t index = o.scene.index;
  const std::string file = ScenarioFile(o.scene);
  const sim::Scenario scenario = sim::LoadScenario(file);
  sim::PickTrial trial(scenario);
  const sim::PileResult pile = trial.SettledPile(seed, index);
  if (pile.status == sim::PileStatus::kExploded) {
    throw std::runtime_error("pile exploded: " + pile.detail + " (nothing written)");
  }
  const std::uint64_t camera_seed = sim::TrialStreamSeed(seed, index, sim::kDepthCameraStream);
  const sim::DepthCamera camera(trial.scene().model(), scenario.depth_camera);
  const sim::DepthFrame frame = camera.Capture(*pile.data, camera_seed);

  nlohmann::ordered_json extra;
  extra["scenario"] = file;
  extra["seed"] = seed;
  extra["index"] = index;
  extra["camera_seed"] = camera_seed;
  extra["pile_status"] = sim::PileStatusName(pile.status);
  extra["points"] = frame.points;
  extra["frame_time_s"] = frame.sensing_time_s;
  extra["gamma_factor"] = frame.gamma_factor;
  extra["dropped_incidence"] = frame.dropped_incidence;
  extra["dropped_edges"] = frame.dropped_edges;
  extra["min_range"] = scenario.depth_camera.min_range;
  extra["max_range"] = scenario.depth_camera.max_range;
  extra["max_incidence_rad"] = scenario.depth_camera.noise.max_incidence;
  const sim::CaptureFiles files = sim::WriteCapture(o.out, frame.image, extra);

  nlohmann::ordered_json summary;
  summary["files"] = {{"depth_png", files.depth_png},
                      {"camera_json", files.camera_json},
                      {"ply", files.ply},
                      {"pcd", files.pcd}};
  summary["pile_status"] = sim::PileStatusName(pile.status);
  summary["seed"] = seed;
  summary["index"] = index;
  summary["width"] = frame.image.width();
  summary["height"] = frame.image.height();
  summary["points"] = frame.points;
  summary["returns"] = frame.image.ReturnCount();
  summary["frame_time_s"] = frame.sensing_time_s;
  summary["capture_wall_time_s"] = frame.wall_time_s;
  std::printf("%s\n", summary.dump().c_str());
}

void SetupCapture(CLI::App& app) {
  auto options = std::make_shared<CaptureOptions>();
  SceneOptionsHelp help;
  help.index = "Trial index: whose pile is captured (default 0)";
  AddSceneOptions(app, &options->scene, help);
  AddOutputFolder(app, &options->out, "Output folder (created if missing)")->required();
  app.callback([options] { RunCapture(*options); });
}

}  // namespace

BINPICK_REGISTER_COMMAND(
    capture, "capture", "Capture a depth frame of a settled pile: depth PNG, camera JSON, PLY, PCD",
    SetupCapture);

}  // namespace binpick::eval::cli
