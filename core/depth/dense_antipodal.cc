#include "core/depth/dense_antipodal.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <utility>

#include "core/checks.h"
#include "core/errors.h"
#include "core/silhouette/heightmap.h"

namespace binpick::core {
namespace {

constexpr double kRaiseStep = 0.0025;     // fingertip raise per try, m
constexpr double kFreeTolerance = 0.001;  // a sample point this far behind the surface is free
constexpr double kDuplicateDistance = 0.01;
constexpr double kWidthTolerance = 0.006;  // closing width vs the pair's, m
constexpr double kDuplicateAngle = 15.0 * kPi / 180.0;

std::uint64_t Draw(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  return SplitMix64(SplitMix64(seed ^ (stream * 0xD1B54A32D192ED03ULL)) +
                    index * 0x9E3779B97F4A7C15ULL);
}
double Normal(std::uint64_t a, std::uint64_t b) {
  const double u1 = (static_cast<double>(a >> 11) + 0.5) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * UnitDouble(b));
}

// The image prepared for sampling: holes filled, gradients, world points.
class Prepared {
 public:
  Prepared(const DepthImage& image, double edge_jump) : im_(image) {
    const int w = im_.width(), h = im_.height();
    // 1. Fill holes from the nearest surface around them, a ring per pass.
    std::vector<double>& d = im_.depth;
    double farthest = 0.0;
    for (const double z : d) farthest = std::max(farthest, z);
    for (int pass = 0; pass < 16; ++pass) {
      bool missing = false;
      std::vector<double> next = d;
      for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) {
          if (im_.At(u, v) > 0.0) continue;
          double best = 0.0;
          for (int dv = -1; dv <= 1; ++dv) {
            for (int du = -1; du <= 1; ++du) {
              if (!im_.Inside(u + du, v + dv)) continue;
              const double z = im_.At(u + du, v + dv);
              if (z > 0.0 && (best == 0.0 || z < best)) best = z;
            }
          }
          next[Index(u, v)] = best;
          missing |= best == 0.0;
        }
      }
      d.swap(next);
      if (!missing) break;
    }
    for (double& z : d) {
      if (z <= 0.0) z = farthest;  // what no ring reached: far away (nothing seen)
    }
    // 2. Sobel gradients of depth, and the near-side edge pixels.
    grad_u_.assign(d.size(), 0.0);
    grad_v_.assign(d.size(), 0.0);
    for (int v = 1; v + 1 < h; ++v) {
      for (int u = 1; u + 1 < w; ++u) {
        const auto z = [&](int a, int b) { return im_.At(u + a, v + b); };
        grad_u_[Index(u, v)] =
            (z(1, -1) + 2 * z(1, 0) + z(1, 1) - z(-1, -1) - 2 * z(-1, 0) - z(-1, 1)) / 8.0;
        grad_v_[Index(u, v)] =
            (z(-1, 1) + 2 * z(0, 1) + z(1, 1) - z(-1, -1) - 2 * z(0, -1) - z(1, -1)) / 8.0;
        const double here = z(0, 0);
        if (z(1, 0) > here + edge_jump || z(-1, 0) > here + edge_jump ||
            z(0, 1) > here + edge_jump || z(0, -1) > here + edge_jump) {
          edges_.push_back(static_cast<int>(Index(u, v)));
        }
      }
    }
  }

  const DepthImage& image() const { return im_; }
  const std::vector<int>& edges() const { return edges_; }
  size_t Index(int u, int v) const {
    return static_cast<size_t>(v) * static_cast<size_t>(im_.width()) + static_cast<size_t>(u);
  }
  Eigen::Vector3d PointW(int i) const {
    const int u = i % im_.width(), v = i / im_.width();
    return im_.PointW(u, v, im_.depth[static_cast<size_t>(i)]);
  }
  // World-horizontal outward normal at pixel i (towards increasing depth); zero if flat.
  Eigen::Vector2d NormalW(int i) const {
    const int u = i % im_.width(), v = i / im_.width();
    const double gu = grad_u_[static_cast<size_t>(i)], gv = grad_v_[static_cast<size_t>(i)];
    const double g = std::hypot(gu, gv);
    if (g < 1e-9) return Eigen::Vector2d::Zero();
    const double z = im_.depth[static_cast<size_t>(i)];
    const Eigen::Vector3d step = im_.PointW(u + gu / g, v + gv / g, z) - im_.PointW(u, v, z);
    const Eigen::Vector2d n = step.head<2>();
    return n.norm() > 1e-12 ? Eigen::Vector2d(n.normalized()) : Eigen::Vector2d::Zero();
  }
  // The strongest gradient's normal within one pixel of the point's pixel.
  Eigen::Vector2d NormalNear(const Eigen::Vector3d& p_W) const {
    double u = 0, v = 0, z = 0;
    if (!im_.Project(p_W, &u, &v, &z)) return Eigen::Vector2d::Zero();
    const int iu = static_cast<int>(std::lround(u)), iv = static_cast<int>(std::lround(v));
    double best = 0.0;
    int at = -1;
    for (int b = iv - 1; b <= iv + 1; ++b) {
      for (int a = iu - 1; a <= iu + 1; ++a) {
        if (!im_.Inside(a, b)) continue;
        const size_t k = Index(a, b);
        const double g = std::hypot(grad_u_[k], grad_v_[k]);
        if (g > best) {
          best = g;
          at = static_cast<int>(k);
        }
      }
    }
    return at >= 0 ? NormalW(at) : Eigen::Vector2d::Zero();
  }
  // True if the world point lies in front of the observed surface (free space) or
  // outside the image.
  bool Free(const Eigen::Vector3d& p_W) const {
    double u = 0, v = 0, z = 0;
    if (!im_.Project(p_W, &u, &v, &z)) return true;
    const int iu = static_cast<int>(std::lround(u)), iv = static_cast<int>(std::lround(v));
    if (!im_.Inside(iu, iv)) return true;
    return z <= im_.At(iu, iv) + kFreeTolerance;
  }

 private:
  DepthImage im_;
  std::vector<double> grad_u_, grad_v_;
  std::vector<int> edges_;
};

