#include "eval/stats/candidate_evaluation.h"

#include "core/errors.h"
#include "eval/run/evaluate_all.h"
#include "io/silhouette_io.h"

namespace binpick::eval {
namespace {

using Json = nlohmann::json;

const Json& Field(const Json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  core::ThrowUnless(it != j.end(), where + "." + key + ": missing");
  return *it;
}

}  // namespace

Evaluation ReadEvaluation(const TrialRecord& record, const std::string& file) {
  const std::string where =
      file + ": trial " + std::to_string(record.index) + ": details.evaluate_all";
  Evaluation e;
  e.index = record.index;
  e.seed = record.seed;
  const Json& j = record.details.at("evaluate_all");
  const Json& grasper = Field(j, "grasper", where);
  const auto number = [&](const Json& o, const char* key) {
    const Json& v = Field(o, key, where + ".grasper");
    core::ThrowUnless(v.is_number(), where + ".grasper." + key + ": not a number: " + v.dump());
    return v.get<double>();
  };
  e.grasper.finger_length = number(grasper, "finger_length");
  e.grasper.finger_thickness = number(grasper, "finger_thickness");
  e.grasper.max_opening = number(grasper, "max_opening");
  e.grasper.friction = number(grasper, "friction");
  e.silhouette = io::ParseSilhouetteJson(Field(j, "silhouette", where).dump(), where + ".silhouette");
  const Json& grasps = Field(j, "grasps", where);
  core::ThrowUnless(grasps.is_array(), where + ".grasps: not an array");
  for (size_t g = 0; g < grasps.size(); ++g) {
    bool feasible = false;
    e.grasps.push_back(
        EvaluatedGraspFromJson(grasps[g], where + ".grasps[" + std::to_string(g) + "]", &feasible));
    e.feasible.push_back(feasible);
  }
  e.success.assign(e.grasps.size(), -1);
  e.admissible.assign(e.grasps.size(), false);
  const Json& candidates = Field(j, "candidates", where);
  core::ThrowUnless(candidates.is_array(), where + ".candidates: not an array");
  for (const Json& c : candidates) {
    const Json& g = Field(c, "grasp", where + ".candidates");
    core::ThrowUnless(g.is_number_integer() && g.get<std::int64_t>() >= 0 &&
                          g.get<std::int64_t>() < static_cast<std::int64_t>(e.grasps.size()),
                      where + ".candidates.grasp: not a grasp index: " + g.dump());
    const auto i = g.get<size_t>();
    e.admissible[i] = Field(c, "admissible", where + ".candidates").get<bool>();
    e.success[i] = Field(c, "outcome", where + ".candidates") == "success" ? 1 : 0;
  }
  return e;
}

}  // namespace binpick::eval
