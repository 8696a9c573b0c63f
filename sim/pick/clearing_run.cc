#include "sim/pick/clearing_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/errors.h"
#include "core/planner/ranking.h"
#include "sim/scene/pile.h"

namespace binpick::sim {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Where parts leave the cell: a row on the ground, 20 m from the bin.
constexpr double kParkX = 20.0;
constexpr double kParkPitch = 1.0;

std::uint64_t Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
// The stream seed of attempt `attempt` of criterion `criterion` in clearing run
// `index`.
std::uint64_t AttemptSeed(std::uint64_t seed, std::int64_t index, std::uint64_t criterion,
                          std::uint64_t attempt) {
  constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
  std::uint64_t z = Mix(seed + kGolden * static_cast<std::uint64_t>(index + 1));
  z = Mix(z + kGolden * (criterion + 1));
  return Mix(z + kGolden * (attempt + 1));
}

// Lowest world z of a part's geoms (mesh vertices; bounding spheres for other
// shapes).
double LowestPoint(const mjModel& m, const mjData& d, const ScenePart& part) {
  double lowest = std::numeric_limits<double>::infinity();
  for (int g = part.first_geom; g < part.first_geom + part.geom_count; ++g) {
    const mjtNum* p = d.geom_xpos + 3 * g;
    const mjtNum* r = d.geom_xmat + 9 * g;
    const int mesh = m.geom_dataid[g];
    if (m.geom_type[g] == mjGEOM_MESH && mesh >= 0) {
      for (int v = 0; v < m.mesh_vertnum[mesh]; ++v) {
        const float* x = m.mesh_vert + 3 * (m.mesh_vertadr[mesh] + v);
        const double vx = static_cast<double>(x[0]), vy = static_cast<double>(x[1]),
                     vz = static_cast<double>(x[2]);
        lowest = std::min(lowest, p[2] + r[6] * vx + r[7] * vy + r[8] * vz);
      }
    } else {
      lowest = std::min(lowest, p[2] - m.geom_rbound[g]);
    }
  }
  return lowest;
}

// Moves part `part` to parking slot `slot` on the ground, at rest, same
// orientation.
void Park(const Scene& scene, mjData* d, int part, int slot) {
  const mjModel& m = scene.model();
  const ScenePart& p = scene.parts()[static_cast<size_t>(part)];
  const double lowest = LowestPoint(m, *d, p);
  mjtNum* q = d->qpos + p.qpos_adr;
  q[0] = kParkX + kParkPitch * slot;
  q[1] = 0.0;
  q[2] += 0.0005 - lowest;  // 0.5 mm above the ground
  for (int k = 0; k < 6; ++k) d->qvel[p.dof_adr + k] = 0.0;
  mj_forward(&m, d);
}

bool InBin(const Scenario& s, const core::Vec3& p) {
  return std::abs(p.x()) < 0.5 * s.bin.inner_size[0] &&
         std::abs(p.y()) < 0.5 * s.bin.inner_size[1] && p.z() > -0.01 && p.z() < s.bin.height;
}

// Parks every part that has left the bin (each in its own slot, once).
class BinTidier {
 public:
  BinTidier(const Scene& scene, mjData* d)
      : scene_(scene), d_(d), parked_(scene.parts().size(), false) {}

  // Parks the parts that left the bin since the last call; returns how many are in it.
  int Tidy() {
    int in_bin = 0;
    for (int i = 0; i < static_cast<int>(parked_.size()); ++i) {
      if (parked_[static_cast<size_t>(i)]) continue;
      if (InBin(scene_.scenario(), scene_.PartPosition(*d_, i))) {
        ++in_bin;
      } else {
        Park(scene_, d_, i, slots_++);
        parked_[static_cast<size_t>(i)] = true;
      }
    }
    return in_bin;
  }