struct Pose {
  Eigen::Vector2d center;
  double theta;
  double tip_z;
};

struct Check {
  bool ok = false;
  double opening = 0.0;
};

class Evaluator {
 public:
  Evaluator(const Prepared& prepared, const DenseAntipodalParams& p)
      : prep_(prepared), p_(p), cos_cone_(std::cos(std::atan(p.friction))) {}

  // Opened fingers' and palm's volumes free (the collision check).
  bool FingersFit(const Pose& g, double width) const {
    const Eigen::Vector2d u(std::cos(g.theta), std::sin(g.theta)), n(-u.y(), u.x());
    const double half_open = OpenHalfWidth(width);
    const double s = p_.sample_spacing;
    const int nu = std::max(2, static_cast<int>(std::ceil(p_.finger_length / s)) + 1);
    const int nn = std::max(2, static_cast<int>(std::ceil(p_.finger_thickness / s)) + 1);
    std::vector<double> levels;
    for (double dz = p_.landing_clearance; dz < p_.finger_depth; dz += std::max(s, 0.005))
      levels.push_back(dz);
    levels.push_back(p_.finger_depth);
    for (const int side : {-1, 1}) {
      for (int a = 0; a < nu; ++a) {
        const double along = p_.finger_length * (static_cast<double>(a) / (nu - 1) - 0.5);
        for (int b = 0; b < nn; ++b) {
          const double across = half_open + p_.finger_thickness * static_cast<double>(b) / (nn - 1);
          const Eigen::Vector2d xy = g.center + along * u + side * across * n;
          for (const double dz : levels) {
            if (!prep_.Free(Eigen::Vector3d(xy.x(), xy.y(), g.tip_z + dz))) return false;
          }
        }
      }
    }
    // The palm's underside, finger_depth above the tips.
    const double ps = std::max(s, 0.005);
    const int pu = std::max(2, static_cast<int>(std::ceil(2 * p_.palm_half_extents.x() / ps)) + 1);
    const int pn = std::max(2, static_cast<int>(std::ceil(2 * p_.palm_half_extents.y() / ps)) + 1);
    for (int a = 0; a < pu; ++a) {
      for (int b = 0; b < pn; ++b) {
        const Eigen::Vector2d xy = g.center +
                                   p_.palm_half_extents.x() * (2.0 * a / (pu - 1) - 1.0) * u +
                                   p_.palm_half_extents.y() * (2.0 * b / (pn - 1) - 1.0) * n;
        if (!prep_.Free(Eigen::Vector3d(xy.x(), xy.y(), g.tip_z + p_.finger_depth))) return false;
      }
    }
    return true;
  }

