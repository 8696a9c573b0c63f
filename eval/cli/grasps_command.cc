// `binpick grasps`: stable two-finger grasps of a silhouette, ranked, as JSON (and SVG).
#include <cstdio>
#include <string>

#include "core/errors.h"
#include "core/geometry/silhouette.h"
#include "core/planner/grasp.h"
#include "core/planner/ranking.h"
#include "eval/cli/command_registry.h"
#include "eval/cli/options.h"
#include "eval/io/grasp_json.h"
#include "eval/io/output_file.h"
#include "eval/report/svg_grasps.h"
#include "io/silhouette_io.h"

namespace binpick::eval::cli {
namespace {

struct GraspsOptions {
  std::string silhouette;
  core::Grasper grasper;  // the paper's gripper unless options say otherwise
  std::string criterion = "paper";
  int top = -1;  // -1: every grasp
  std::string svg;
};

void Run(const GraspsOptions& o) {
  // Options first (cheap), then the file, then the planner; output only once all succeed.
  const core::Grasper& grasper = o.grasper;
  const core::Criterion& criterion = core::FindCriterion(o.criterion);
  const int top = o.top;

  const core::Silhouette raw = io::ReadSilhouetteFile(o.silhouette);
  core::Silhouette silhouette;
  try {
    silhouette = core::NormalizeSilhouette(raw);
  } catch (const core::InputError& e) {
    throw core::InputError(o.silhouette + ": " + e.what());
  }
  std::vector<core::Grasp> grasps = core::FindGrasps(silhouette, grasper);
  const std::vector<core::Primitive> primitives = core::SegmentPrimitives(silhouette, grasper);
  core::RankGrasps(criterion, core::RankingContext(silhouette, grasper), &grasps);
  if (top >= 0 && static_cast<int>(grasps.size()) > top) grasps.resize(top);

  if (!o.svg.empty()) {
    WriteFileAtomically(o.svg, GraspFigureSvg(silhouette, primitives, grasps, grasper));
  }
  std::printf("%s\n", GraspsToJson(grasps, primitives).dump().c_str());
}

void SetupGrasps(CLI::App& app) {
  auto options = std::make_shared<GraspsOptions>();
  app.add_option("--silhouette", options->silhouette,
                 "silhouette JSON {\"contours\":[{\"points\":[[x,y],...],\"closed\":true}]}")
      ->required();
  core::Grasper& g = options->grasper;  // the defaults the help states
  g.finger_length = 0.03;
  g.finger_thickness = 0.01;
  g.max_opening = 0.12;
  g.friction = 0.0;
  AddNumberOption(app, "--finger-length", &g.finger_length, Above(0.0),
                  "finger length L, m (0.03)");
  AddNumberOption(app, "--finger-thickness", &g.finger_thickness, Above(0.0),
                  "finger thickness behind the contact edge, m (0.01)");
  AddNumberOption(app, "--max-opening", &g.max_opening, Above(0.0), "largest aperture, m (0.12)");
  AddNumberOption(app, "--friction", &g.friction, AtLeast(0.0),
                  "Coulomb friction mu >= 0 (0: the paper)");
  AddNumberOption(app, "--min-jaw-overlap", &g.min_jaw_overlap, AtLeast(0.0),
                  "let a jaw overhang a straight edge, resting on it by at least M m "
                  "(default: the paper's rule, the whole jaw on the edge or the whole edge "
                  "under the jaw)");
  app.add_option("--criterion", options->criterion,
                 "ranking criterion (see `binpick criteria`; default paper)");
  AddIntOption(app, "--top", &options->top, Positive(), "print only the K best grasps");
  app.add_option("--svg", options->svg, "also draw the silhouette, primitives and grasps");
  app.callback([options] { Run(*options); });
}

}  // namespace
BINPICK_REGISTER_COMMAND(grasps, "grasps",
                         "Stable two-finger grasps of a silhouette, ranked, as JSON", SetupGrasps);
}  // namespace binpick::eval::cli