 private:
  const Scene& scene_;
  mjData* d_;
  std::vector<bool> parked_;
  int slots_ = 0;
};

// A pile that exploded: one physics_failure pick, nothing cleared.
void RecordExplodedPile(const std::string& criterion, const PileResult& pile,
                        ClearingResult* result) {
  PickTrialResult failed;
  failed.criterion = criterion;
  failed.outcome = PickOutcome::kPhysicsFailure;
  failed.pile_status = result->pile_status;
  failed.detail = "pile: " + pile.detail;
  result->picks.push_back(failed);
  result->end = ClearingEnd::kPhysicsFailure;
}

// Picks from `work` with criterion number `c` until the bin is empty, max_failures
// picks in a row failed, or the physics failed.
void ClearBin(PickTrial& trial, mjData* work, std::uint64_t seed, std::int64_t index, size_t c,
              int max_failures, ClearingResult* result) {
  BinTidier tidier(trial.scene(), work);
  result->parts_in_bin = tidier.Tidy();
  int failures_in_a_row = 0;
  for (std::uint64_t attempt = 0;; ++attempt) {
    result->parts_left = tidier.Tidy();
    if (result->parts_left == 0) {
      result->end = ClearingEnd::kCleared;
      return;
    }
    if (failures_in_a_row >= max_failures) {
      result->end = ClearingEnd::kFailures;
      return;
    }
    PickTrialResult pick =
        trial.PickFrom(work, AttemptSeed(seed, index, c, attempt), result->criterion);
    pick.pile_status = result->pile_status;
    result->points += pick.points;
    result->simulated_time_s += pick.simulated_time_s;
    const PickOutcome outcome = pick.outcome;
    result->picks.push_back(std::move(pick));
    if (outcome == PickOutcome::kPhysicsFailure) {
      result->end = ClearingEnd::kPhysicsFailure;
      result->parts_left = tidier.Tidy();
      return;
    }
    if (outcome == PickOutcome::kSuccess) {
      ++result->picked;
      failures_in_a_row = 0;
    } else {
      ++failures_in_a_row;
    }
  }
}

}  // namespace

const char* ClearingEndName(ClearingEnd end) {
  switch (end) {
    case ClearingEnd::kCleared:
      return "cleared";
    case ClearingEnd::kFailures:
      return "failures";
    case ClearingEnd::kPhysicsFailure:
      return "physics_failure";
  }
  return "unknown";
}

ClearingRun::ClearingRun(const Scenario& scenario)
    : trial_(scenario), work_(trial_.scene().MakeData()) {}

std::vector<ClearingResult> ClearingRun::Run(std::uint64_t seed, std::int64_t index,
                                             const std::vector<std::string>& criteria,
                                             int max_failures) {
  core::ThrowUnless(max_failures >= 1,
                    "--clear: K must be >= 1, got " + std::to_string(max_failures));
  for (const std::string& name : criteria) core::FindCriterion(name);
  const auto run_start = Clock::now();
  const Scene& scene = trial_.scene();
  const mjModel& model = scene.model();
  // One pile, shared by the criteria.
  std::vector<ClearingResult> results(criteria.size());
  PileResult pile = GeneratePile(scene, seed, static_cast<int>(index));
  const double pile_time = Seconds(run_start);
  const double pile_share = pile_time / static_cast<double>(criteria.size());
  for (size_t c = 0; c < criteria.size(); ++c) {
    const auto criterion_start = Clock::now();
    ClearingResult& result = results[c];
    result.criterion = criteria[c];
    result.pile_status = PileStatusName(pile.status);
    if (pile.status == PileStatus::kExploded) {
      RecordExplodedPile(criteria[c], pile, &result);
      result.wall_time_s = pile_share;
      continue;
    }
    // This criterion's copy of the settled pile, cleared.
    CopyDataInUse(model, *pile.data, work_.get());
    mj_forward(&model, work_.get());
    ClearBin(trial_, work_.get(), seed, index, c, max_failures, &result);
    // This criterion's run, with an equal share of the pile's settling.
    result.wall_time_s = Seconds(criterion_start) + pile_share;
  }
  return results;
}

}  // namespace binpick::sim
