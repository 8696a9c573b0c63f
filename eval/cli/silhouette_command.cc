// Over 500 lines: one command with three input sources (height map, PNG, simulated laser) that
// share its options and output.
// `binpick silhouette`: break-point following (paper section II) on a height map, a
// 16-bit PNG depth image, or the simulated laser sensor over a settled pile of a scenario;
// prints the silhouette in the format `binpick grasps` reads.
//
// The input is one of --heightmap, --depth-png or --scenario. With --scenario the pile of
// trial --index of seed --seed is settled exactly as `binpick pick` / `binpick trials`
// settle it, the search uses the same streams (sim/silhouette_trial.h), and the result is
// scored against the pile's ground truth: the top-view outline of its topmost part.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/silhouette/breakpoint_follower.h"
#include "core/silhouette/heightmap.h"
#include "eval/cli/command_registry.h"
#include "eval/cli/options.h"
#include "eval/io/heightmap_io.h"
#include "eval/io/output_file.h"
#include "eval/io/ply_writer.h"
#include "eval/report/svg.h"
#include "eval/stats/silhouette_score.h"
#include "io/silhouette_io.h"
#include "sim/pick/gripper_model.h"
#include "sim/pick/pick_trial.h"
#include "sim/pick/silhouette_trial.h"
#include "sim/scene/pile.h"
#include "sim/scene/scenario.h"
#include "sim/scene/workpiece.h"

