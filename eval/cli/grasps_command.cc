// `binpick grasps`: stable two-finger grasps of a silhouette, ranked, as JSON (and SVG).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/errors.h"
#include "core/planner/grasp.h"
#include "core/planner/ranking.h"
#include "core/geometry/silhouette.h"
#include "eval/cli/command_registry.h"
#include "eval/cli/number_option.h"
#include "eval/io/grasp_json.h"
#include "eval/io/output_file.h"
#include "io/silhouette_io.h"
#include "eval/report/svg_grasps.h"

namespace binpick::eval::cli {
namespace {

struct GraspsOptions {
  std::string silhouette;
  std::string finger_length = "0.03";
  std::string finger_thickness = "0.01";
  std::string max_opening = "0.12";
  std::string friction = "0";
  std::string criterion = "paper";
  std::string top;
  std::string svg;
};

double ParseNumber(const std::string& option, const std::string& text, bool allow_zero) {
  const double v = ParseNumberOption(option, text);
  core::ThrowUnless(allow_zero ? v >= 0.0 : v > 0.0, "option " + option + ": expected a number " +
                                                         (allow_zero ? ">= 0" : "> 0") + ", got '" +
                                                         text + "'");
  return v;
}

int ParseCount(const std::string& option, const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  core::ThrowUnless(!text.empty() && end && *end == '\0' && errno == 0 && v > 0 && v < 1000000000,
                    "option " + option + ": expected a positive integer, got '" + text + "'");
  return static_cast<int>(v);
}

void Run(const GraspsOptions& o) {
  // Options first (cheap), then the file, then the planner; output only once all succeed.
  core::Grasper grasper;
  grasper.finger_length = ParseNumber("--finger-length", o.finger_length, false);
  grasper.finger_thickness = ParseNumber("--finger-thickness", o.finger_thickness, false);
  grasper.max_opening = ParseNumber("--max-opening", o.max_opening, false);
  grasper.friction = ParseNumber("--friction", o.friction, true);
  const core::Criterion& criterion = core::FindCriterion(o.criterion);
  const int top = o.top.empty() ? -1 : ParseCount("--top", o.top);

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
  app.add_option("--finger-length", options->finger_length, "finger length L, m (0.03)");
  app.add_option("--finger-thickness", options->finger_thickness,
                 "finger thickness behind the contact edge, m (0.01)");
  app.add_option("--max-opening", options->max_opening, "largest aperture, m (0.12)");
  app.add_option("--friction", options->friction, "Coulomb friction mu >= 0 (0: the paper)");
  app.add_option("--criterion", options->criterion,
                 "ranking criterion (see `binpick criteria`; default paper)");
  app.add_option("--top", options->top, "print only the K best grasps");
  app.add_option("--svg", options->svg, "also draw the silhouette, primitives and grasps");
  app.callback([options] { Run(*options); });
}

}  // namespace
BINPICK_REGISTER_COMMAND(grasps, "grasps",
                         "Stable two-finger grasps of a silhouette, ranked, as JSON", SetupGrasps);
}  // namespace binpick::eval::cli
