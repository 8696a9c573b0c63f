// Scoring an extracted silhouette against the true outline of the part (issue 3):
// IoU of the regions, Hausdorff distance and coverage of the outline.
// Lengths in metres; y up; regions by the even-odd rule of their closed contours.
#pragma once

#include "core/geometry/silhouette.h"

namespace binpick::eval {

struct SilhouetteScoreOptions {
  /// A point of the true outline counts as covered when it lies within this distance of
  /// the extracted polylines, m.
  double coverage_tolerance = 0.005;
  /// Spacing of the samples along both outlines for Hausdorff and coverage, m.
  double sample_step = 0.001;
};

struct SilhouetteScore {
  /// Area of intersection over area of union of the extracted region and the true one.
  /// The extracted region is bounded by its closed contours; open chains are closed by
  /// the chord joining their ends first (an open silhouette scores what it encloses).
  /// 0 when the extracted silhouette is empty.
  double iou = 0.0;
  /// Symmetric Hausdorff distance between the extracted polylines (as drawn: open chains
  /// stay open) and the true outline, m; +inf when the silhouette is empty.
  double hausdorff = 0.0;
  /// Fraction of the true outline's length within coverage_tolerance of the extracted
  /// polylines, in [0, 1].
  double coverage = 0.0;
  /// Area of the extracted and true regions, m^2.
  double area = 0.0;
  double true_area = 0.0;
};

/// Whether `truth` bounds a region with area: its closed contours that are valid rings
/// (no self-crossing or spike), even-odd. ScoreSilhouette needs it.
bool HasScorableArea(const core::Silhouette& truth);

/// Scores `found` against `truth` (closed contours; outer ones and holes, any
/// orientation). Throws InputError when `truth` has no closed contour with area.
SilhouetteScore ScoreSilhouette(const core::Silhouette& found, const core::Silhouette& truth,
                                const SilhouetteScoreOptions& options = {});

}  // namespace binpick::eval