  // Closes both fingers from the opened pose until they meet the observed surface; the
  // contacts must be antipodal (normals inside the cone) and at least min_opening apart.
  Check Close(const Pose& g, double width) const {
    Check c;
    const Eigen::Vector2d u(std::cos(g.theta), std::sin(g.theta)), n(-u.y(), u.x());
    const double half_open = OpenHalfWidth(width);
    const double step = 0.001;
    const double levels[] = {g.tip_z + p_.landing_clearance, g.tip_z + 0.5 * p_.insertion_depth};
    double reached[2] = {-1.0, -1.0};
    for (int k = 0; k < 2; ++k) {
      const double side = k == 0 ? -1.0 : 1.0;
      bool hit = false;
      for (double s = half_open; s >= 0.0 && !hit; s -= step) {
        for (int a = 0; a < 5 && !hit; ++a) {
          const double along = p_.finger_length * (a / 4.0 - 0.5);
          const Eigen::Vector2d xy = g.center + along * u + side * s * n;
          for (const double z : levels) {
            const Eigen::Vector3d q(xy.x(), xy.y(), z);
            if (prep_.Free(q)) continue;
            hit = true;
            reached[k] = s;
            // Finger k pushes along -side * n: the surface normal there must point back
            // at it, inside the friction cone.
            const Eigen::Vector2d normal = prep_.NormalNear(q);
            if (normal.dot(side * n) < cos_cone_) return c;
            break;
          }
        }
      }
      if (!hit) return c;  // this finger closes on nothing
    }
    c.opening = reached[0] + reached[1];
    // The fingers must close on the pair's part, not on something between them and it.
    c.ok = c.opening >= p_.min_opening &&
           std::abs(c.opening - width) <= std::max(kWidthTolerance, 0.15 * width);
    return c;
  }

  Check Evaluate(const Pose& g, double width) const {
    if (!FingersFit(g, width)) return {};
    return Close(g, width);
  }

  double OpenHalfWidth(double width) const {
    return 0.5 * std::min(width + 2.0 * p_.approach_margin, p_.max_opening);
  }

 private:
  const Prepared& prep_;
  const DenseAntipodalParams& p_;
  double cos_cone_;
};

}  // namespace

void ValidateDenseAntipodalParams(const DenseAntipodalParams& p) {
  constexpr CheckWording kPositive{"dense-antipodal: ", ": expected a number > 0"};
  const auto positive = [&](double v, const char* name) { RequirePositive(v, name, kPositive); };
  positive(p.finger_length, "finger_length");
  positive(p.finger_thickness, "finger_thickness");
  positive(p.finger_depth, "finger_depth");
  positive(p.max_opening, "max_opening");
  positive(p.insertion_depth, "insertion_depth");
  positive(p.friction, "friction");
  positive(p.min_opening, "min_opening");
  positive(p.edge_jump, "edge_jump");
  positive(p.sample_spacing, "sample_spacing");
  positive(p.palm_half_extents.x(), "palm_half_extents");
  positive(p.palm_half_extents.y(), "palm_half_extents");
  ThrowUnless(p.max_edge_pixels >= 2 && p.max_candidates >= 1 && p.max_grasps >= 1 &&
                  p.robustness_samples >= 0,
              "dense-antipodal: expected max_edge_pixels >= 2, max_candidates >= 1, "
              "max_grasps >= 1, robustness_samples >= 0");
  ThrowUnless(p.position_sigma >= 0 && p.angle_sigma >= 0 && p.depth_sigma >= 0 &&
                  p.approach_margin >= 0 && p.opening_clearance >= 0 && p.landing_clearance >= 0 &&
                  p.min_overlap >= 0,
              "dense-antipodal: sigmas, margins and clearances must be >= 0");
}

