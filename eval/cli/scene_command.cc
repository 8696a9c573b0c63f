// `binpick scene [--scenario F] [--seed S] [--trial I] --out scene.xml`: settles a pile and
// writes it as a standalone MJCF, its meshes in <out stem>_meshes/ beside it, for viewing
// in `mujoco-simulate`. Prints the pile's status and ground truth as JSON.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "eval/cli/command_registry.h"
#include "eval/cli/options.h"
#include "eval/io/output_file.h"
#include "sim/scene/pile.h"
#include "sim/scene/scenario.h"

namespace binpick::eval::cli {
namespace {

namespace fs = std::filesystem;

struct SceneCommandOptions {
  SceneOptions scene;  // --trial is its index
  std::string out;
};

nlohmann::json TruthJson(const sim::PileResult& pile) {
  nlohmann::json parts = nlohmann::json::array();
  for (const sim::PartTruth& t : pile.truth.parts) {
    parts.push_back({{"part", t.part},
                     {"model", t.model},
                     {"position", {t.p_WP.x(), t.p_WP.y(), t.p_WP.z()}},
                     {"quaternion", {t.q_WP.w(), t.q_WP.x(), t.q_WP.y(), t.q_WP.z()}},
                     {"top_z", t.top_z},
                     {"in_bin", t.in_bin}});
  }
  nlohmann::json outline = nlohmann::json::array();
  for (const core::Contour& c : pile.truth.topmost_outline.contours) {
    nlohmann::json points = nlohmann::json::array();
    for (const core::Vec2& p : c.points) points.push_back({p.x(), p.y()});
    outline.push_back({{"closed", c.closed}, {"points", points}});
  }
  return {{"parts", parts},
          {"topmost", pile.truth.topmost},
          {"topmost_outline", {{"contours", outline}}}};
}

void RunScene(const SceneCommandOptions& options) {
  const std::string path = ScenarioFile(options.scene);
  const sim::Scenario scenario = sim::LoadScenario(path);
  const sim::Scene scene = sim::Scene::Build(scenario);
  for (const std::string& w : scene.warnings())
    std::fprintf(stderr, "binpick: warning: %s\n", w.c_str());
  // TrialIndex() keeps the index an int.
  const int trial = static_cast<int>(options.scene.index);
  const sim::PileResult pile = sim::GeneratePile(scene, options.scene.seed, trial);

  // Meshes go in <stem>_meshes/ next to the XML, which names them relatively.
  const fs::path out(options.out);
  const std::string mesh_dir = out.stem().string() + "_meshes";
  const fs::path folder = out.has_parent_path() ? out.parent_path() : fs::path(".");
  const sim::MjcfExport exported = sim::ExportMjcf(scene, *pile.data, mesh_dir);
  std::error_code ec;
  fs::create_directories(folder / mesh_dir, ec);
  if (ec)
    throw std::runtime_error("cannot create '" + (folder / mesh_dir).string() +
                             "': " + ec.message());
  for (const sim::VirtualFile& f : exported.files)
    WriteFileAtomically((folder / f.name).string(), f.content);
  WriteFileAtomically(options.out, exported.xml);

  nlohmann::json report = {{"scenario", path},
                           {"seed", options.scene.seed},
                           {"trial", trial},
                           {"pile_seed", pile.pile_seed},
                           {"draw", pile.draw},
                           {"discarded", pile.discarded},
                           {"status", sim::PileStatusName(pile.status)},
                           {"detail", pile.detail},
                           {"sim_time_s", pile.sim_time},
                           {"steps", pile.steps},
                           {"out", options.out},
                           {"truth", TruthJson(pile)}};
  std::printf("%s\n", report.dump().c_str());
  if (pile.status != sim::PileStatus::kSettled) {
    throw std::runtime_error(std::string("pile ") + sim::PileStatusName(pile.status) + ": " +
                             pile.detail + " (the scene was written anyway)");
  }
}

void SetupScene(CLI::App& app) {
  auto options = std::make_shared<SceneCommandOptions>();
  SceneOptionsHelp help;
  help.scenario =
      "Scenario JSON (default: scenarios/paper.json, found via BINPICK_SOURCE_DIR, the "
      "executable's location, or the current directory)";
  help.seed = "Master seed (default 1)";
  help.index_names = "--trial";
  help.index = "Trial index: the pile of trial I of a run (default 0)";
  AddSceneOptions(app, &options->scene, help);
  app.add_option("--out", options->out, "Output MJCF file; meshes go to <stem>_meshes/ beside it")
      ->required();
  app.callback([options] { RunScene(*options); });
}

}  // namespace
BINPICK_REGISTER_COMMAND(scene, "scene", "Settle a pile and write it as a standalone MJCF scene",
                         SetupScene);
}  // namespace binpick::eval::cli
