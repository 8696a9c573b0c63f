// The report of a sweep folder (SweepReportHtml): each criterion's success against the
// swept values, a table of the points and the outcomes per point.
#include <filesystem>
#include <set>

#include "core/errors.h"
#include "eval/io/trial_record.h"
#include "eval/report/report.h"
#include "eval/report/report_page.h"
#include "eval/report/svg.h"
#include "eval/report/svg_plots.h"
#include "eval/run/run_folder.h"
#include "eval/stats/summary.h"

namespace binpick::eval {

using nlohmann::json;
namespace fs = std::filesystem;
using namespace report_page;  // the page pieces shared with the other report

namespace {

// What a sweep varies: per point its PATH -> VALUE assignments and its label; the
// criteria; and, when a single path varies with numeric values, those values as x.
struct SweepAxes {
  std::vector<std::map<std::string, std::string>> values;
  std::vector<std::string> criteria;
  std::vector<std::string> varying;
  bool numeric = false;
  std::vector<double> xs;
  std::vector<std::string> labels;
};

// Which paths the points assign, and the criteria, in order of appearance.
void ReadAssignments(const json& points, SweepAxes* axes, std::vector<std::string>* paths) {
  for (const json& point : points) {
    std::map<std::string, std::string> v;
    for (const json& a : point.value("assignments", json::array())) {
      if (!a.is_string()) continue;
      const std::string text = a.get<std::string>();
      const size_t eq = text.find('=');
      if (eq == std::string::npos) continue;
      const std::string path = text.substr(0, eq);
      v[path] = text.substr(eq + 1);
      if (std::find(paths->begin(), paths->end(), path) == paths->end()) paths->push_back(path);
    }
    axes->values.push_back(v);
    if (point.contains("criteria") && point.at("criteria").is_object()) {
      for (const auto& c : point.at("criteria").items()) {
        if (std::find(axes->criteria.begin(), axes->criteria.end(), c.key()) ==
            axes->criteria.end()) {
          axes->criteria.push_back(c.key());
        }
      }
    }
  }
}

SweepAxes ReadSweepAxes(const json& points) {
  SweepAxes axes;
  std::vector<std::string> paths;
  ReadAssignments(points, &axes, &paths);
  for (const std::string& path : paths) {
    std::set<std::string> distinct;
    for (const auto& v : axes.values) distinct.insert(v.count(path) ? v.at(path) : "");
    if (distinct.size() > 1) axes.varying.push_back(path);
  }
  axes.numeric = axes.varying.size() == 1;
  for (size_t p = 0; p < points.size(); ++p) {
    const auto& values = axes.values[p];
    std::string label;
    for (const std::string& path : axes.varying) {
      label += (label.empty() ? "" : ", ") + (axes.varying.size() == 1 ? "" : path + "=") +
               (values.count(path) ? values.at(path) : "");
    }
    if (label.empty()) label = std::to_string(p);
    axes.labels.push_back(label);
    if (axes.numeric) {
      try {
        const json v = json::parse(values.at(axes.varying[0]));
        if (v.is_number()) {
          axes.xs.push_back(v.get<double>());
        } else {
          axes.numeric = false;
        }
      } catch (const std::exception&) {
        axes.numeric = false;
      }
    }
  }
  return axes;
}

// The plot: each criterion's success rate (with its Wilson interval) per point.
std::string SweepPlot(const json& points, const SweepAxes& axes) {
  std::vector<PlotSeries> series;
  for (size_t k = 0; k < axes.criteria.size(); ++k) {
    PlotSeries se;
    se.name = axes.criteria[k];
    se.colour = PaletteColour(k);
    for (size_t p = 0; p < points.size(); ++p) {
      const json& cj = points[p].value("criteria", json::object());
      if (!cj.contains(axes.criteria[k])) continue;
      const json& c = cj.at(axes.criteria[k]);
      const auto w = Interval(c, "wilson95");
      PlotPoint pt;
      pt.x = axes.numeric ? axes.xs[p] : static_cast<double>(p);
      pt.y = 100.0 * Get(c, "success_rate");
      pt.lo = 100.0 * w.first;
      pt.hi = 100.0 * w.second;
      se.points.push_back(pt);
    }
    series.push_back(se);
  }
  const std::string x_label = axes.varying.size() == 1 ? axes.varying[0] : "point";
  return LinePlotSvg("Success rate with Wilson 95% interval", series, x_label, "success %",
                     axes.numeric ? std::vector<std::string>{} : axes.labels, 0.0, 100.0);
}

// The table: one row per point, its assignments, each criterion's counts and rate, and a
// link to the point's own report when there is one.
std::string SweepTable(const std::string& dir, const json& points, const SweepAxes& axes) {
  std::string html = "<table>\n<tr><th class=\"l\">point</th><th class=\"l\">assignments</th>";
  for (const std::string& c : axes.criteria)
    html += "<th>" + Esc(c) + ": successes / trials</th><th>rate, Wilson 95%</th>";
  html += "<th class=\"l\">report</th></tr>\n";
  for (size_t p = 0; p < points.size(); ++p) {
    const json& point = points[p];
    const std::string folder = point.value("folder", "");
    std::string assignments;
    for (const json& a : point.value("assignments", json::array())) {
      if (a.is_string()) assignments += (assignments.empty() ? "" : "; ") + a.get<std::string>();
    }
    html += "<tr><td class=\"l\">" + Esc(axes.labels[p]) +
            (point.value("complete", true) ? "" : " (incomplete)") + "</td><td class=\"l\">" +
            Esc(assignments) + "</td>";
    const json& cj = point.value("criteria", json::object());
    for (const std::string& c : axes.criteria) {
      const json& j = cj.contains(c) ? cj.at(c) : json::object();
      html += "<td>" + FormatNumber(Get(j, "successes")) + " / " + FormatNumber(Get(j, "trials")) +
              "</td><td>" + Percent(Get(j, "success_rate")) + " " +
              IntervalText(Interval(j, "wilson95")) + "</td>";
    }
    std::error_code ec;
    const std::string rel = folder + "/report.html";
    html += "<td class=\"l\">" +
            (!folder.empty() && fs::is_regular_file(fs::path(dir) / rel, ec)
                 ? "<a href=\"" + Esc(rel) + "\">" + Esc(folder) + "</a>"
                 : Esc(folder)) +
            "</td></tr>\n";
  }
  return html + "</table>\n";
}

// Outcomes per point, from each point's summary.json when present ("" if none has one).
std::string SweepOutcomes(const std::string& dir, const json& points, const SweepAxes& axes) {
  std::string outcomes;
  for (size_t p = 0; p < points.size(); ++p) {
    const std::string folder = points[p].value("folder", "");
    const RunFolder run((fs::path(dir) / folder).string());
    std::error_code ec;
    if (folder.empty() || !fs::is_regular_file(run.SummaryFile(), ec)) continue;
    const json summary = ReadJson(run.SummaryFile());
    if (!summary.contains("criteria") || !summary.at("criteria").is_object()) continue;
    std::vector<std::string> names = KnownOutcomes();
    std::vector<std::string> colours;
    for (const std::string& o : names) colours.push_back(OutcomeColour(o));
    std::vector<StackedRow> rows;
    for (const auto& c : summary.at("criteria").items()) {
      StackedRow row{c.key(), {}};
      for (const std::string& o : names) {
        const double n = Get(c.value(), "outcomes", o);
        row.counts.push_back(std::isfinite(n) ? static_cast<std::int64_t>(n) : 0);
      }
      rows.push_back(row);
    }
    outcomes += StackedBarSvg("Outcomes at " + axes.labels[p], names, colours, rows);
  }
  return outcomes;
}

}  // namespace

std::string SweepReportHtml(const std::string& dir, const ReportOptions& options) {
  (void)options;
  const std::string sweep_file = (fs::path(dir) / "sweep.json").string();
  const json sweep = ReadJson(sweep_file);
  if (!sweep.is_object() || !sweep.contains("points") || !sweep.at("points").is_array()) {
    throw core::InputError(sweep_file + ": points: expected an array");
  }
  const json& points = sweep.at("points");
  const SweepAxes axes = ReadSweepAxes(points);
  std::string html = PageStart("binpick sweep report: " + fs::path(dir).filename().string());
  html += "<h1>binpick sweep report</h1>\n<p class=\"meta\">" + Esc(fs::path(dir).string()) + ": " +
          std::to_string(points.size()) + " points, written by binpick " BINPICK_VERSION "</p>\n";
  html += Nav(true);
  html +=
      "<section id=\"sweep\">\n<h2>Success against the swept values</h2>\n<div class=\"plots\">" +
      SweepPlot(points, axes) + "</div>\n";
  html += SweepTable(dir, points, axes) + "</section>\n";
  const std::string outcomes = SweepOutcomes(dir, points, axes);
  if (!outcomes.empty()) {
    html += "<section id=\"points\">\n<h2>Outcomes per point</h2>\n<div class=\"plots\">" +
            outcomes + "</div>\n</section>\n";
  }
  return html + "</body>\n</html>\n";
}

}  // namespace binpick::eval
