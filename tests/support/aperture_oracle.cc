// Over 500 lines: one oracle class, kept apart from core/planner/ on purpose (it shares no code).
#include "tests/support/aperture_oracle.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <sstream>

namespace binpick::core::oracle {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Radii of the neighbourhood probed by CheckLocalMinimum: rotation (rad) about the grasp
// centre, and lateral shift in multiples of the finger length.
constexpr double kProbeRadii[] = {1e-7, 1e-6, 1e-5, 1e-4, 1e-3};
constexpr double kMinimumRadius = 1e-6;  // a local minimum holds at least this far
// Directions per radius; each radius turns the set by a golden-ratio fraction of the
// spacing, so the 5 radii probe 160 distinct directions (a kink can leave a narrow wedge
// of descent between two directions: w is piecewise smooth).
constexpr int kProbeDirections = 32;

// Clips a segment whose ends lie at strip coordinates sa and sb (along the jaw, from its
// centre) to the jaw strip |s| <= half: [*lo, *hi] is the parameter range of the piece
// inside (0 = end a, 1 = end b). False when the segment misses the strip; a segment
// across the strip direction (sa == sb) is kept whole or dropped whole.
bool ClipSegmentToStrip(double sa, double sb, double half, double* lo, double* hi) {
  *lo = 0.0;
  *hi = 1.0;
  if (sa == sb) return std::abs(sa) <= half;
  const double lm = (-half - sa) / (sb - sa), lp = (half - sa) / (sb - sa);
  *lo = std::max(0.0, std::min(lm, lp));
  *hi = std::min(1.0, std::max(lm, lp));
  return *lo <= *hi;
}

}  // namespace

std::string LocalMinimumCheck::Describe() const {
  std::ostringstream out;
  out.precision(12);
  if (!candidate_found) return "no oracle candidate with these contact heights at the pose";
  out << (is_local_minimum ? "local minimum" : "NOT a local minimum") << ": w=" << w
      << " basin=" << basin_radius << " tested=" << neighbours_tested
      << " missing=" << neighbours_missing;
  if (neighbours_tested > 0) {
    out << " lowest neighbour theta=" << worst_theta << " delta=" << worst_delta << " w=" << worst_w
        << " (w-w0=" << worst_w - w << ")";
  }
  return out.str();
}

