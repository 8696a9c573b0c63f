// Robust Ferrari-Canny, after Mahler et al. (2017), "Dex-Net 2.0": the expected epsilon
// when what was measured is slightly wrong. Each sample perturbs, independently and
// normally, with the sigmas of RankingWeights:
// - the part's pose relative to the jaws: the contacts turn about the centroid by
//   robust_angle_sigma (rad), so the pads push at a different angle to the edges' lever arms;
// - the estimated centre of mass: the centroid moves by robust_centroid_sigma (m) per axis;
// - the silhouette: every contact end moves by robust_silhouette_sigma (m) per axis.
// The stream of a grasp comes from RankingContext::seed (the trial's stream) and the
// grasp's own numbers only, so a score never depends on thread count or on which other
// grasps were ranked.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/planner/criteria/criteria.h"
#include "core/planner/criteria/wrench_space.h"

namespace binpick::core {
namespace {

std::uint64_t SplitMix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

std::uint64_t Bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// A small portable normal generator (Box-Muller on SplitMix64), identical everywhere.
class Normal {
 public:
  explicit Normal(std::uint64_t seed) : state_(seed) {}
  double Next() {
    const double u1 = (static_cast<double>(Draw() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
    const double u2 = static_cast<double>(Draw() >> 11) * 0x1.0p-53;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::uint64_t Draw() { return state_ = SplitMix(state_); }
  std::uint64_t state_;
};

std::uint64_t GraspSeed(const Grasp& g, std::uint64_t seed) {
  std::uint64_t h = SplitMix(seed);
  for (const double v : {g.theta, g.delta, g.center.x(), g.center.y(), g.aperture}) {
    h = SplitMix(h ^ Bits(v));
  }
  return h;
}

Vec2 Turn(const Vec2& p, const Vec2& about, double angle) {
  const Vec2 r = p - about;
  const double c = std::cos(angle), s = std::sin(angle);
  return about + Vec2(c * r.x() - s * r.y(), s * r.x() + c * r.y());
}

}  // namespace

double RobustEpsilonScore(const Grasp& grasp, const RankingContext& context) {
  const RankingWeights& w = context.weights;
  const Vec2& c = context.moments.centroid;
  const double mu = WrenchFriction(context.grasper);
  const double rho = TorqueScale(context);
  if (w.robust_samples <= 0) return 0.0;
  Normal normal(GraspSeed(grasp, context.seed));
  double sum = 0.0;
  for (int i = 0; i < w.robust_samples; ++i) {
    const double turn = w.robust_angle_sigma * normal.Next();
    std::array<Segment2, 2> contacts = grasp.contacts;
    for (Segment2& s : contacts) {
      const bool point = !((s.b - s.a).norm() > 1e-9);  // a vertex contact stays a point
      for (Vec2* p : {&s.a, &s.b}) {
        const Vec2 jitter(normal.Next(), normal.Next());
        *p = Turn(*p, c, turn) + w.robust_silhouette_sigma * jitter;
      }
      if (point) s.b = s.a;
    }
    const Vec2 moved(normal.Next(), normal.Next());
    sum += EpsilonOf(ContactWrenches(contacts, grasp.theta, c + w.robust_centroid_sigma * moved,
                                     mu, rho));
  }
  return sum / static_cast<double>(w.robust_samples);
}

}  // namespace binpick::core
