#include "eval/report/svg_plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "eval/report/svg.h"

namespace binpick::eval {
namespace {

// Plot frame: the drawing area inside the margins.
constexpr double kWidth = 520.0, kHeight = 260.0;
constexpr double kLeft = 56.0, kRight = 16.0, kTop = 28.0, kBottom = 48.0;

// Fixed 2 decimals: pixel coordinates for display, not a round-trip number.
std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", x);
  return buf;
}

std::string Open(double width, double height) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Num(width) + "\" height=\"" +
         Num(height) + "\" viewBox=\"0 0 " + Num(width) + " " + Num(height) +
         "\" font-family=\"sans-serif\" font-size=\"11\">\n";
}

std::string Text(double x, double y, const std::string& text, const std::string& anchor = "start",
                 const std::string& extra = "") {
  return "<text x=\"" + Num(x) + "\" y=\"" + Num(y) + "\" text-anchor=\"" + anchor + "\"" + extra +
         ">" + XmlEscape(text) + "</text>\n";
}

std::string Line(double x1, double y1, double x2, double y2, const std::string& stroke,
                 double width = 1.0) {
  return "<line x1=\"" + Num(x1) + "\" y1=\"" + Num(y1) + "\" x2=\"" + Num(x2) + "\" y2=\"" +
         Num(y2) + "\" stroke=\"" + stroke + "\" stroke-width=\"" + Num(width) + "\"/>\n";
}

std::string Rect(double x, double y, double w, double h, const std::string& fill,
                 const std::string& title = "") {
  std::string s = "<rect x=\"" + Num(x) + "\" y=\"" + Num(y) + "\" width=\"" +
                  Num(std::max(w, 0.0)) + "\" height=\"" + Num(std::max(h, 0.0)) + "\" fill=\"" +
                  fill + "\"";
  if (title.empty()) return s + "/>\n";
  return s + "><title>" + XmlEscape(title) + "</title></rect>\n";
}

// "Nice" tick step for a range.
double TickStep(double range, int target) {
  if (!(range > 0.0)) return 1.0;
  const double raw = range / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * magnitude >= raw) return m * magnitude;
  }
  return 10.0 * magnitude;
}

// Axes with y ticks from y0 to y1; returns the SVG and the y mapping.
struct Frame {
  double y0, y1;
  double Y(double y) const {
    const double t = (y1 > y0) ? (y - y0) / (y1 - y0) : 0.0;
    return kTop + (1.0 - t) * (kHeight - kTop - kBottom);
  }
};

std::string Axes(const std::string& title, const Frame& f, const std::string& y_label,
                 const std::string& x_label) {
  std::string s = Text(kWidth / 2.0, 16.0, title, "middle", " font-weight=\"bold\"");
  const double x0 = kLeft, x1 = kWidth - kRight;
  const double step = TickStep(f.y1 - f.y0, 5);
  for (double y = std::ceil(f.y0 / step) * step; y <= f.y1 + 1e-9 * step; y += step) {
    s += Line(x0, f.Y(y), x1, f.Y(y), "#e0e0e0");
    s += Text(x0 - 4.0, f.Y(y) + 4.0, FormatNumber(std::abs(y) < 1e-12 ? 0.0 : y), "end");
  }
  s += Line(x0, f.Y(f.y0), x1, f.Y(f.y0), "#333333");
  s += Line(x0, f.Y(f.y0), x0, f.Y(f.y1), "#333333");
  if (!y_label.empty()) {
    s += "<text x=\"12\" y=\"" + Num((kTop + kHeight - kBottom) / 2.0) +
         "\" text-anchor=\"middle\" transform=\"rotate(-90 12 " +
         Num((kTop + kHeight - kBottom) / 2.0) + ")\">" + XmlEscape(y_label) + "</text>\n";
  }
  if (!x_label.empty()) s += Text((x0 + x1) / 2.0, kHeight - 8.0, x_label, "middle");
  return s;
}