namespace {

/// Edge points (world) and their normals of a seeded subsample of the edge pixels (a partial
/// Fisher-Yates shuffle, then sorted: independent of the shuffle's details).
void SampleEdges(const Prepared& prep, const DenseAntipodalParams& p, std::uint64_t seed,
                 DenseAntipodalStats* st, std::vector<Eigen::Vector3d>* points,
                 std::vector<Eigen::Vector2d>* normals) {
  std::vector<int> edges = prep.edges();
  st->edge_pixels = static_cast<int>(edges.size());
  const size_t keep = std::min(edges.size(), static_cast<size_t>(p.max_edge_pixels));
  for (size_t i = 0; i < keep; ++i) {
    const size_t j = i + static_cast<size_t>(Draw(seed, 1, i) % (edges.size() - i));
    std::swap(edges[i], edges[j]);
  }
  edges.resize(keep);
  std::sort(edges.begin(), edges.end());  // order-independent of the shuffle's details
  points->resize(keep);
  normals->resize(keep);
  for (size_t i = 0; i < keep; ++i) {
    (*points)[i] = prep.PointW(edges[i]);
    (*normals)[i] = prep.NormalW(edges[i]);
  }
}

/// Antipodal pairs (i, j), i < j: the axis from i to j; i's normal points along -axis, j's
/// along +axis, within the friction cone, the width admissible and the midpoint in the
/// region; then a seeded sample of at most max_candidates of them (a grasp and its reverse
/// are the same: pairs are unordered).
std::vector<std::pair<int, int>> CandidatePairs(const std::vector<Eigen::Vector3d>& points,
                                                const std::vector<Eigen::Vector2d>& normals,
                                                const DenseAntipodalParams& p, std::uint64_t seed,
                                                DenseAntipodalStats* st) {
  const size_t keep = points.size();
  const double cos_cone = std::cos(std::atan(p.friction));
  const double max_width = p.max_opening - 2.0 * p.opening_clearance;
  std::vector<std::pair<int, int>> pairs;
  for (size_t i = 0; i < keep; ++i) {
    if (normals[i].isZero()) continue;
    for (size_t j = i + 1; j < keep; ++j) {
      if (normals[j].isZero()) continue;
      ++st->pairs_tested;
      const Eigen::Vector2d d = points[j].head<2>() - points[i].head<2>();
      const double w = d.norm();
      if (w < p.min_opening || w > max_width) continue;
      const Eigen::Vector2d axis = d / w;
      if (-normals[i].dot(axis) < cos_cone || normals[j].dot(axis) < cos_cone) continue;
      const Eigen::Vector2d mid = 0.5 * (points[i].head<2>() + points[j].head<2>());
      if ((mid - p.region_min).minCoeff() < 0.0 || (p.region_max - mid).minCoeff() < 0.0) continue;
      pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
    }
  }
  st->antipodal_pairs = static_cast<long long>(pairs.size());
  const size_t take = std::min(pairs.size(), static_cast<size_t>(p.max_candidates));
  for (size_t i = 0; i < take; ++i) {
    const size_t j = i + static_cast<size_t>(Draw(seed, 2, i) % (pairs.size() - i));
    std::swap(pairs[i], pairs[j]);
  }
  pairs.resize(take);
  st->candidates = static_cast<int>(take);
  return pairs;
}

/// Candidate number c on contacts a and b: the grasp with its robustness (the share of
/// robustness_samples perturbed poses that still hold), or false when the fingers fit at no
/// height or the nominal close fails.
bool EvaluateCandidate(const Evaluator& eval, const DenseAntipodalParams& p, std::uint64_t seed,
                       size_t c, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       DenseGrasp* out) {
  const Eigen::Vector2d d = b.head<2>() - a.head<2>();
  const double width = d.norm();
  const Eigen::Vector2d n = d / width;
  Pose pose{0.5 * (a.head<2>() + b.head<2>()), std::atan2(-n.x(), n.y()), 0.0};
  const double grip = std::min(a.z(), b.z());
  // Fingertips insertion_depth below the lower contact, raised until the fingers fit.
  Check nominal;
  for (double tip = grip - p.insertion_depth; tip <= grip - p.min_overlap + 1e-12;
       tip += kRaiseStep) {
    pose.tip_z = tip;
    if (eval.FingersFit(pose, width)) {
      nominal = eval.Close(pose, width);
      break;
    }
  }
  if (!nominal.ok) return false;
  int passed = 0;
  for (int k = 0; k < p.robustness_samples; ++k) {
    const std::uint64_t base =
        (static_cast<std::uint64_t>(c) << 20) + static_cast<std::uint64_t>(k) * 8;
    Pose q = pose;
    q.center.x() += p.position_sigma * Normal(Draw(seed, 3, base), Draw(seed, 3, base + 1));
    q.center.y() += p.position_sigma * Normal(Draw(seed, 3, base + 2), Draw(seed, 3, base + 3));
    q.theta += p.angle_sigma * Normal(Draw(seed, 3, base + 4), Draw(seed, 3, base + 5));
    q.tip_z += p.depth_sigma * Normal(Draw(seed, 3, base + 6), Draw(seed, 3, base + 7));
    passed += eval.Evaluate(q, width).ok ? 1 : 0;
  }
  DenseGrasp& g = *out;
  g.center_W = Eigen::Vector3d(pose.center.x(), pose.center.y(), pose.tip_z);
  g.theta = pose.theta;
  g.opening = nominal.opening;
  g.top_z = std::max(a.z(), b.z());
  g.contact1_W = a;
  g.contact2_W = b;
  g.robustness =
      p.robustness_samples > 0 ? static_cast<double>(passed) / p.robustness_samples : 1.0;
  return true;
}

/// Best first: robustness, then height (the top of the pile), then position (a total order,
/// so the ranking does not depend on the sort's stability); near-duplicates of a better
/// grasp dropped; at most max_grasps.
std::vector<DenseGrasp> RankDistinct(std::vector<DenseGrasp> found, int max_grasps) {
  std::sort(found.begin(), found.end(), [](const DenseGrasp& x, const DenseGrasp& y) {
    if (x.robustness != y.robustness) return x.robustness > y.robustness;
    if (x.top_z != y.top_z) return x.top_z > y.top_z;
    if (x.center_W.x() != y.center_W.x()) return x.center_W.x() < y.center_W.x();
    return x.center_W.y() < y.center_W.y();
  });
  std::vector<DenseGrasp> ranked;
  for (const DenseGrasp& g : found) {
    bool duplicate = false;
    for (const DenseGrasp& r : ranked) {
      double dtheta = std::fmod(std::abs(g.theta - r.theta), kPi);
      dtheta = std::min(dtheta, kPi - dtheta);
      if ((g.center_W - r.center_W).head<2>().norm() < kDuplicateDistance &&
          dtheta < kDuplicateAngle) {
        duplicate = true;
        break;
      }
    }
    if (!duplicate) ranked.push_back(g);
    if (static_cast<int>(ranked.size()) >= max_grasps) break;
  }
  return ranked;
}

}  // namespace

