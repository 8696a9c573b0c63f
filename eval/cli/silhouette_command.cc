// `binpick silhouette`: break-point following (paper section II) on a height map, a
// 16-bit PNG depth image, or the simulated laser sensor over a settled pile of a scenario;
// prints the silhouette in the format `binpick grasps` reads.
//
// The input is one of --heightmap, --depth-png or --scenario. With --scenario the pile of
// trial --index of seed --seed is settled exactly as `binpick pick` / `binpick trials`
// settle it, the search uses the same streams (sim/silhouette_trial.h), and the result is
// scored against the pile's ground truth: the top-view outline of its topmost part.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/silhouette/breakpoint_follower.h"
#include "eval/cli/command_registry.h"
#include "eval/cli/options.h"
#include "eval/cli/silhouette_input.h"
#include "eval/cli/silhouette_output.h"
#include "eval/io/output_file.h"
#include "eval/io/ply_writer.h"
#include "io/silhouette_io.h"
#include "sim/pick/gripper_model.h"
#include "sim/pick/pick_trial.h"
#include "sim/pick/silhouette_trial.h"
#include "sim/scene/pile.h"
#include "sim/scene/scenario.h"

namespace binpick::eval::cli {
namespace {

using namespace silhouette_internal;  // the command's own options, input and outputs.

void RunHeightMap(const SilhouetteOptions& o, std::uint64_t seed, const PlyFormat ply_format) {
  core::ThrowUnless(!o.scene.index_given, "option --index goes with --scenario");
  core::BreakpointParams params;
  for (const std::string& s : o.set) ApplySetting(s, &params);
  core::ValidateBreakpointParams(params);
  Input input = MakeInput(o, seed);
  const core::BreakpointResult r =
      core::FollowBreakpoints(*input.sensor, input.region, params, seed);

  nlohmann::json out = ResultJson(r);
  if (!o.svg.empty()) WriteFileAtomically(o.svg, SilhouetteFigureSvg(r, input));
  if (!o.ply.empty()) {
    WritePlyFile(o.ply, TracePoints(r), ply_format,
                 {"binpick silhouette", "seed " + std::to_string(seed)});
  }
  std::printf("%s\n", out.dump().c_str());
  if (r.status != core::BreakpointStatus::kOk) {
    std::fprintf(stderr, "binpick: note: no workpiece: %s\n", r.reason.c_str());
  }
}

void RunScenario(const SilhouetteOptions& o, std::uint64_t seed, const PlyFormat ply_format) {
  RefuseHeightMapOptions(o);
  const std::int64_t index = o.scene.index;
  const std::string& file = o.scene.scenario;
  const sim::Scenario scenario = sim::LoadScenario(file);
  core::BreakpointParams params = scenario.planner.silhouette;
  for (const std::string& s : o.set) ApplySetting(s, &params);
  core::ValidateBreakpointParams(params);

  // The pick trial's scene (bin, parts, gripper and table), so that the pile is the one
  // `binpick pick` settles; the sensor does not see the gripper.
  sim::PickTrial trial(scenario);
  const sim::Scene& scene = trial.scene();
  const sim::GripperIds ids = sim::FindGripperIds(scene.model());
  const std::vector<int> hidden = {ids.hand_body, ids.finger_body[0], ids.finger_body[1]};
  const sim::PileResult pile = trial.SettledPile(seed, index);

  nlohmann::json out;
  sim::TrialSilhouette extracted;
  const core::Silhouette& truth = pile.truth.topmost_outline;
  if (pile.status == sim::PileStatus::kExploded) {
    // As in a pick trial: nothing is measured on a pile that blew up.
    out = io::SilhouetteToJson(core::Silhouette());
    out["measurements"] = 0;
    out["origin"] = nullptr;
    out["status"] = "no_workpiece";
  } else {
    extracted = sim::ExtractTrialSilhouette(scene.model(), *pile.data, scenario, params, hidden,
                                            seed, index, !o.ply.empty());
    out = ResultJson(extracted.result);
  }
  const core::BreakpointResult& r = extracted.result;
  out["scenario"] = file;
  out["seed"] = seed;
  out["index"] = index;
  out["pile_status"] = sim::PileStatusName(pile.status);
  out["points"] = extracted.stats.points;
  out["returns"] = extracted.stats.returns;
  out["sensor_time_s"] = extracted.stats.sensor_time;

  AddTruthAndScores(scene, scenario, pile, r, &out);

  if (!o.ply.empty()) {
    WritePlyFile(o.ply, LaserPoints(extracted.points), ply_format,
                 {"binpick silhouette", "scenario " + file, "seed " + std::to_string(seed),
                  "index " + std::to_string(index)});
    out["ply"] = o.ply;
  }
  if (!o.svg.empty()) {
    Input frame;
    const core::SearchRegion region = sim::BinSearchRegion(scenario.bin);
    frame.lo = region.min_W;
    frame.hi = region.max_W;
    WriteFileAtomically(o.svg, SilhouetteFigureSvg(r, frame, &truth));
  }
  std::printf("%s\n", out.dump().c_str());
  if (pile.status == sim::PileStatus::kExploded) {
    std::fprintf(stderr, "binpick: note: pile %s: %s\n", sim::PileStatusName(pile.status),
                 pile.detail.c_str());
  } else if (r.status != core::BreakpointStatus::kOk) {
    std::fprintf(stderr, "binpick: note: no workpiece: %s\n", r.reason.c_str());
  }
}

void Run(const SilhouetteOptions& o) {
  // Options and input first, then the extraction; outputs only once all succeeded.
  const std::uint64_t seed = o.scene.seed;
  const PlyFormat ply_format = ParsePlyFormat(o.ply_format);
  if (o.scene.scenario.empty()) {
    RunHeightMap(o, seed, ply_format);
    return;
  }
  core::ThrowUnless(o.heightmap.empty() && o.depth_png.empty(),
                    "give exactly one of --heightmap FILE.json, --depth-png FILE or --scenario "
                    "FILE.json");
  RunScenario(o, seed, ply_format);
}

void SetupSilhouette(CLI::App& app) {
  auto o = std::make_shared<SilhouetteOptions>();
  app.add_option("--heightmap", o->heightmap,
                 "height map JSON {\"cell\",\"origin\":[x0,y0],\"cols\",\"rows\",\"z\":[...]}");
  app.add_option("--depth-png", o->depth_png,
                 "16-bit PNG depth image: z = sensor_height - value * depth_scale, 0 = no return");
  AddNumberOption(app, "--depth-scale", &o->depth_scale, Above(0.0),
                  "metres per PNG depth unit (--depth-png)");
  AddNumberOption(app, "--cell", &o->cell, Above(0.0),
                  "PNG pixel size on the ground, m (--depth-png)");
  app.add_option("--origin", o->origin,
                 "X,Y of the bottom-left PNG pixel, m (--depth-png; default 0,0)");
  AddNumberOption(app, "--sensor-height", &o->sensor_height, AnyFinite(),
                  "z of the depth sensor, m (--depth-png)");
  SceneOptionsHelp help;
  help.seed = "seed of the random points, directions and noise (1)";
  help.scenario =
      "scenario JSON: settle its pile and follow on the simulated laser sensor; "
      "scores the silhouette against the topmost part's true outline";
  help.index_names = "--index,--trial";
  help.index = "trial index of the pile (--scenario; default 0)";
  AddSceneOptions(app, &o->scene, help);
  AddNumberOption(app, "--noise-mm", &o->noise_mm, AtLeast(0.0),
                  "Gaussian noise sigma on z, mm (0)");
  AddNumberOption(app, "--dropout", &o->dropout, ClosedOpen(0.0, 1.0, "a probability"),
                  "probability of no return per measurement (0)");
  AddNumberOption(app, "--spot-mm", &o->spot_mm, AtLeast(0.0),
                  "laser spot radius, mm: mixed returns at edges (0)");
  app.add_option("--region", o->region,
                 "X0,Y0,X1,Y1: rectangle of the random points (default: the whole map)");
  AddNumberOption(app, "--floor-z", &o->floor_z, AnyFinite(),
                  "bin floor height: an origin on it is no workpiece");
  app.add_option("--interior", o->interior,
                 "X0,Y0,X1,Y1: bin inner rectangle: an origin outside it is on the wall");
  app.add_option("--set", o->set,
                 "NAME=VALUE: a break-point parameter (dz, follow_step, ...), repeatable");
  app.add_option("--svg", o->svg, "also draw measured points, laser path and silhouette");
  app.add_option("--ply", o->ply, "also write every returned point to this PLY file");
  app.add_option("--ply-format", o->ply_format, "binary (default) or ascii");
  app.callback([o] { Run(*o); });
}

}  // namespace
BINPICK_REGISTER_COMMAND(silhouette, "silhouette",
                         "Silhouette of the topmost workpiece by break-point following, as JSON",
                         SetupSilhouette);
}  // namespace binpick::eval::cli
