// Small SVG plots for the HTML report (eval/report.h): bar charts with intervals,
// stacked bars, histograms and line plots with error bars. Each function returns one
// self-contained <svg> element (pixel coordinates, y down, inline styles, text escaped),
// deterministic for the same input (numbers printed with "%.4g"). Empty inputs give a
// small plot saying "no data", never an error.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace binpick::eval {

/// One bar; `interval` (lo, hi) is drawn as an error bar.
struct PlotBar {
  std::string label;
  double value = 0.0;
  std::optional<std::pair<double, double>> interval;
  std::string colour = "#4c72b0";
};

/// Vertical bars from 0; the y axis runs from 0 to y_max (or to the largest value or
/// interval end when y_max <= 0).
std::string BarChartSvg(const std::string& title, const std::vector<PlotBar>& bars,
                        const std::string& y_label, double y_max = 0.0);

/// One stacked bar per row: the segments' counts (in `segment_names` order) as shares of
/// the row's total, horizontally, with a legend of the segments that occur.
struct StackedRow {
  std::string label;
  std::vector<std::int64_t> counts;  ///< one per segment name.
};
std::string StackedBarSvg(const std::string& title, const std::vector<std::string>& segment_names,
                          const std::vector<std::string>& segment_colours,
                          const std::vector<StackedRow>& rows);

/// Equal-width bins over [lo, hi] of the values: `bins` bins (>= 1); every value in
/// exactly one bin (hi in the last). NaN values are ignored. lo == hi gives one bin of
/// width 1 around the value.
struct Histogram {
  std::vector<double> edges;         ///< bins + 1 increasing edges.
  std::vector<std::int64_t> counts;  ///< bins.
};
Histogram MakeHistogram(const std::vector<double>& values, int bins);

/// A histogram as bars over its edges, counts on the y axis.
std::string HistogramSvg(const std::string& title, const Histogram& histogram,
                         const std::string& x_label, const std::string& colour = "#4c72b0");

/// y against x with vertical error bars [lo, hi], one polyline per series. With
/// `x_labels` non-empty the x axis is categorical: x values are indices into it.
struct PlotPoint {
  double x = 0.0;
  double y = 0.0;
  double lo = 0.0;
  double hi = 0.0;
};
struct PlotSeries {
  std::string name;
  std::string colour;
  std::vector<PlotPoint> points;
};
std::string LinePlotSvg(const std::string& title, const std::vector<PlotSeries>& series,
                        const std::string& x_label, const std::string& y_label,
                        const std::vector<std::string>& x_labels = {}, double y_min = 0.0,
                        double y_max = 1.0);

/// Colour of series / criterion number i (a fixed palette, repeating).
std::string PaletteColour(size_t i);

/// "%.4g" of x ("-" for NaN).
std::string FormatNumber(double x);

}  // namespace binpick::eval
