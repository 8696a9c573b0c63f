// `binpick sensor-precision [--scenario F] [--set PATH=V]...`: the laser sensor measured on
// flat targets across the bin; prints JSON with sigma_z_mm, sigma_xy_mm and the points used,
// next to the analytic expectation from the geometry and the diode model, and the paper's
// figures. --set changes the scenario as `trials --set` does (one value each), so a sweep's
// points can be measured one by one.
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/errors.h"
#include "eval/cli/command_registry.h"
#include "eval/cli/options.h"
#include "eval/io/output_file.h"
#include "eval/io/ply_writer.h"
#include "eval/run/trial_runner.h"
#include "sim/scene/scenario.h"
#include "sim/sensor/flat_targets.h"
#include "sim/sensor/sensor_def.h"

namespace binpick::eval::cli {
namespace {

struct Options {
  SceneOptions scene;  // no scenario: the paper's cell
  int grid = 15;
  std::string ply;
  std::string ply_format = "binary";
  std::vector<std::string> sets;
};

// The scenario file with the --set values applied, loaded and validated as every command
// loads a scenario.
sim::Scenario ScenarioWithSets(const std::string& file, const std::vector<std::string>& sets) {
  if (sets.empty()) return sim::LoadScenario(file);
  nlohmann::json j = nlohmann::json::parse(ReadFileOrThrow(file), nullptr, false);
  core::ThrowUnless(!j.is_discarded() && j.is_object(), file + ": not a JSON object");
  for (const std::string& text : sets) {
    const SetOption set = ParseSetOption(text);
    core::ThrowUnless(set.values.size() == 1,
                      "--set " + text + ": sensor-precision takes one value per path");
    ApplySetValue(j, set.path, set.values[0]);
  }
  return sim::ParseScenario(j, file);
}

// The plates of a scenario's bin: its inner size, walls, and heights floor, half and rim.
// The scenario is loaded and validated as every command loads it (sim::LoadScenario).
void TargetsFromScenario(const sim::Scenario& scenario, sim::FlatTargetOptions& targets) {
  targets.inner_x = scenario.bin.inner_size[0];
  targets.inner_y = scenario.bin.inner_size[1];
  targets.wall_height = scenario.bin.height;
  targets.wall_thickness = scenario.bin.wall_thickness;
  targets.heights = {0.0, 0.5 * targets.wall_height, targets.wall_height};
}

double Mm(double metres) { return std::round(metres * 1e6) / 1e3; }  // to mm, 1 um steps

nlohmann::json LevelJson(const sim::FlatTargetLevel& l, bool with_height) {
  nlohmann::json j;
  if (with_height) j["height_m"] = l.height;
  j["requests"] = l.requests;
  j["returns"] = l.returns;
  j["points"] = l.points;
  j["sigma_z_mm"] = Mm(l.sigma_z);
  j["sigma_xy_mm"] = Mm(l.sigma_xy);
  j["mean_z_error_mm"] = Mm(l.mean_z_error);
  j["max_abs_z_error_mm"] = Mm(l.max_abs_z_error);
  j["expected"] = {{"sigma_z_mm", Mm(l.expected_sigma_z)},
                   {"sigma_xy_mm", Mm(l.expected_sigma_xy)},
                   {"centroid_error_diodes", std::round(l.mean_centroid_error_diodes * 1e4) / 1e4},
                   {"quantisation_only_sigma_z_mm", Mm(l.quantisation_sigma_z)},
                   {"quantisation_only_sigma_xy_mm", Mm(l.quantisation_sigma_xy)}};
  return j;
}

void Run(const Options& o) {
  sim::SensorDef sensor;
  sim::FlatTargetOptions targets;
  const std::string& file = o.scene.scenario;
  core::ThrowUnless(o.sets.empty() || !file.empty(), "--set needs --scenario");
  if (!file.empty()) {
    const sim::Scenario scenario = ScenarioWithSets(file, o.sets);
    sensor = scenario.sensor;
    TargetsFromScenario(scenario, targets);
  }
  const PlyFormat ply_format = ParsePlyFormat(o.ply_format);
  targets.grid = o.grid;
  targets.seed = o.scene.seed;
  targets.record_points = !o.ply.empty();
  const sim::FlatTargetResult result = sim::MeasureFlatTargets(sensor, targets);

  nlohmann::json out = LevelJson(result.overall, false);
  out["scenario"] = file.empty() ? "(paper defaults)" : file;
  out["seed"] = o.scene.seed;
  out["grid"] = o.grid;
  if (!o.sets.empty()) out["set"] = o.sets;
  out["paper"] = {{"sigma_z_mm", 0.7}, {"sigma_xy_mm", 0.3}};
  out["by_height"] = nlohmann::json::array();
  for (const sim::FlatTargetLevel& l : result.levels)
    out["by_height"].push_back(LevelJson(l, true));
  out["sensor_time_s"] = result.stats.sensor_time;
  out["no_return"] = {
      {"out_of_field", result.stats.by_status[static_cast<size_t>(sim::LaserStatus::kOutOfField)]},
      {"no_hit", result.stats.by_status[static_cast<size_t>(sim::LaserStatus::kNoHit)]},
      {"too_few_cameras",
       result.stats.by_status[static_cast<size_t>(sim::LaserStatus::kTooFewCameras)]},
      {"weak_signal", result.stats.by_status[static_cast<size_t>(sim::LaserStatus::kWeakSignal)]},
      {"ill_conditioned",
       result.stats.by_status[static_cast<size_t>(sim::LaserStatus::kIllConditioned)]}};
  out["sensor"] = sim::SensorDefToJson(sensor);

  if (!o.ply.empty()) {
    std::vector<PlyPoint> points;
    points.reserve(result.points.size());
    for (const sim::RecordedPoint& p : result.points) {
      points.push_back({p.p_WS, static_cast<std::uint8_t>(p.cameras_used), p.depth_spread});
    }
    WritePlyFile(o.ply, points, ply_format,
                 {"binpick sensor-precision", "seed " + std::to_string(o.scene.seed),
                  "scenario " + out["scenario"].get<std::string>()});
    out["ply"] = o.ply;
  }
  std::printf("%s\n", out.dump(2).c_str());
}

void Setup(CLI::App& app) {
  auto o = std::make_shared<Options>();
  SceneOptionsHelp help;
  help.scenario = "Scenario file: its sensor section and bin size (default: the paper's cell)";
  help.seed = "Seed of the sensor noise (default 1)";
  help.index_names = "";  // no pile: flat plates
  AddSceneOptions(app, &o->scene, help);
  AddIntOption(app, "--grid", &o->grid, IntBetween(1, 1000),
               "Aims per plate: grid x grid (default 15)");
  app.add_option("--ply", o->ply, "Also write every measured point to this PLY file");
  app.add_option("--ply-format", o->ply_format, "binary (default) or ascii");
  app.add_option("--set", o->sets,
                 "PATH=VALUE: set a scenario value (needs --scenario; repeatable)")
      ->allow_extra_args(false);
  app.callback([o] { Run(*o); });
}

}  // namespace
BINPICK_REGISTER_COMMAND(sensor_precision, "sensor-precision",
                         "Measure flat targets across the bin with the laser sensor; JSON with "
                         "sigma_z_mm, sigma_xy_mm and the points used",
                         Setup);
}  // namespace binpick::eval::cli