namespace binpick::eval::cli {
namespace {

// Numbers not given are std::nullopt, lists "": height-map options are refused, not
// ignored, with --scenario.
struct SilhouetteOptions {
  std::string heightmap;
  std::string depth_png;
  std::optional<double> depth_scale;
  std::optional<double> cell;
  std::string origin;
  std::optional<double> sensor_height;
  std::optional<double> noise_mm;  // none = 0
  std::optional<double> dropout;
  std::optional<double> spot_mm;
  std::string region;
  std::optional<double> floor_z;
  std::string interior;
  std::vector<std::string> set;
  std::string svg;
  SceneOptions scene;  // scenario "": a height map; index only with a scenario
  std::string ply;
  std::string ply_format = "binary";
};

std::vector<double> ParseList(const std::string& option, const std::string& text, size_t count,
                              const std::string& form) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(ParseNumberOption(option, item));
  core::ThrowUnless(out.size() == count && !text.empty() && text.back() != ',',
                    "option " + option + ": expected " + form + ", got '" + text + "'");
  return out;
}

// --set NAME=VALUE: any BreakpointParams field, by the names the scenario JSON uses.
void ApplySetting(const std::string& setting, core::BreakpointParams* p) {
  const size_t eq = setting.find('=');
  core::ThrowUnless(eq != std::string::npos && eq > 0,
                    "option --set: expected NAME=VALUE, got '" + setting + "'");
  const std::string name = setting.substr(0, eq);
  const std::string value = setting.substr(eq + 1);
  const std::string option = "--set " + name;
  auto as_int = [&](int* field) {
    const double v = ParseNumberOption(option, value);
    core::ThrowUnless(v == std::floor(v) && std::abs(v) < 1e9,
                      "option " + option + ": expected an integer, got '" + value + "'");
    *field = static_cast<int>(v);
  };
  struct Real {
    const char* name;
    double* field;
  };
  const Real reals[] = {{"dz", &p->dz},
                        {"march_step", &p->march_step},
                        {"follow_step", &p->follow_step},
                        {"max_distance", &p->max_distance},
                        {"bisection_accuracy", &p->bisection_accuracy},
                        {"max_unobserved_sector", &p->max_unobserved_sector},
                        {"max_turn", &p->max_turn},
                        {"turn_step", &p->turn_step},
                        {"polyline_tolerance", &p->polyline_tolerance},
                        {"corner_min_turn", &p->corner_min_turn}};
  for (const Real& r : reals) {
    if (name == r.name) {
      *r.field = ParseNumberOption(option, value);
      return;
    }
  }
  struct Integer {
    const char* name;
    int* field;
  };
  const Integer ints[] = {
      {"num_random_points", &p->num_random_points}, {"min_directions", &p->min_directions},
      {"empty_directions", &p->empty_directions},   {"max_directions", &p->max_directions},
      {"max_restarts", &p->max_restarts},           {"max_measurements", &p->max_measurements}};
  for (const Integer& i : ints) {
    if (name == i.name) {
      as_int(i.field);
      return;
    }
  }
  std::string names;
  for (const Real& r : reals) names += std::string(names.empty() ? "" : ", ") + r.name;
  for (const Integer& i : ints) names += std::string(", ") + i.name;
  throw core::InputError("option --set: unknown parameter '" + name + "' (known: " + names + ")");
}

// Where the measurements come from.
struct Input {
  std::unique_ptr<core::RangeSensor> sensor;
  core::SearchRegion region;
  core::Vec2 lo = core::Vec2::Zero(), hi = core::Vec2::Zero();  // extent, for the figure
};

Input MakeInput(const SilhouetteOptions& o, std::uint64_t seed) {
  const bool json = !o.heightmap.empty(), png = !o.depth_png.empty();
  core::ThrowUnless(
      json != png,
      "give exactly one of --heightmap FILE.json, --depth-png FILE or --scenario FILE.json");
  if (json) {
    core::ThrowUnless(!o.depth_scale && !o.cell && o.origin.empty() && !o.sensor_height,
                      "--depth-scale, --cell, --origin and --sensor-height go with --depth-png");
  }
  core::HeightMap map;
  if (json) {
    map = ReadHeightMapFile(o.heightmap);
  } else {
    core::ThrowUnless(o.depth_scale && o.cell && o.sensor_height,
                      "--depth-png needs --depth-scale, --cell and --sensor-height");
    DepthPngOptions d;
    d.depth_scale = *o.depth_scale;
    d.cell = *o.cell;
    d.sensor_height = *o.sensor_height;
    if (!o.origin.empty()) {
      const auto xy = ParseList("--origin", o.origin, 2, "X,Y");
      d.origin_W = core::Vec2(xy[0], xy[1]);
    }
    map = ReadDepthPng(o.depth_png, d);
  }
  core::HeightMapSensorOptions sensor_options;
  if (o.noise_mm) sensor_options.noise_sigma = 0.001 * *o.noise_mm;
  if (o.dropout) sensor_options.dropout_probability = *o.dropout;
  if (o.spot_mm) sensor_options.spot_radius = 0.001 * *o.spot_mm;
  // The sensor's stream is not the algorithm's: derived from the seed, distinct.
  sensor_options.seed = core::SplitMix64(seed ^ 0x5e4502ULL);

  Input input;
  input.lo = map.origin_W;
  input.hi = map.Node(map.cols - 1, map.rows - 1);
  input.region.min_W = input.lo;
  input.region.max_W = input.hi;
  if (!o.region.empty()) {
    const auto r = ParseList("--region", o.region, 4, "X0,Y0,X1,Y1");
    core::ThrowUnless(r[0] <= r[2] && r[1] <= r[3],
                      "option --region: expected X0 <= X1 and Y0 <= Y1, got '" + o.region + "'");
    input.region.min_W = core::Vec2(r[0], r[1]);
    input.region.max_W = core::Vec2(r[2], r[3]);
  }
  if (o.floor_z) input.region.floor_z = *o.floor_z;
  if (!o.interior.empty()) {
    const auto r = ParseList("--interior", o.interior, 4, "X0,Y0,X1,Y1");
    core::ThrowUnless(r[0] < r[2] && r[1] < r[3],
                      "option --interior: expected X0 < X1 and Y0 < Y1, got '" + o.interior + "'");
    input.region.interior_min_W = core::Vec2(r[0], r[1]);
    input.region.interior_max_W = core::Vec2(r[2], r[3]);
  }
  input.sensor = std::make_unique<core::HeightMapSensor>(std::move(map), sensor_options);
  return input;
}

// Figure 3a of the paper: the laser's path (dotted), the measured points by purpose,
// and the approximated silhouette; the true outline (grey) when it is known.
std::string SilhouetteFigureSvg(const core::BreakpointResult& r, const Input& input,
                                const core::Silhouette* truth = nullptr) {
  SvgDocument svg(800.0);
  SvgStyle frame;
  frame.stroke = "#cccccc";
  frame.stroke_width = 1.0;
  svg.Polyline({input.lo, {input.hi.x(), input.lo.y()}, input.hi, {input.lo.x(), input.hi.y()}},
               true, frame);
  // The laser's course, measurement after measurement (the random points excluded).
  std::vector<core::Vec2> path{r.origin_W.head<2>()};
  for (const core::MeasurementRecord& m : r.trace) {
    if (m.kind != core::MeasurementKind::kRandom) path.push_back(m.target_W);
  }
  SvgStyle laser;
  laser.stroke = "#888888";
  laser.stroke_width = 0.6;
  laser.dash = "2 2";
  if (path.size() >= 2) svg.Polyline(path, false, laser);
  if (truth != nullptr) {
    SvgStyle true_outline;
    true_outline.stroke = "#555555";
    true_outline.stroke_width = 1.5;
    for (const core::Contour& c : truth->contours) svg.Polyline(c.points, c.closed, true_outline);
  }
  for (const core::MeasurementRecord& m : r.trace) {
    SvgStyle dot;
    dot.stroke = "none";
    double radius = 1.6;
    switch (m.kind) {
      case core::MeasurementKind::kRandom:
        dot.fill = "#999999";
        radius = 2.5;
        break;
      case core::MeasurementKind::kMarch:
        dot.fill = "#1f77b4";
        break;
      case core::MeasurementKind::kFollow:
        dot.fill = "#ff7f0e";
        break;
      case core::MeasurementKind::kBisect:
        dot.fill = "#d62728";
        radius = 1.0;
        break;
    }
    if (!m.p_WS) {  // no return: hollow
      dot.stroke = dot.fill;
      dot.fill = "none";
      dot.stroke_width = 0.6;
    }
    svg.Point(m.target_W, radius, dot);
  }
  SvgStyle outline;
  outline.stroke = "#2ca02c";
  outline.stroke_width = 2.5;
  for (const core::Contour& c : r.silhouette.contours) svg.Polyline(c.points, c.closed, outline);
  SvgStyle origin;
  origin.fill = "black";
  origin.stroke = "none";
  svg.Point(r.origin_W.head<2>(), 4.0, origin);
  std::ostringstream caption;
  caption << "binpick silhouette: " << core::BreakpointStatusName(r.status) << ", "
          << r.measurements << " measurements (grey random, blue march, orange follow, red "
          << "bisection, hollow = no return; green = silhouette"
          << (truth != nullptr ? "; dark grey = true outline)" : ")");
  svg.Text({input.lo.x(), input.hi.y()}, caption.str(), 11.0);
  return svg.ToString();
}

// Every returned point of the height-map sensor's run (it knows no cameras or spread).
std::vector<PlyPoint> TracePoints(const core::BreakpointResult& r) {
  std::vector<PlyPoint> points;
  for (const core::MeasurementRecord& m : r.trace) {
    if (m.p_WS) points.push_back({*m.p_WS, 0, 0.0});
  }
  return points;
}

std::vector<PlyPoint> LaserPoints(const std::vector<sim::RecordedPoint>& recorded) {
  std::vector<PlyPoint> points;
  points.reserve(recorded.size());
  for (const sim::RecordedPoint& p : recorded) {
    points.push_back({p.p_WS, static_cast<std::uint8_t>(p.cameras_used), p.depth_spread});
  }
  return points;
}

// The silhouette document shared by both modes (what `binpick grasps` reads).
nlohmann::json ResultJson(const core::BreakpointResult& r) {
  nlohmann::json out = io::SilhouetteToJson(r.silhouette);
  out["measurements"] = r.measurements;
  out["origin"] = {r.origin_W.x(), r.origin_W.y(), r.origin_W.z()};
  out["status"] = core::BreakpointStatusName(r.status);
  return out;
}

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

// Finite numbers as they are; +inf (no silhouette) as null.
nlohmann::json FiniteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

// The scores of `found` against `truth`, or null when there is no true outline.
nlohmann::json ScoreJson(const core::Silhouette& found, const core::Silhouette& truth) {
  bool has_area = false;
  for (const core::Contour& c : truth.contours) has_area |= c.closed && c.points.size() >= 3;
  if (!has_area) return nullptr;
  const SilhouetteScore score = ScoreSilhouette(found, truth);
  return {{"iou", score.iou},
          {"hausdorff_mm", FiniteOrNull(1e3 * score.hausdorff)},
          {"coverage", score.coverage},
          {"area_m2", score.area},
          {"true_area_m2", score.true_area}};
}

// Options that only make sense for height maps are refused, not ignored.
void RefuseHeightMapOptions(const SilhouetteOptions& o) {
  const struct {
    const char* name;
    bool given;
  } height_map_only[] = {{"--depth-scale", o.depth_scale.has_value()},
                         {"--cell", o.cell.has_value()},
                         {"--origin", !o.origin.empty()},
                         {"--sensor-height", o.sensor_height.has_value()},
                         {"--noise-mm", o.noise_mm.has_value()},
                         {"--dropout", o.dropout.has_value()},
                         {"--spot-mm", o.spot_mm.has_value()},
                         {"--region", !o.region.empty()},
                         {"--floor-z", o.floor_z.has_value()},
                         {"--interior", !o.interior.empty()}};
  for (const auto& option : height_map_only) {
    core::ThrowUnless(!option.given, std::string("option ") + option.name +
                                         " goes with --heightmap or --depth-png, not "
                                         "--scenario (the sensor and the bin are the "
                                         "scenario's)");
  }
}

// The truth (the topmost part, and the part under the search origin) and the scores of
// the extracted silhouette `r` against both, into `out`.
void AddTruthAndScores(const sim::Scene& scene, const sim::Scenario& scenario,
                       const sim::PileResult& pile, const core::BreakpointResult& r,
                       nlohmann::json* out_json) {
  nlohmann::json& out = *out_json;
  const core::Silhouette& truth = pile.truth.topmost_outline;
  nlohmann::json t;
  t["topmost_part"] = pile.truth.topmost;
  t["topmost_model"] =
      pile.truth.topmost >= 0
          ? nlohmann::json(pile.truth.parts[static_cast<size_t>(pile.truth.topmost)].model)
          : nlohmann::json(nullptr);
  const bool searched =
      pile.status != sim::PileStatus::kExploded && r.status == core::BreakpointStatus::kOk;
  const int origin_part =
      searched ? sim::PartAtPoint(scene, *pile.data, r.origin_W, scenario.sensor.laser_pivot) : -1;
  t["origin_part"] = origin_part;
  t["origin_on_topmost"] = origin_part >= 0 && origin_part == pile.truth.topmost;
  out["truth"] = t;
  out["score"] = ScoreJson(r.silhouette, truth);  // null: no part in the bin
  // The part the search followed need not be the topmost one (the origin is the highest
  // of a few random points): its own outline scores the following itself.
  core::Silhouette followed;
  if (origin_part >= 0) {
    const sim::PartTruth& part = pile.truth.parts[static_cast<size_t>(origin_part)];
    followed = sim::TopViewOutline(scene.workpieces()[static_cast<size_t>(part.workpiece)],
                                   part.p_WP, part.q_WP);
  }
  out["score_origin_part"] = ScoreJson(r.silhouette, followed);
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