ApertureOracle::ApertureOracle(const Silhouette& silhouette, const Grasper& grasper,
                               OracleTolerances tolerances)
    : grasper_(grasper), tolerances_(tolerances) {
  // Bounding-box centre: every height is computed relative to it (less cancellation).
  Vec2 lo(kInf, kInf), hi(-kInf, -kInf);
  for (const Contour& contour : silhouette.contours) {
    for (const Vec2& p : contour.points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  if (lo.x() <= hi.x()) centre_ = 0.5 * (lo + hi);
  // Vertices, boundary segments and the closed loops for point-in-polygon.
  for (const Contour& contour : silhouette.contours) {
    const int first = static_cast<int>(points_.size());
    const int count = static_cast<int>(contour.points.size());
    for (const Vec2& p : contour.points) {
      points_.push_back(p - centre_);
      radius_ = std::max(radius_, (p - centre_).norm());
    }
    if (count < 2) continue;
    for (int k = 0; k + 1 < count; ++k) segments_.push_back({first + k, first + k + 1});
    if (contour.closed && count >= 3) {
      segments_.push_back({first + count - 1, first});
      std::vector<int> loop(static_cast<size_t>(count));
      for (int k = 0; k < count; ++k) loop[static_cast<size_t>(k)] = first + k;
      closed_.push_back(std::move(loop));
    }
  }
}

void ApertureOracle::Project(double theta, std::vector<double>* pu, std::vector<double>* pn) const {
  const Vec2 u = Direction(theta), n = LeftNormal(theta);
  pu->resize(points_.size());
  pn->resize(points_.size());
  for (size_t k = 0; k < points_.size(); ++k) {
    (*pu)[k] = points_[k].dot(u);
    (*pn)[k] = points_[k].dot(n);
  }
}

bool ApertureOracle::InsideProjected(const std::vector<double>& pu, const std::vector<double>& pn,
                                     double x, double y) const {
  // Even-odd crossing test in the rotated frame (a rotation keeps inside inside); the
  // half-open rule on y makes a ray through a vertex count once.
  bool inside = false;
  for (const std::vector<int>& loop : closed_) {
    const size_t count = loop.size();
    for (size_t k = 0, prev = count - 1; k < count; prev = k++) {
      const double xa = pu[static_cast<size_t>(loop[prev])];
      const double ya = pn[static_cast<size_t>(loop[prev])];
      const double xb = pu[static_cast<size_t>(loop[k])];
      const double yb = pn[static_cast<size_t>(loop[k])];
      if ((ya > y) != (yb > y)) {
        const double x_cross = xa + (y - ya) * (xb - xa) / (yb - ya);
        if (x < x_cross) inside = !inside;
      }
    }
  }
  return inside;
}

void ApertureOracle::EvaluateProjected(const std::vector<double>& pu, const std::vector<double>& pn,
                                       double e, PoseEvaluation* out) const {
  out->blocked.clear();
  out->free_gaps.clear();
  out->candidates.clear();
  const double half = 0.5 * grasper_.finger_length - tolerances_.jaw_end_clearance;

  // 1. Clip every boundary segment to the strip |s| <= L/2 (s = p.u - delta) and project
  //    the clipped piece onto n.
  std::vector<Interval>& pieces = out->blocked;
  for (const Segment& segment : segments_) {
    const size_t a = static_cast<size_t>(segment.a), b = static_cast<size_t>(segment.b);
    const double sa = pu[a] - e, sb = pu[b] - e;
    double lo = 0.0, hi = 1.0;
    if (!ClipSegmentToStrip(sa, sb, half, &lo, &hi)) continue;
    const double na = pn[a], nb = pn[b];
    const double h_lo = lo == 0.0 ? na : na + lo * (nb - na);
    const double h_hi = hi == 1.0 ? nb : na + hi * (nb - na);
    pieces.push_back({std::min(h_lo, h_hi), std::max(h_lo, h_hi)});
  }
  if (pieces.empty()) return;  // the strip misses the part: no grasp.

  // 2. Merge into closed intervals; a gap between two pieces is blocked too when the jaw
  //    there lies inside the part (its midpoint is inside, as it crosses no boundary).
  std::sort(pieces.begin(), pieces.end(),
            [](const Interval& x, const Interval& y) { return x.lo < y.lo; });
  size_t merged = 0;
  for (size_t k = 1; k < pieces.size(); ++k) {
    Interval& last = pieces[merged];
    const Interval& next = pieces[k];
    if (next.lo <= last.hi) {
      last.hi = std::max(last.hi, next.hi);
    } else if (InsideProjected(pu, pn, e, 0.5 * (last.hi + next.lo))) {
      last.hi = next.hi;
    } else {
      pieces[++merged] = next;
    }
  }
  pieces.resize(merged + 1);

  // 3. Free gaps: below, between and above the blocked intervals.
  out->free_gaps.push_back({-kInf, pieces.front().lo});
  for (size_t k = 0; k + 1 < pieces.size(); ++k) {
    out->free_gaps.push_back({pieces[k].hi, pieces[k + 1].lo});
  }
  out->free_gaps.push_back({pieces.back().hi, kInf});

  // 4. Finger 1 in gap i closes to its top, finger 2 in a higher gap j to its bottom; both
  //    gaps must take a finger (the infinite ones always do).
  const int gaps = static_cast<int>(out->free_gaps.size());
  const auto fits = [&](int g) {
    return g == 0 || g == gaps - 1 ||
           out->free_gaps[static_cast<size_t>(g)].Width() >= grasper_.finger_thickness;
  };
  for (int i = 0; i + 1 < gaps; ++i) {
    if (!fits(i)) continue;
    for (int j = i + 1; j < gaps; ++j) {
      if (!fits(j)) continue;
      Candidate c;
      c.t1 = out->free_gaps[static_cast<size_t>(i)].hi;
      c.t2 = out->free_gaps[static_cast<size_t>(j)].lo;
      c.w = c.t2 - c.t1;
      c.gap1 = i;
      c.gap2 = j;
      c.within_opening = c.w <= grasper_.max_opening;
      out->candidates.push_back(c);
    }
  }
}

PoseEvaluation ApertureOracle::Evaluate(double theta, double delta) const {
  std::vector<double> pu, pn;
  Project(theta, &pu, &pn);
  PoseEvaluation out;
  EvaluateProjected(pu, pn, delta - centre_.dot(Direction(theta)), &out);
  // Back to world heights.
  const double offset = centre_.dot(LeftNormal(theta));
  for (Interval& x : out.blocked) x = {x.lo + offset, x.hi + offset};
  for (Interval& x : out.free_gaps) x = {x.lo + offset, x.hi + offset};
  for (Candidate& c : out.candidates) {
    c.t1 += offset;
    c.t2 += offset;
  }
  return out;
}

std::vector<Candidate> ApertureOracle::AdmissibleCandidates(double theta, double delta) const {
  std::vector<Candidate> all = Evaluate(theta, delta).candidates;
  std::vector<Candidate> admissible;
  for (const Candidate& c : all) {
    if (c.within_opening) admissible.push_back(c);
  }
  return admissible;
}

int ApertureOracle::Match(const std::vector<Candidate>& candidates, double t1, double t2,
                          double tolerance) {
  int best = -1;
  double best_distance = kInf;
  for (size_t k = 0; k < candidates.size(); ++k) {
    const double distance =
        std::max(std::abs(candidates[k].t1 - t1), std::abs(candidates[k].t2 - t2));
    if (distance <= tolerance && distance < best_distance) {
      best = static_cast<int>(k);
      best_distance = distance;
    }
  }
  return best;
}

LocalMinimumCheck ApertureOracle::CheckLocalMinimum(double theta, double delta, double t1,
                                                    double t2) const {
  LocalMinimumCheck check;
  const PoseEvaluation here = Evaluate(theta, delta);
  const int index = Match(here.candidates, t1, t2, tolerances_.height);
  if (index < 0) return check;
  const Candidate& c = here.candidates[static_cast<size_t>(index)];
  check.candidate_found = true;
  check.w = c.w;
  check.worst_w = kInf;

  // Follow the candidate to poses rotated about the grasp centre and shifted laterally;
  // heights are compared relative to the centre so that a rotation moves them by O(r).
  const Vec2 centre = delta * Direction(theta) + 0.5 * (c.t1 + c.t2) * LeftNormal(theta);
  const double r1 = c.t1 - centre.dot(LeftNormal(theta));
  const double r2 = c.t2 - centre.dot(LeftNormal(theta));
  const double length = grasper_.finger_length;
  bool minimum = true;
  check.min_rise = kInf;
  int ring = 0;
  for (const double radius : kProbeRadii) {
    bool holds = true;
    const double turn = 0.6180339887498949 * ring++;
    // Heights of vertices move by <= (L + w) r; clip points on steep edges faster: the
    // nearest candidate wins, capped below half a finger (distinct gaps are >= one apart).
    const double tolerance =
        std::min(0.45 * grasper_.finger_thickness,
                 std::max(10.0 * tolerances_.height, 1000.0 * radius * (length + c.w)));
    for (int k = 0; k < kProbeDirections; ++k) {
      const double phi = 2.0 * M_PI * (k + turn) / kProbeDirections;
      const double theta_n = theta + radius * std::cos(phi);
      const double delta_n = centre.dot(Direction(theta_n)) + radius * length * std::sin(phi);
      PoseEvaluation there = Evaluate(theta_n, delta_n);
      const double ref = centre.dot(LeftNormal(theta_n));
      const int m = Match(there.candidates, ref + r1, ref + r2, tolerance);
      if (m < 0) {
        ++check.neighbours_missing;
        if (radius <= kMinimumRadius) ++check.missing_near;
        continue;
      }
      ++check.neighbours_tested;
      const double w = there.candidates[static_cast<size_t>(m)].w;
      if (w < check.worst_w) {
        check.worst_w = w;
        check.worst_theta = theta_n;
        check.worst_delta = delta_n;
        check.worst_t1 = there.candidates[static_cast<size_t>(m)].t1;
        check.worst_t2 = there.candidates[static_cast<size_t>(m)].t2;
      }
      if (w < c.w - tolerances_.rise) holds = false;
      if (radius == kMinimumRadius) check.min_rise = std::min(check.min_rise, w - c.w);
    }
    if (!holds) {
      if (radius <= kMinimumRadius) minimum = false;
      break;  // the lowest neighbour reported is the first one outside the basin
    }
    check.basin_radius = radius;
  }
  check.is_local_minimum = minimum && check.neighbours_tested > 0;
  if (!check.is_local_minimum) check.basin_radius = 0.0;
  return check;
}

GridResult ApertureOracle::GridMinima(const GridSettings& settings) const {
  GridResult result;
  const int nt = settings.theta_steps, ne = settings.delta_steps;
  assert(nt >= 3 && ne >= 3);
  const double extent = radius_ + 0.5 * grasper_.finger_length;
  result.theta_step = M_PI / nt;
  result.delta_step = 2.0 * extent / ne;
  result.radius = radius_;
  const auto e_of = [&](int j) { return -extent + (j + 0.5) * result.delta_step; };

  // 1. Candidates at every grid point, heights relative to the centre.
  std::vector<Candidate> all;
  std::vector<size_t> offset;
  offset.reserve(static_cast<size_t>(nt * ne) + 1);
  std::vector<double> pu, pn;
  PoseEvaluation scratch;
  for (int i = 0; i < nt; ++i) {
    Project(i * result.theta_step, &pu, &pn);
    for (int j = 0; j < ne; ++j) {
      offset.push_back(all.size());
      EvaluateProjected(pu, pn, e_of(j), &scratch);
      all.insert(all.end(), scratch.candidates.begin(), scratch.candidates.end());
    }
  }
  offset.push_back(all.size());

  // 2. Compare every admissible candidate with its continuation at the 8 neighbours.
  //    Crossing theta = 0 or pi wraps to the other end with the fingers swapped: e -> -e
  //    (the grid is symmetric) and (t1, t2) -> (-t2, -t1).
  const double tolerance = std::min(0.45 * grasper_.finger_thickness,
                                    2.0 * radius_ * result.theta_step + 4.0 * result.delta_step);
  std::vector<Candidate> neighbour;
  for (int i = 0; i < nt; ++i) {
    for (int j = 0; j < ne; ++j) {
      const size_t cell = static_cast<size_t>(i * ne + j);
      for (size_t k = offset[cell]; k < offset[cell + 1]; ++k) {
        const Candidate& c = all[k];
        if (!c.within_opening) continue;
        bool lower_or_equal = false, missing = false;
        for (int di = -1; di <= 1 && !lower_or_equal; ++di) {
          for (int dj = -1; dj <= 1 && !lower_or_equal; ++dj) {
            if (di == 0 && dj == 0) continue;
            int ni = i + di, nj = j + dj;
            if (nj < 0 || nj >= ne) {
              missing = true;  // beyond the extent the strip misses the part
              continue;
            }
            bool swap = false;
            if (ni < 0 || ni >= nt) {
              ni = (ni + nt) % nt;
              nj = ne - 1 - nj;
              swap = true;
            }
            const size_t ncell = static_cast<size_t>(ni * ne + nj);
            neighbour.assign(all.begin() + static_cast<std::ptrdiff_t>(offset[ncell]),
                             all.begin() + static_cast<std::ptrdiff_t>(offset[ncell + 1]));
            if (swap) {
              for (Candidate& x : neighbour) {
                const double t1 = x.t1;
                x.t1 = -x.t2;
                x.t2 = -t1;
              }
            }
            const int m = Match(neighbour, c.t1, c.t2, tolerance);
            if (m < 0) {
              missing = true;
            } else if (neighbour[static_cast<size_t>(m)].w <= c.w + tolerances_.strict) {
              lower_or_equal = true;
            }
          }
        }
        if (lower_or_equal) continue;
        if (missing) {
          ++result.boundary_minima;
          continue;
        }
        GridMinimum minimum;
        minimum.theta = i * result.theta_step;
        const Vec2 u = Direction(minimum.theta), n = LeftNormal(minimum.theta);
        minimum.delta = centre_.dot(u) + e_of(j);
        minimum.t1 = c.t1 + centre_.dot(n);
        minimum.t2 = c.t2 + centre_.dot(n);
        minimum.w = c.w;
        minimum.center = minimum.delta * u + 0.5 * (minimum.t1 + minimum.t2) * n;
        result.strict_minima.push_back(minimum);
      }
    }
  }

  if (!settings.confirm) return result;
  // 3. Confirm each by descending to the continuous minimum nearby.
  std::vector<GridMinimum> confirmed;
  for (const GridMinimum& m : result.strict_minima) {
    // A compass search can stall on a kink that no probe direction descends; the finer
    // 16-direction check then names a lower pose to restart from.
    GridMinimum r = Refine(m, result.theta_step, result.delta_step);
    LocalMinimumCheck check = CheckLocalMinimum(r.theta, r.delta, r.t1, r.t2);
    for (int restart = 0; restart < 6 && check.candidate_found && !check.is_local_minimum &&
                          check.worst_w < r.w && r.w > tolerances_.aperture;
         ++restart) {
      GridMinimum lower;
      lower.theta = check.worst_theta;
      lower.delta = check.worst_delta;
      lower.t1 = check.worst_t1;
      lower.t2 = check.worst_t2;
      lower.w = check.worst_w;
      lower.center = lower.delta * Direction(lower.theta) +
                     0.5 * (lower.t1 + lower.t2) * LeftNormal(lower.theta);
      r = Refine(lower, 1e-3 * result.theta_step, 1e-3 * result.delta_step);
      check = CheckLocalMinimum(r.theta, r.delta, r.t1, r.t2);
    }
    if (r.w <= tolerances_.aperture || !check.candidate_found) {
      ++result.unconfirmed;
    } else if (!check.is_local_minimum) {
      if (check.missing_near > 0) {
        ++result.unconfirmed;  // descending off the edge of the domain
      } else {
        result.unresolved.push_back(r);
      }
    } else if (check.missing_near > 0) {
      ++result.boundary_minima;
    } else if (check.min_rise <= tolerances_.strict_rise) {
      ++result.flat;
    } else {
      // Two grid points may descend to the same minimum: keep it once.
      const bool seen =
          std::any_of(result.refined.begin(), result.refined.end(), [&](const GridMinimum& x) {
            const double turn = std::remainder(x.theta - r.theta, M_PI);
            return std::abs(turn) <= 1e-6 && (x.center - r.center).norm() <= 1e-6 &&
                   std::abs(x.w - r.w) <= 1e-8;
          });
      if (!seen) {
        confirmed.push_back(m);
        result.refined.push_back(r);
      }
    }
  }
  result.strict_minima = std::move(confirmed);
  return result;
}

GridMinimum ApertureOracle::Refine(const GridMinimum& start, double theta_step,
                                   double delta_step) const {
  GridMinimum best = start;
  double step_theta = theta_step, step_delta = delta_step;
  for (int iteration = 0; iteration < 1000 && step_theta > 1e-11; ++iteration) {
    const Vec2 centre = best.center;
    const double r1 = best.t1 - centre.dot(LeftNormal(best.theta));
    const double r2 = best.t2 - centre.dot(LeftNormal(best.theta));
    const double tolerance = std::min(0.45 * grasper_.finger_thickness,
                                      4.0 * (radius_ * step_theta + step_delta) + 1e-9);
    GridMinimum next = best;
    for (int k = 0; k < 16; ++k) {
      const double phi = 2.0 * M_PI * k / 16;
      const double theta = best.theta + step_theta * std::cos(phi);
      const double delta = centre.dot(Direction(theta)) + step_delta * std::sin(phi);
      const PoseEvaluation there = Evaluate(theta, delta);
      const double ref = centre.dot(LeftNormal(theta));
      const int m = Match(there.candidates, ref + r1, ref + r2, tolerance);
      if (m < 0) continue;
      const Candidate& c = there.candidates[static_cast<size_t>(m)];
      if (c.w < next.w) {
        next.theta = theta;
        next.delta = delta;
        next.t1 = c.t1;
        next.t2 = c.t2;
        next.w = c.w;
        next.center = delta * Direction(theta) + 0.5 * (c.t1 + c.t2) * LeftNormal(theta);
      }
    }
    if (next.w < best.w) {
      best = next;
    } else {
      step_theta *= 0.5;
      step_delta *= 0.5;
    }
  }
  return best;
}

std::vector<ApertureOracle::Touch> ApertureOracle::Touches(double theta, double delta,
                                                           double height, double tolerance,
                                                           bool* flush) const {
  const Vec2 u = Direction(theta), n = LeftNormal(theta);
  const double e = delta - centre_.dot(u);
  const double h = height - centre_.dot(n);
  const double half = 0.5 * grasper_.finger_length - tolerances_.jaw_end_clearance;
  std::vector<Touch> touches;
  *flush = false;
  for (size_t k = 0; k < segments_.size(); ++k) {
    const Vec2& pa = points_[static_cast<size_t>(segments_[k].a)];
    const Vec2& pb = points_[static_cast<size_t>(segments_[k].b)];
    const double sa = pa.dot(u) - e, sb = pb.dot(u) - e;
    double lo = 0.0, hi = 1.0;
    if (!ClipSegmentToStrip(sa, sb, half, &lo, &hi)) continue;
    const double na = pa.dot(n), nb = pb.dot(n);
    const double h_lo = na + lo * (nb - na), h_hi = na + hi * (nb - na);
    const double s_lo = sa + lo * (sb - sa), s_hi = sa + hi * (sb - sa);
    const bool near_lo = std::abs(h_lo - h) <= tolerance, near_hi = std::abs(h_hi - h) <= tolerance;
    if (near_lo && near_hi && std::abs(s_hi - s_lo) > 1e-6) *flush = true;
    if (near_lo) touches.push_back({s_lo, lo > 0.0, static_cast<int>(k)});
    if (near_hi) touches.push_back({s_hi, hi < 1.0, static_cast<int>(k)});
  }
  return touches;
}

std::vector<ApertureOracle::FlushPiece> ApertureOracle::FlushPieces(double theta, double delta,
                                                                    double height,
                                                                    double tolerance) const {
  const Vec2 u = Direction(theta), n = LeftNormal(theta);
  const double e = delta - centre_.dot(u);
  const double h = height - centre_.dot(n);
  const double half = 0.5 * grasper_.finger_length - tolerances_.jaw_end_clearance;
  std::vector<FlushPiece> pieces;
  for (const Segment& segment : segments_) {
    const Vec2& pa = points_[static_cast<size_t>(segment.a)];
    const Vec2& pb = points_[static_cast<size_t>(segment.b)];
    const double sa = pa.dot(u) - e, sb = pb.dot(u) - e;
    double lo = 0.0, hi = 1.0;
    if (!ClipSegmentToStrip(sa, sb, half, &lo, &hi)) continue;
    const double na = pa.dot(n), nb = pb.dot(n);
    if (std::abs(na + lo * (nb - na) - h) > tolerance ||
        std::abs(na + hi * (nb - na) - h) > tolerance) {
      continue;
    }
    const double length = (pb - pa).norm();
    if ((hi - lo) * length > 0.0) pieces.push_back({length, (hi - lo) * length});
  }
  return pieces;
}

ContactKind ApertureOracle::ClassifyContact(double theta, double delta, int finger, double height,
                                            double tolerance) const {
  (void)finger;  // both fingers touch at their contact height; kept for the call sites
  bool flush = false;
  const std::vector<Touch> touches = Touches(theta, delta, height, tolerance, &flush);
  if (flush) return ContactKind::kFlush;
  std::vector<Touch> distinct;
  for (const Touch& t : touches) {
    bool seen = false;
    for (Touch& d : distinct) {
      if (std::abs(d.s - t.s) <= 1e-7) {
        seen = true;
        d.clip = d.clip && t.clip;  // a vertex on the strip edge counts as a vertex
      }
    }
    if (!seen) distinct.push_back(t);
  }
  if (distinct.size() == 1) return distinct[0].clip ? ContactKind::kEnd : ContactKind::kVertex;
  if (distinct.size() == 2) {
    const int ends = (distinct[0].clip ? 1 : 0) + (distinct[1].clip ? 1 : 0);
    if (ends == 2 && distinct[0].s * distinct[1].s < 0.0) return ContactKind::kBridge;
    if (ends == 1) return ContactKind::kVertexAndEnd;
    if (ends == 0) return ContactKind::kTwoVertices;
  }
  return ContactKind::kOther;
}

std::string ApertureOracle::DescribeContact(double theta, double delta, double height,
                                            double tolerance) const {
  bool flush = false;
  const std::vector<Touch> touches = Touches(theta, delta, height, tolerance, &flush);
  std::ostringstream out;
  out.precision(6);
  out << (flush ? "flush;" : "");
  for (const Touch& t : touches) {
    const Segment& seg = segments_[static_cast<size_t>(t.segment)];
    out << " " << (t.clip ? "end" : "vertex") << "@s=" << t.s << "(edge " << seg.a << "-" << seg.b
        << ")";
  }
  return out.str();
}

const char* ContactKindName(ContactKind kind) {
  switch (kind) {
    case ContactKind::kFlush:
      return "S";
    case ContactKind::kVertex:
      return "V";
    case ContactKind::kBridge:
      return "C";
    case ContactKind::kEnd:
      return "end";
    case ContactKind::kVertexAndEnd:
      return "V+end";
    case ContactKind::kTwoVertices:
      return "2V";
    case ContactKind::kOther:
      return "other";
  }
  return "?";
}

}  // namespace binpick::core::oracle
