#include "sim/scene/pile.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

namespace binpick::sim {
namespace {

using core::Vec3;

std::uint64_t SplitMix64(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// The drop's random stream: splitmix64, doubles from the top 53 bits (same on every
// platform, unlike std::uniform_real_distribution).
class Stream {
 public:
  explicit Stream(std::uint64_t seed) : state_(seed) {}
  double Uniform() { return static_cast<double>(SplitMix64(&state_) >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

 private:
  std::uint64_t state_;
};

// Uniformly random rotation (Shoemake).
Eigen::Quaterniond RandomRotation(Stream& rng) {
  const double u1 = rng.Uniform(), u2 = rng.Uniform(), u3 = rng.Uniform();
  const double two_pi = 6.283185307179586;
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  return Eigen::Quaterniond(b * std::cos(two_pi * u3), a * std::sin(two_pi * u2),
                            a * std::cos(two_pi * u2), b * std::sin(two_pi * u3))
      .normalized();
}

struct Box3 {
  Vec3 lo, hi;
  bool Overlaps(const Box3& o, double gap) const {
    return (lo.array() - gap < o.hi.array()).all() && (o.lo.array() - gap < hi.array()).all();
  }
};

// Bounding box in W of a part posed at (p, R).
Box3 PosedBox(const Workpiece& wp, const Vec3& p, const Eigen::Matrix3d& R) {
  Box3 box{Vec3::Constant(std::numeric_limits<double>::infinity()),
           Vec3::Constant(-std::numeric_limits<double>::infinity())};
  for (const ConvexPiece& piece : wp.pieces) {
    for (const Vec3& v : piece.vertices) {
      const Vec3 w = R * v + p;
      box.lo = box.lo.cwiseMin(w);
      box.hi = box.hi.cwiseMax(w);
    }
  }
  return box;
}

std::string FormatPoint(const Vec3& p) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

// Places every part at a seeded random pose inside the bin, clear of the others.
void PlaceParts(const Scene& scene, std::uint64_t pile_seed, mjData* d) {
  const Scenario& sc = scene.scenario();
  const mjModel& m = scene.model();
  Stream rng(pile_seed);
  const double hx = 0.5 * sc.bin.inner_size[0], hy = 0.5 * sc.bin.inner_size[1];
  const double rx = 0.5 * sc.drop.region[0], ry = 0.5 * sc.drop.region[1];
  constexpr double kGap = 0.005;  // clearance between starting boxes
  constexpr int kTries = 40;
  std::vector<Box3> placed;
  for (size_t i = 0; i < scene.parts().size(); ++i) {
    const ScenePart& part = scene.parts()[i];
    const Workpiece& wp = scene.workpieces()[part.workpiece];
    const Eigen::Quaterniond q = RandomRotation(rng);
    const Eigen::Matrix3d R = q.toRotationMatrix();
    // Offsets of the posed box from the part frame origin; the centroid goes in the region.
    const Box3 local = PosedBox(wp, Vec3::Zero(), R);
    const Vec3 c = R * wp.centroid;
    // Centroid x range: inside the region and keeping the whole box inside the walls.
    const double x_lo = std::max(-rx, -hx + kGap + c.x() - local.lo.x());
    const double x_hi = std::min(rx, hx - kGap + c.x() - local.hi.x());
    const double y_lo = std::max(-ry, -hy + kGap + c.y() - local.lo.y());
    const double y_hi = std::min(ry, hy - kGap + c.y() - local.hi.y());
    Vec3 p = Vec3::Zero();
    Box3 box{};
    bool clear = false;
    for (int attempt = 0; attempt < kTries && !clear; ++attempt) {
      const double cx = x_lo <= x_hi ? rng.Uniform(x_lo, x_hi) : 0.5 * (x_lo + x_hi);
      const double cy = y_lo <= y_hi ? rng.Uniform(y_lo, y_hi) : 0.5 * (y_lo + y_hi);
      const double low = rng.Uniform(sc.drop.height[0], sc.drop.height[1]);
      p = Vec3(cx - c.x(), cy - c.y(), low - local.lo.z());
      box = Box3{local.lo + p, local.hi + p};
      clear = std::none_of(placed.begin(), placed.end(),
                           [&](const Box3& o) { return o.Overlaps(box, kGap); });
    }
    if (!clear) {  // crowded: stack it above everything placed so far, keeping the last x, y
      double top = sc.drop.height[1];
      for (const Box3& o : placed) top = std::max(top, o.hi.z());
      p.z() = top + kGap - local.lo.z();
      box = Box3{local.lo + p, local.hi + p};
    }
    placed.push_back(box);
    mjtNum* qpos = d->qpos + part.qpos_adr;
    qpos[0] = p.x();
    qpos[1] = p.y();
    qpos[2] = p.z();
    qpos[3] = q.w();
    qpos[4] = q.x();
    qpos[5] = q.y();
    qpos[6] = q.z();
    mjtNum* qvel = d->qvel + part.dof_adr;
    for (int k = 0; k < 6; ++k) qvel[k] = 0.0;
    if (sc.drop.max_speed > 0.0) {
      const Eigen::Quaterniond dir = RandomRotation(rng);
      const Vec3 v = dir.toRotationMatrix().col(2) * rng.Uniform(0.0, sc.drop.max_speed);
      qvel[0] = v.x();
      qvel[1] = v.y();
      qvel[2] = v.z();
    }
  }
  (void)m;
}

}  // namespace

const char* PileStatusName(PileStatus status) {
  switch (status) {
    case PileStatus::kSettled:
      return "settled";
    case PileStatus::kNotSettled:
      return "not_settled";
    case PileStatus::kExploded:
      return "exploded";
    case PileStatus::kLostParts:
      return "lost_parts";
  }
  return "unknown";
}

std::uint64_t PileSeed(std::uint64_t seed, int trial_index) {
  std::uint64_t state = seed;
  const std::uint64_t a = SplitMix64(&state);
  state = a ^ (static_cast<std::uint64_t>(static_cast<std::uint32_t>(trial_index)) *
               0xD1B54A32D192ED03ull);
  return SplitMix64(&state);
}

GroundTruth ComputeGroundTruth(const Scene& scene, const mjData& data) {
  const Scenario& sc = scene.scenario();
  const double hx = 0.5 * sc.bin.inner_size[0], hy = 0.5 * sc.bin.inner_size[1];
  GroundTruth truth;
  double best = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < scene.parts().size(); ++i) {
    const ScenePart& part = scene.parts()[i];
    const Workpiece& wp = scene.workpieces()[part.workpiece];
    PartTruth t;
    t.part = static_cast<int>(i);
    t.workpiece = part.workpiece;
    t.model = wp.name;
    t.p_WP = scene.PartPosition(data, t.part);
    t.q_WP = scene.PartOrientation(data, t.part);
    t.top_z = TopZ(wp, t.p_WP, t.q_WP);
    const Vec3 c = t.q_WP.toRotationMatrix() * wp.centroid + t.p_WP;
    t.in_bin = std::abs(c.x()) < hx && std::abs(c.y()) < hy && c.z() > -0.01 &&
               c.z() < sc.bin.height + 1.0 && std::isfinite(t.top_z);
    if (t.in_bin && t.top_z > best) {
      best = t.top_z;
      truth.topmost = t.part;
    }
    truth.parts.push_back(t);
  }
  if (truth.topmost >= 0) {
    const PartTruth& top = truth.parts[truth.topmost];
    truth.topmost_outline = TopViewOutline(scene.workpieces()[top.workpiece], top.p_WP, top.q_WP);
  }
  return truth;
}

std::uint64_t PileDrawSeed(std::uint64_t seed, int trial_index, int draw) {
  std::uint64_t state = PileSeed(seed, trial_index);
  if (draw == 0) return state;
  state ^= static_cast<std::uint64_t>(static_cast<std::uint32_t>(draw)) * 0x9E3779B97F4A7C15ull;
  return SplitMix64(&state);
}

namespace {

constexpr double kCreepFactor = 10.0;
constexpr double kExplodedSpeed = 50.0;  // m/s: nothing dropped from < 1 m gets near this

// What the settling loop watches: each part's bounding sphere about its centroid, the
// bin's outer half extents, and each part's centroid pose when the still window opened.
// Stillness over a window: contact jitter makes instantaneous speeds flicker, so a pile
// is still when, for still_time, no point of any part has moved farther than
// velocity_threshold * still_time from where it was when the window opened.
struct SettleWatch {
  SettleWatch(const Scene& scene, const mjData& d) : settle(scene.scenario().drop.settle) {
    const Scenario& sc = scene.scenario();
    for (const ScenePart& part : scene.parts()) {
      const Workpiece& wp = scene.workpieces()[part.workpiece];
      radius.push_back(wp.bounding_radius);
      centroid.push_back(wp.centroid);
    }
    hx = 0.5 * sc.bin.inner_size[0] + sc.bin.wall_thickness;
    hy = 0.5 * sc.bin.inner_size[1] + sc.bin.wall_thickness;
    max_travel =
        settle.velocity_threshold * std::max(settle.still_time, scene.model().opt.timestep);
    window_c.resize(radius.size());
    window_q.resize(radius.size());
    OpenWindow(scene, d);
  }

  void OpenWindow(const Scene& scene, const mjData& d) {
    window_start = d.time;
    for (size_t i = 0; i < radius.size(); ++i) {
      const Eigen::Quaterniond q = scene.PartOrientation(d, static_cast<int>(i));
      window_q[i] = q;
      window_c[i] = q * centroid[i] + scene.PartPosition(d, static_cast<int>(i));
    }
  }

  const SettleDef& settle;
  std::vector<double> radius;
  std::vector<Vec3> centroid;
  double hx = 0.0, hy = 0.0;
  double max_travel = 0.0;
  std::vector<Vec3> window_c;
  std::vector<Eigen::Quaterniond> window_q;
  double window_start = 0.0;
};

// Part `i` after a step: too fast (exploded) or out of the bin ends the drop (returns
// false, result's status and detail set); otherwise applies the creep damping and sets
// *moved when the part left its still window.
bool WatchPart(const Scene& scene, mjData* d, size_t i, const SettleWatch& w, bool* moved,
               PileResult* result) {
  const mjModel& m = scene.model();
  const ScenePart& part = scene.parts()[i];
  const mjtNum* v = d->qvel + part.dof_adr;
  // Fastest point: |v at the centroid| + |omega| * radius (omega is in the body frame).
  const Eigen::Quaterniond q = scene.PartOrientation(*d, static_cast<int>(i));
  const Vec3 omega_W = q * Vec3(v[3], v[4], v[5]);
  const Vec3 v_c = Vec3(v[0], v[1], v[2]) + omega_W.cross(q * w.centroid[i]);
  const double speed = v_c.norm() + omega_W.norm() * w.radius[i];
  const Vec3 x = scene.PartPosition(*d, static_cast<int>(i));
  if (!std::isfinite(speed) || speed > kExplodedSpeed) {
    result->status = PileStatus::kExploded;
    result->detail = "part " + std::to_string(i) + " (" + scene.workpieces()[part.workpiece].name +
                     ") reached a speed of " + std::to_string(speed) +
                     " m/s at t = " + std::to_string(d->time) + " s";
    return false;
  }
  if (std::abs(x.x()) > w.hx + 2 * w.radius[i] || std::abs(x.y()) > w.hy + 2 * w.radius[i] ||
      x.z() < -0.05) {
    result->status = PileStatus::kLostParts;
    result->detail = "part " + std::to_string(i) + " (" + scene.workpieces()[part.workpiece].name +
                     ") left the bin at " + FormatPoint(x);
    return false;
  }
  const Vec3 c = q * w.centroid[i] + x;
  const double travel = (c - w.window_c[i]).norm() + q.angularDistance(w.window_q[i]) * w.radius[i];
  *moved = *moved || travel > w.max_travel;
  // Creep damping (scenario.h): only parts that are already slow.
  mjtNum* f = d->qfrc_applied + part.dof_adr;
  const bool creeping = speed < kCreepFactor * w.settle.velocity_threshold;
  for (int k = 0; k < 6; ++k) {
    f[k] = creeping ? -w.settle.creep_damping * d->qM[m.dof_Madr[part.dof_adr + k]] * v[k] : 0.0;
  }
  return true;
}

// Steps until the pile is still, a part explodes or leaves the bin, or the timeout.
void SettlePile(const Scene& scene, mjData* d, PileResult* result, StepObserver* observer) {
  const mjModel& m = scene.model();
  SettleWatch watch(scene, *d);
  const size_t n = scene.parts().size();
  const int max_steps = static_cast<int>(std::ceil(watch.settle.timeout / m.opt.timestep));
  result->status = PileStatus::kNotSettled;
  if (observer != nullptr) observer->OnPhase("settle");
  try {
    for (int step = 0; step < max_steps; ++step) {
      mj_step(&m, d);
      if (observer != nullptr) observer->OnStep(m, *d);
      ++result->steps;
      result->max_contacts = std::max(result->max_contacts, d->ncon);
      result->max_constraints = std::max(result->max_constraints, d->nefc);
      const std::string warnings = DescribeDataWarnings(*d);
      if (!warnings.empty()) {
        result->status = PileStatus::kExploded;
        result->detail = "MuJoCo warning at t = " + std::to_string(d->time) + " s: " + warnings;
        return;
      }
      bool moved = false;
      for (size_t i = 0; i < n; ++i) {
        if (!WatchPart(scene, d, i, watch, &moved, result)) return;
      }
      if (moved) {
        watch.OpenWindow(scene, *d);
      } else if (d->time - watch.window_start >= watch.settle.still_time - 1e-9) {
        result->status = PileStatus::kSettled;
        return;
      }
    }
  } catch (const MujocoError& e) {
    result->status = PileStatus::kExploded;
    result->detail = std::string(e.what()) + " (raise physics.nstack if the stack overflowed)";
  }
}

// After settling: clean forces, the timeout's reason, the ground truth, and parts at rest
// outside the bin.
void FinishPile(const Scene& scene, mjData* d, PileResult* result) {
  const mjModel& m = scene.model();
  TakeMujocoWarnings();                                     // already reported through d->warning
  for (int k = 0; k < m.nv; ++k) d->qfrc_applied[k] = 0.0;  // later stages start clean
  result->sim_time = d->time;
  if (result->status == PileStatus::kNotSettled) {
    result->detail = "parts still moving after the timeout of " +
                     std::to_string(scene.scenario().drop.settle.timeout) + " s";
  }
  // An exploded pile has no meaningful truth (poses may be NaN): truth stays empty.
  if (result->status == PileStatus::kExploded) return;
  mj_forward(&m, d);
  result->truth = ComputeGroundTruth(scene, *d);
  if (result->status != PileStatus::kSettled) return;
  for (const PartTruth& t : result->truth.parts) {
    if (!t.in_bin) {
      result->status = PileStatus::kLostParts;
      result->detail = "part " + std::to_string(t.part) + " (" + t.model +
                       ") came to rest outside the bin at " + FormatPoint(t.p_WP);
      break;
    }
  }
}

// One drop: draw `draw` of trial `trial_index`.
PileResult DropPile(const Scene& scene, std::uint64_t seed, int trial_index, int draw,
                    DataPtr recycled, StepObserver* observer) {
  PileResult result;
  result.seed = seed;
  result.trial_index = trial_index;
  result.draw = draw;
  result.pile_seed = PileDrawSeed(seed, trial_index, draw);
  // Fresh data, or the recycled one reset.
  if (recycled) {
    scene.ResetData(recycled.get());
    result.data = std::move(recycled);
  } else {
    result.data = scene.MakeData();
  }
  mjData* d = result.data.get();
  // Seeded initial poses, then the fall.
  PlaceParts(scene, result.pile_seed, d);
  mj_forward(&scene.model(), d);
  SettlePile(scene, d, &result, observer);
  FinishPile(scene, d, &result);
  return result;
}

}  // namespace

PileResult GeneratePile(const Scene& scene, std::uint64_t seed, int trial_index, int first_draw,
                        DataPtr recycled, StepObserver* observer) {
  std::vector<std::string> discarded;
  for (int draw = first_draw;; ++draw) {
    PileResult pile = DropPile(scene, seed, trial_index, draw, std::move(recycled), observer);
    if (pile.status != PileStatus::kExploded || draw + 1 >= kMaxPileDraws) {
      pile.discarded = std::move(discarded);
      return pile;
    }
    discarded.push_back("draw " + std::to_string(draw) + ": " + pile.detail);
    recycled = std::move(pile.data);
  }
}

}  // namespace binpick::sim