std::string NoData(const std::string& title) {
  return Open(kWidth, 60.0) + Text(kWidth / 2.0, 16.0, title, "middle", " font-weight=\"bold\"") +
         Text(kWidth / 2.0, 40.0, "no data", "middle", " fill=\"#888888\"") + "</svg>\n";
}

}  // namespace

// 4 significant digits and "-" for NaN: a table cell for reading, not core::FormatNumber.
std::string FormatNumber(double x) {
  if (std::isnan(x)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

std::string PaletteColour(size_t i) {
  static const char* colours[] = {"#4c72b0", "#dd8452", "#55a868", "#c44e52",
                                  "#8172b3", "#937860", "#da8bc3", "#8c8c8c"};
  return colours[i % 8];
}

std::string BarChartSvg(const std::string& title, const std::vector<PlotBar>& bars,
                        const std::string& y_label, double y_max) {
  if (bars.empty()) return NoData(title);
  double top = y_max;
  if (!(top > 0.0)) {
    top = 0.0;
    for (const PlotBar& b : bars) {
      if (std::isfinite(b.value)) top = std::max(top, b.value);
      if (b.interval && std::isfinite(b.interval->second)) top = std::max(top, b.interval->second);
    }
    if (!(top > 0.0)) top = 1.0;
    top *= 1.1;
  }
  const Frame f{0.0, top};
  std::string s = Open(kWidth, kHeight) + Axes(title, f, y_label, "");
  const double x0 = kLeft, x1 = kWidth - kRight;
  const double slot = (x1 - x0) / static_cast<double>(bars.size());
  for (size_t i = 0; i < bars.size(); ++i) {
    const PlotBar& b = bars[i];
    const double cx = x0 + (static_cast<double>(i) + 0.5) * slot;
    const double w = std::min(60.0, 0.6 * slot);
    if (std::isfinite(b.value)) {
      s += Rect(cx - w / 2.0, f.Y(b.value), w, f.Y(0.0) - f.Y(b.value), b.colour,
                b.label + ": " + FormatNumber(b.value));
      s += Text(cx, f.Y(b.value) - 3.0, FormatNumber(b.value), "middle");
    }
    if (b.interval && std::isfinite(b.interval->first) && std::isfinite(b.interval->second)) {
      const double ylo = f.Y(b.interval->first), yhi = f.Y(b.interval->second);
      s += Line(cx, ylo, cx, yhi, "#222222", 1.5);
      s += Line(cx - 6.0, ylo, cx + 6.0, ylo, "#222222", 1.5);
      s += Line(cx - 6.0, yhi, cx + 6.0, yhi, "#222222", 1.5);
    }
    s += Text(cx, kHeight - kBottom + 14.0, b.label, "middle");
  }
  return s + "</svg>\n";
}

std::string StackedBarSvg(const std::string& title, const std::vector<std::string>& segment_names,
                          const std::vector<std::string>& segment_colours,
                          const std::vector<StackedRow>& rows) {
  if (rows.empty()) return NoData(title);
  const double row_h = 22.0, label_w = 110.0, bar_w = kWidth - label_w - kRight;
  std::vector<bool> used(segment_names.size(), false);
  for (const StackedRow& r : rows) {
    for (size_t k = 0; k < r.counts.size() && k < used.size(); ++k)
      used[k] = used[k] || r.counts[k] > 0;
  }
  const int legend_items = static_cast<int>(std::count(used.begin(), used.end(), true));
  const int legend_rows = (legend_items + 3) / 4;
  const double height =
      28.0 + static_cast<double>(rows.size()) * (row_h + 6.0) + 8.0 + 18.0 * legend_rows;
  std::string s =
      Open(kWidth, height) + Text(kWidth / 2.0, 16.0, title, "middle", " font-weight=\"bold\"");
  double y = 28.0;
  for (const StackedRow& r : rows) {
    std::int64_t total = 0;
    for (const std::int64_t c : r.counts) total += c;
    s += Text(label_w - 6.0, y + row_h / 2.0 + 4.0, r.label, "end");
    double x = label_w;
    for (size_t k = 0; k < r.counts.size() && k < segment_names.size(); ++k) {
      if (r.counts[k] <= 0 || total <= 0) continue;
      const double w = bar_w * static_cast<double>(r.counts[k]) / static_cast<double>(total);
      s += Rect(
          x, y, w, row_h, segment_colours[k % segment_colours.size()],
          segment_names[k] + ": " + std::to_string(r.counts[k]) + " of " + std::to_string(total));
      if (w > 18.0) {
        s += Text(x + w / 2.0, y + row_h / 2.0 + 4.0, std::to_string(r.counts[k]), "middle",
                  " fill=\"white\"");
      }
      x += w;
    }
    if (total == 0) s += Text(label_w + 4.0, y + row_h / 2.0 + 4.0, "no trials", "start");
    y += row_h + 6.0;
  }
  y += 8.0;
  int item = 0;
  for (size_t k = 0; k < segment_names.size(); ++k) {
    if (!used[k]) continue;
    const double lx = 10.0 + 128.0 * (item % 4), ly = y + 18.0 * (item / 4);
    s += Rect(lx, ly, 10.0, 10.0, segment_colours[k % segment_colours.size()]);
    s += Text(lx + 14.0, ly + 9.0, segment_names[k]);
    ++item;
  }
  return s + "</svg>\n";
}

Histogram MakeHistogram(const std::vector<double>& values, int bins) {
  Histogram h;
  bins = std::max(bins, 1);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const double v : values) {
    if (std::isnan(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(lo <= hi)) return h;  // no values
  if (hi - lo <= 0.0) {
    lo -= 0.5;
    hi += 0.5;
    bins = 1;
  }
  const double width = (hi - lo) / bins;
  for (int i = 0; i <= bins; ++i) h.edges.push_back(i == bins ? hi : lo + i * width);
  h.counts.assign(static_cast<size_t>(bins), 0);
  for (const double v : values) {
    if (std::isnan(v)) continue;
    int k = static_cast<int>(std::floor((v - lo) / width));
    k = std::clamp(k, 0, bins - 1);
    ++h.counts[static_cast<size_t>(k)];
  }
  return h;
}

std::string HistogramSvg(const std::string& title, const Histogram& h, const std::string& x_label,
                         const std::string& colour) {
  if (h.counts.empty()) return NoData(title);
  std::int64_t most = 0;
  for (const std::int64_t c : h.counts) most = std::max(most, c);
  const Frame f{0.0, std::max<double>(1.0, 1.1 * static_cast<double>(most))};
  std::string s = Open(kWidth, kHeight) + Axes(title, f, "trials", x_label);
  const double x0 = kLeft, x1 = kWidth - kRight;
  const double lo = h.edges.front(), hi = h.edges.back();
  const auto X = [&](double x) { return x0 + (x - lo) / (hi - lo) * (x1 - x0); };
  for (size_t k = 0; k < h.counts.size(); ++k) {
    const double a = X(h.edges[k]), b = X(h.edges[k + 1]);
    const double c = static_cast<double>(h.counts[k]);
    s += Rect(a + 0.5, f.Y(c), b - a - 1.0, f.Y(0.0) - f.Y(c), colour,
              "[" + FormatNumber(h.edges[k]) + ", " + FormatNumber(h.edges[k + 1]) +
                  (k + 1 == h.counts.size() ? "]" : ")") + ": " + std::to_string(h.counts[k]));
  }
  const double step = TickStep(hi - lo, 6);
  for (double x = std::ceil(lo / step) * step; x <= hi + 1e-9 * step; x += step) {
    s += Line(X(x), f.Y(0.0), X(x), f.Y(0.0) + 4.0, "#333333");
    s += Text(X(x), f.Y(0.0) + 16.0, FormatNumber(std::abs(x) < 1e-12 ? 0.0 : x), "middle");
  }
  return s + "</svg>\n";
}

std::string LinePlotSvg(const std::string& title, const std::vector<PlotSeries>& series,
                        const std::string& x_label, const std::string& y_label,
                        const std::vector<std::string>& x_labels, double y_min, double y_max) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const PlotSeries& se : series) {
    for (const PlotPoint& p : se.points) {
      if (!std::isfinite(p.x)) continue;
      lo = std::min(lo, p.x);
      hi = std::max(hi, p.x);
    }
  }
  if (!(lo <= hi)) return NoData(title);
  if (!x_labels.empty()) {
    lo = -0.5;
    hi = static_cast<double>(x_labels.size()) - 0.5;
  } else if (hi - lo <= 0.0) {
    lo -= 0.5;
    hi += 0.5;
  } else {
    const double pad = 0.05 * (hi - lo);
    lo -= pad;
    hi += pad;
  }
  const Frame f{y_min, y_max};
  const double legend_h = 16.0 * static_cast<double>(series.size());
  std::string s = Open(kWidth, kHeight + legend_h) + Axes(title, f, y_label, x_label);
  const double x0 = kLeft, x1 = kWidth - kRight;
  const auto X = [&](double x) { return x0 + (x - lo) / (hi - lo) * (x1 - x0); };
  if (!x_labels.empty()) {
    for (size_t i = 0; i < x_labels.size(); ++i) {
      const double x = X(static_cast<double>(i));
      s += Line(x, f.Y(y_min), x, f.Y(y_min) + 4.0, "#333333");
      s += Text(x, f.Y(y_min) + 16.0, x_labels[i], "middle");
    }
  } else {
    const double step = TickStep(hi - lo, 6);
    for (double x = std::ceil(lo / step) * step; x <= hi + 1e-9 * step; x += step) {
      s += Line(X(x), f.Y(y_min), X(x), f.Y(y_min) + 4.0, "#333333");
      s += Text(X(x), f.Y(y_min) + 16.0, FormatNumber(std::abs(x) < 1e-12 ? 0.0 : x), "middle");
    }
  }
  for (size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& se = series[k];
    std::vector<PlotPoint> pts;
    for (const PlotPoint& p : se.points) {
      if (std::isfinite(p.x) && std::isfinite(p.y)) pts.push_back(p);
    }
    std::sort(pts.begin(), pts.end(),
              [](const PlotPoint& a, const PlotPoint& b) { return a.x < b.x; });
    // A small sideways offset per series keeps overlapping error bars apart.
    const double dx = (static_cast<double>(k) - 0.5 * static_cast<double>(series.size() - 1)) * 4.0;
    std::string poly;
    for (const PlotPoint& p : pts) poly += Num(X(p.x) + dx) + "," + Num(f.Y(p.y)) + " ";
    if (pts.size() > 1) {
      s += "<polyline points=\"" + poly + "\" fill=\"none\" stroke=\"" + se.colour +
           "\" stroke-width=\"2\"/>\n";
    }
    for (const PlotPoint& p : pts) {
      const double x = X(p.x) + dx;
      if (std::isfinite(p.lo) && std::isfinite(p.hi)) {
        s += Line(x, f.Y(p.lo), x, f.Y(p.hi), se.colour, 1.5);
        s += Line(x - 4.0, f.Y(p.lo), x + 4.0, f.Y(p.lo), se.colour, 1.5);
        s += Line(x - 4.0, f.Y(p.hi), x + 4.0, f.Y(p.hi), se.colour, 1.5);
      }
      s += "<circle cx=\"" + Num(x) + "\" cy=\"" + Num(f.Y(p.y)) + "\" r=\"3.5\" fill=\"" +
           se.colour + "\"><title>" +
           XmlEscape(se.name + ": " + FormatNumber(p.y) + " [" + FormatNumber(p.lo) + ", " +
                     FormatNumber(p.hi) + "]") +
           "</title></circle>\n";
    }
    const double ly = kHeight + 16.0 * static_cast<double>(k) - 4.0;
    s += Rect(kLeft, ly - 9.0, 10.0, 10.0, se.colour);
    s += Text(kLeft + 14.0, ly, se.name);
  }
  return s + "</svg>\n";
}

}  // namespace binpick::eval