std::vector<DenseGrasp> PlanDenseAntipodal(const DepthImage& image, const DenseAntipodalParams& p,
                                           std::uint64_t seed, DenseAntipodalStats* stats) {
  ValidateDenseAntipodalParams(p);
  const auto start = std::chrono::steady_clock::now();
  DenseAntipodalStats st;
  if (image.width() < 3 || image.height() < 3) {
    if (stats != nullptr) *stats = st;
    return {};
  }
  const Prepared prep(image, p.edge_jump);
  const Evaluator eval(prep, p);
  // Edge points, antipodal candidate pairs, each evaluated, the survivors ranked.
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector2d> normals;
  SampleEdges(prep, p, seed, &st, &points, &normals);
  const std::vector<std::pair<int, int>> pairs = CandidatePairs(points, normals, p, seed, &st);
  std::vector<DenseGrasp> out;
  for (size_t c = 0; c < pairs.size(); ++c) {
    DenseGrasp g;
    if (!EvaluateCandidate(eval, p, seed, c, points[static_cast<size_t>(pairs[c].first)],
                           points[static_cast<size_t>(pairs[c].second)], &g)) {
      continue;
    }
    ++st.collision_free;
    out.push_back(g);
  }
  std::vector<DenseGrasp> ranked = RankDistinct(std::move(out), p.max_grasps);
  st.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (stats != nullptr) *stats = st;
  return ranked;
}

}  // namespace binpick::core
