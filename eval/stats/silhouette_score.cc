#include "eval/stats/silhouette_score.h"

// Boost.Geometry (header-only) includes a deprecated Boost header; silence its notice.
#define BOOST_ALLOW_DEPRECATED_HEADERS
#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "core/errors.h"
#include "core/geometry/polyline_approximation.h"

namespace binpick::eval {
namespace {

namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgPolygon = bg::model::polygon<BgPoint>;  // clockwise outer, closed
using BgRegion = bg::model::multi_polygon<BgPolygon>;

// The region bounded by the rings, even-odd: the symmetric difference of their interiors.
BgRegion RegionOf(const std::vector<std::vector<core::Vec2>>& rings) {
  BgRegion region;
  for (const auto& ring : rings) {
    if (ring.size() < 3) continue;
    BgPolygon poly;
    for (const core::Vec2& p : ring) bg::append(poly.outer(), BgPoint(p.x(), p.y()));
    bg::append(poly.outer(), BgPoint(ring.front().x(), ring.front().y()));
    bg::correct(poly);
    if (!bg::is_valid(poly) || bg::area(poly) <= 0.0) continue;  // self-crossing or flat
    BgRegion next;
    bg::sym_difference(region, poly, next);
    region = std::move(next);
  }
  return region;
}

// Points every `step` along the polylines (their vertices included).
std::vector<core::Vec2> Sample(const core::Silhouette& s, double step) {
  std::vector<core::Vec2> out;
  for (const core::Contour& c : s.contours) {
    const size_t n = c.points.size();
    if (n == 1) out.push_back(c.points[0]);
    const size_t edges = c.closed ? n : (n > 0 ? n - 1 : 0);
    for (size_t i = 0; i < edges; ++i) {
      const core::Vec2& a = c.points[i];
      const core::Vec2& b = c.points[(i + 1) % n];
      const int k = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
      for (int j = 0; j < k; ++j) out.push_back(a + (static_cast<double>(j) / k) * (b - a));
    }
    if (!c.closed && n > 1) out.push_back(c.points.back());
  }
  return out;
}

double DistanceToPolylines(const core::Vec2& p, const core::Silhouette& s) {
  double best = std::numeric_limits<double>::infinity();
  for (const core::Contour& c : s.contours) {
    const size_t n = c.points.size();
    if (n == 1) best = std::min(best, (p - c.points[0]).norm());
    const size_t edges = c.closed ? n : (n > 0 ? n - 1 : 0);
    for (size_t i = 0; i < edges; ++i) {
      best = std::min(best, core::DistanceToSegment(p, c.points[i], c.points[(i + 1) % n]));
    }
  }
  return best;
}

std::vector<std::vector<core::Vec2>> ClosedRings(const core::Silhouette& s) {
  std::vector<std::vector<core::Vec2>> rings;
  for (const core::Contour& c : s.contours) {
    if (c.closed) rings.push_back(c.points);
  }
  return rings;
}

}  // namespace

bool HasScorableArea(const core::Silhouette& truth) {
  return bg::area(RegionOf(ClosedRings(truth))) > 0.0;
}

SilhouetteScore ScoreSilhouette(const core::Silhouette& found, const core::Silhouette& truth,
                                const SilhouetteScoreOptions& options) {
  core::ThrowUnless(options.sample_step > 0.0 && std::isfinite(options.sample_step) &&
                        options.coverage_tolerance >= 0.0,
                    "silhouette score: sample_step must be > 0 and coverage_tolerance >= 0");
  std::vector<std::vector<core::Vec2>> found_rings;
  for (const core::Contour& c : found.contours) found_rings.push_back(c.points);  // chords
  const BgRegion t = RegionOf(ClosedRings(truth));
  SilhouetteScore score;
  score.true_area = bg::area(t);
  core::ThrowUnless(score.true_area > 0.0,
                    "silhouette score: the true outline has no closed contour with area");
  const BgRegion f = RegionOf(found_rings);
  score.area = bg::area(f);
  BgRegion inter, uni;
  bg::intersection(f, t, inter);
  bg::union_(f, t, uni);
  const double uni_area = bg::area(uni);
  score.iou = uni_area > 0.0 ? bg::area(inter) / uni_area : 0.0;

  // Hausdorff and coverage from samples of both outlines.
  const std::vector<core::Vec2> true_samples = Sample(truth, options.sample_step);
  const std::vector<core::Vec2> found_samples = Sample(found, options.sample_step);
  if (found_samples.empty()) {
    score.hausdorff = std::numeric_limits<double>::infinity();
    score.coverage = 0.0;
    return score;
  }
  double h = 0.0;
  size_t covered = 0;
  for (const core::Vec2& p : true_samples) {
    const double d = DistanceToPolylines(p, found);
    h = std::max(h, d);
    covered += d <= options.coverage_tolerance ? 1 : 0;
  }
  for (const core::Vec2& p : found_samples) h = std::max(h, DistanceToPolylines(p, truth));
  score.hausdorff = h;
  score.coverage = true_samples.empty()
                       ? 0.0
                       : static_cast<double>(covered) / static_cast<double>(true_samples.size());
  return score;
}

}  // namespace binpick::eval
