// The report of one run folder (RunReportHtml): scenario, criteria, outcomes, slip
// histograms, sweeps and comparisons of its records, and the failures' pictures; and
// WriteReport, which writes it (or a sweep's, sweep_report.cc) as DIR/report.html.
#include "eval/report/report.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "core/errors.h"
#include "eval/io/output_file.h"
#include "eval/io/trial_record.h"
#include "eval/report/replay_html.h"
#include "eval/report/report_page.h"
#include "eval/report/snapshots_layout.h"
#include "eval/report/svg.h"
#include "eval/report/svg_plots.h"
#include "eval/run/run_folder.h"
#include "eval/stats/summary.h"

namespace binpick::eval {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

using namespace report_page;  // the page pieces shared with the other report

// An <img> for a file under dir (relative path `rel`), or "" when it does not exist.
std::string Image(const std::string& dir, const std::string& rel, const std::string& alt,
                  const ReportOptions& options) {
  const fs::path path = fs::path(dir) / rel;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return "";
  std::string src = rel;
  if (options.embed_images) src = "data:image/png;base64," + Base64(ReadFileOrThrow(path.string()));
  return "<a href=\"" + Esc(options.embed_images ? src : rel) + "\"><img src=\"" + Esc(src) +
         "\" alt=\"" + Esc(alt) + "\" title=\"" + Esc(alt) + "\" loading=\"lazy\"></a>";
}

// The snapshot pictures of one trial (those present), in a fixed order.
std::string SnapshotImages(const std::string& dir, std::int64_t index,
                           const std::vector<std::string>& criteria, const std::string& only,
                           const ReportOptions& options) {
  const std::string folder = "snapshots/" + SnapshotTrialFolder(index) + "/";
  std::string s =
      Image(dir, folder + "top.png",
            "trial " + std::to_string(index) + ": laser path, silhouette and primitives", options);
  for (const std::string& c : criteria) {
    if (!only.empty() && c != only) continue;
    const std::string stem = SnapshotFileStem(c);
    for (const char* view : {"grasps", "closed", "lifted", "placed"}) {
      s += Image(dir, folder + view + "_" + stem + ".png",
                 "trial " + std::to_string(index) + ", " + c + ": " + view, options);
    }
  }
  return s;
}

struct RunData {
  std::string dir;
  RunInfo info;
  std::vector<TrialRecord> records;
  json summary;
};

RunData LoadRun(const std::string& dir) {
  const RunFolder folder(dir);
  RunData run;
  run.dir = dir;
  run.info = folder.ReadInfo();
  // A cut-off last line (a run still going, or killed) is left out.
  run.records = folder.ReadRecords(RunFolder::CutOff::kDrop);
  if (folder.HasSummary()) {
    const std::string summary_file = folder.SummaryFile();
    run.summary = ReadJson(summary_file);
    if (!run.summary.is_object() || !run.summary.contains("criteria") ||
        !run.summary.at("criteria").is_object()) {
      throw core::InputError(summary_file + ": criteria: expected an object");
    }
  } else {
    run.summary = json::parse(Summarize(run.info, run.records, json::object()).dump());
  }
  return run;
}

std::string ScenarioSection(const RunData& run) {
  const RunInfo& info = run.info;
  const json& sc = info.scenario;
  std::string s = "<section id=\"scenario\">\n<h2>Scenario</h2>\n<table>\n";
  const auto row = [&](const std::string& key, const std::string& value) {
    s += "<tr><th class=\"l\">" + Esc(key) + "</th><td class=\"l\">" + Esc(value) + "</td></tr>\n";
  };
  if (sc.is_object() && sc.contains("description") && sc.at("description").is_string()) {
    row("description", sc.at("description").get<std::string>());
  }
  row("scenario file", info.scenario_file);
  row("scenario hash", info.scenario_hash);
  row("master seed", std::to_string(info.seed));
  row("trials", std::to_string(info.trials) + " (shard " + std::to_string(info.shard_index) + "/" +
                    std::to_string(info.shard_count) + ")");
  const json& sm = run.summary;
  if (sm.contains("trials_completed")) {
    row("completed", sm.at("trials_completed").dump() + " of " +
                         (sm.contains("trials_in_shard") ? sm.at("trials_in_shard").dump() : "?") +
                         (sm.value("complete", true) ? "" : " (run stopped early)"));
  }
  std::string criteria;
  for (const std::string& c : info.criteria) criteria += (criteria.empty() ? "" : ", ") + c;
  row("criteria", criteria);
  std::string overrides;
  for (const std::string& o : info.overrides) overrides += (overrides.empty() ? "" : "; ") + o;
  row("--set overrides", overrides.empty() ? "none" : overrides);
  row("versions", "binpick " + info.binpick_version + ", MuJoCo " + info.mujoco_version);
  if (sc.is_object() && sc.contains("bin") && sc.at("bin").is_object()) {
    const json& bin = sc.at("bin");
    std::string b;
    if (bin.contains("inner_size")) b += "inner " + bin.at("inner_size").dump() + " m";
    if (bin.contains("height")) b += ", height " + bin.at("height").dump() + " m";
    row("bin", b.empty() ? bin.dump() : b);
  }
  s += "</table>\n";
  if (sc.is_object() && sc.contains("workpieces") && sc.at("workpieces").is_array()) {
    s += "<table><tr><th class=\"l\">workpiece</th><th>count</th></tr>\n";
    for (const json& w : sc.at("workpieces")) {
      std::string name =
          w.contains("model") && w.at("model").is_string()
              ? w.at("model").get<std::string>()
              : (w.contains("mesh") && w.at("mesh").is_string() ? w.at("mesh").get<std::string>()
                                                                : std::string("(default)"));
      const std::string count = w.contains("count") ? w.at("count").dump() : "1";
      s += "<tr><td class=\"l\">" + Esc(name) + "</td><td>" + Esc(count) + "</td></tr>\n";
    }
    s += "</table>\n";
  }
  s += "<details><summary>the scenario after overrides (JSON)</summary><pre>" + Esc(sc.dump(2)) +
       "</pre></details>\n</section>\n";
  return s;
}

std::string CriteriaSection(const RunData& run) {
  const json& crit = run.summary.at("criteria");
  std::string s = "<section id=\"criteria\">\n<h2>Success per criterion</h2>\n";
  s += "<table>\n<tr><th class=\"l\">criterion</th><th>trials</th><th>successes</th><th>success "
       "rate</th><th>Wilson 95%</th><th>Clopper-Pearson 95%</th><th>slip mm median / p95 / "
       "max</th><th>slip deg median / p95</th><th>points median / p95</th><th>sensing s per "
       "trial</th><th>simulated s per trial</th><th>picks per hour</th></tr>\n";
  std::vector<PlotBar> bars;
  size_t i = 0;
  for (const std::string& c : run.info.criteria) {
    const json& j = crit.contains(c) ? crit.at(c) : json::object();
    const auto wilson = Interval(j, "wilson95");
    s += "<tr><td class=\"l\">" + Esc(c) + "</td><td>" + FormatNumber(Get(j, "trials")) +
         "</td><td>" + FormatNumber(Get(j, "successes")) + "</td><td>" +
         Percent(Get(j, "success_rate")) + "</td><td>" + IntervalText(wilson) + "</td><td>" +
         IntervalText(Interval(j, "clopper_pearson95")) + "</td><td>" +
         FormatNumber(Get(j, "slip_mm", "median")) + " / " +
         FormatNumber(Get(j, "slip_mm", "p95")) + " / " + FormatNumber(Get(j, "slip_mm", "max")) +
         "</td><td>" + FormatNumber(Get(j, "slip_deg", "median")) + " / " +
         FormatNumber(Get(j, "slip_deg", "p95")) + "</td><td>" +
         FormatNumber(Get(j, "measurements_per_pick", "median")) + " / " +
         FormatNumber(Get(j, "measurements_per_pick", "p95")) + "</td><td>" +
         FormatNumber(Get(j, "sensing_time_s")) + "</td><td>" +
         FormatNumber(Get(j, "simulated_time_per_trial_s")) + "</td><td>" +
         FormatNumber(Get(j, "picks_per_hour")) + "</td></tr>\n";
    PlotBar bar;
    bar.label = c;
    bar.value = 100.0 * Get(j, "success_rate");
    if (std::isfinite(wilson.first)) bar.interval = {100.0 * wilson.first, 100.0 * wilson.second};
    bar.colour = PaletteColour(i++);
    bars.push_back(bar);
  }
  s += "</table>\n<p class=\"note\">Slip: successful picks only, from closing to the end of the "
       "transport. Points: range measurements per pick, landing-zone checks included. Picks "
       "per hour: successes per hour of simulated cell time.</p>\n";
  s += "<div class=\"plots\">" +
       BarChartSvg("Success rate with Wilson 95% interval", bars, "success %", 100.0) + "</div>\n";
  // Clearing runs.
  std::string clearing;
  for (const std::string& c : run.info.criteria) {
    if (!crit.contains(c) || !crit.at(c).contains("clearing")) continue;
    const json& k = crit.at(c).at("clearing");
    clearing += "<tr><td class=\"l\">" + Esc(c) + "</td><td>" + FormatNumber(Get(k, "runs")) +
                "</td><td>" + FormatNumber(Get(k, "picked")) + " / " +
                FormatNumber(Get(k, "parts")) + "</td><td>" + Percent(Get(k, "clearance_rate")) +
                "</td><td>" + FormatNumber(Get(k, "cleared_runs")) + "</td><td>" +
                IntervalText(Interval(k, "cleared_wilson95")) + "</td><td>" +
                Percent(Get(k, "reliability")) + "</td><td>" +
                FormatNumber(Get(k, "picks_per_hour")) + "</td></tr>\n";
  }
  if (!clearing.empty()) {
    s += "<h3>Clearing the bin</h3><table><tr><th class=\"l\">criterion</th><th>runs</th><th>parts "
         "picked</th><th>clearance</th><th>bins emptied</th><th>emptied, Wilson 95%</th>"
         "<th>reliability</th><th>picks per hour</th></tr>\n" +
         clearing + "</table>\n";
  }
  return s + "</section>\n";
}

std::vector<std::string> OutcomeNames(const RunData& run) {
  std::vector<std::string> names = KnownOutcomes();
  const json& crit = run.summary.at("criteria");
  for (const auto& item : crit.items()) {
    if (!item.value().contains("outcomes") || !item.value().at("outcomes").is_object()) continue;
    for (const auto& o : item.value().at("outcomes").items()) {
      if (std::find(names.begin(), names.end(), o.key()) == names.end()) names.push_back(o.key());
    }
  }
  return names;
}

std::string OutcomesSection(const RunData& run) {
  const json& crit = run.summary.at("criteria");
  const std::vector<std::string> names = OutcomeNames(run);
  std::string s =
      "<section id=\"outcomes\">\n<h2>Outcomes</h2>\n<table>\n<tr><th class=\"l\">outcome</th>";
  for (const std::string& c : run.info.criteria) s += "<th>" + Esc(c) + "</th>";
  s += "</tr>\n";
  std::vector<StackedRow> rows;
  for (const std::string& c : run.info.criteria) rows.push_back({c, {}});
  std::vector<std::string> colours;
  for (const std::string& o : names) {
    colours.push_back(OutcomeColour(o));
    s += "<tr><td class=\"l\"><span class=\"swatch\" style=\"background:" + OutcomeColour(o) +
         "\"></span>" + Esc(o) + "</td>";
    for (size_t k = 0; k < run.info.criteria.size(); ++k) {
      const std::string& c = run.info.criteria[k];
      const json& j = crit.contains(c) ? crit.at(c) : json::object();
      const double n = Get(j, "outcomes", o);
      const double total = Get(j, "trials");
      const std::int64_t count = std::isfinite(n) ? static_cast<std::int64_t>(n) : 0;
      rows[k].counts.push_back(count);
      s += "<td>" + std::to_string(count) +
           (total > 0 ? " (" + Percent(static_cast<double>(count) / total) + ")" : "") + "</td>";
    }
    s += "</tr>\n";
  }
  s += "</table>\n<div class=\"plots\">" +
       StackedBarSvg("Outcomes per criterion", names, colours, rows) + "</div>\n</section>\n";
  return s;
}

std::string HistogramsSection(const RunData& run) {
  std::string s =
      "<section id=\"slip\">\n<h2>Slippage of the successful picks</h2>\n<div class=\"plots\">\n";
  size_t i = 0;
  for (const std::string& c : run.info.criteria) {
    std::vector<double> mm, deg;
    for (const TrialRecord& r : run.records) {
      if (r.criterion != c || !r.IsSuccess()) continue;
      if (r.slip_mm) mm.push_back(*r.slip_mm);
      if (r.slip_deg) deg.push_back(*r.slip_deg);
    }
    s += HistogramSvg(c + ": slip, mm (n = " + std::to_string(mm.size()) + ")",
                      MakeHistogram(mm, 20), "translation in the hand, mm", PaletteColour(i));
    s += HistogramSvg(c + ": slip, degrees (n = " + std::to_string(deg.size()) + ")",
                      MakeHistogram(deg, 20), "rotation in the hand, degrees", PaletteColour(i));
    ++i;
  }
  s += "</div>\n</section>\n<section id=\"points\">\n<h2>Points per pick</h2>\n<div "
       "class=\"plots\">\n";
  i = 0;
  for (const std::string& c : run.info.criteria) {
    std::vector<double> points;
    for (const TrialRecord& r : run.records) {
      if (r.criterion == c) points.push_back(static_cast<double>(r.points));
    }
    s += HistogramSvg(
        c + ": range measurements per pick (n = " + std::to_string(points.size()) + ")",
        MakeHistogram(points, 20), "points (silhouette + landing checks)", PaletteColour(i++));
  }
  return s + "</div>\n</section>\n";
}

std::string SweepValueSection(const RunData& run) {
  std::string s = "<section id=\"sweep\">\n<h2>Success against swept values</h2>\n";
  if (run.info.overrides.empty()) {
    s += "<p class=\"note\">No <code>--set</code> value in this run. A sweep (<code>--set "
         "PATH=V1,V2,...</code>) writes one run folder per point and a sweep.json beside them: "
         "<code>binpick report</code> on that folder plots success against the values.</p>\n";
  } else {
    s += "<p class=\"note\">This run is one point with";
    for (const std::string& o : run.info.overrides) s += " <code>" + Esc(o) + "</code>";
    std::error_code ec;
    if (fs::is_regular_file(fs::path(run.dir) / ".." / "sweep.json", ec)) {
      s += "; the sweep's report is <a href=\"../report.html\">../report.html</a>";
    }
    s += ".</p>\n";
  }
  return s + "</section>\n";
}

std::string ComparisonsSection(const RunData& run) {
  std::string s = "<section id=\"comparisons\">\n<h2>Paired comparisons</h2>\n";
  const json comparisons = run.summary.value("comparisons", json::array());
  if (!comparisons.is_array() || comparisons.empty()) {
    return s +
           "<p class=\"note\">One criterion: nothing to compare. With <code>--criteria "
           "A,B</code> every criterion picks from the same settled piles.</p>\n</section>\n";
  }
  s += "<table>\n<tr><th class=\"l\">A</th><th class=\"l\">B</th><th>pairs</th><th>both "
       "succeed</th><th>only A</th><th>only B</th><th>both fail</th><th>A - B</th><th>95% "
       "(Newcombe, paired)</th><th>McNemar exact p</th></tr>\n";
  for (const json& c : comparisons) {
    const auto d = Interval(c, "difference95");
    s += "<tr><td class=\"l\">" + Esc(c.value("a", "")) + "</td><td class=\"l\">" +
         Esc(c.value("b", "")) + "</td><td>" + FormatNumber(Get(c, "pairs")) + "</td><td>" +
         FormatNumber(Get(c, "both_success")) + "</td><td>" + FormatNumber(Get(c, "only_a")) +
         "</td><td>" + FormatNumber(Get(c, "only_b")) + "</td><td>" +
         FormatNumber(Get(c, "both_fail")) + "</td><td>" + Percent(Get(c, "difference")) +
         "</td><td>" + IntervalText(d) + "</td><td>" + FormatNumber(Get(c, "mcnemar_exact_p")) +
         "</td></tr>\n";
  }
  return s +
         "</table>\n<p class=\"note\">What decides a comparison is the number of discordant "
         "trials (only A, only B), not the total.</p>\n</section>\n";
}

std::string Detail(const TrialRecord& r) {
  if (!r.error.empty()) return r.error;
  if (r.details.is_object() && r.details.contains("detail") && r.details.at("detail").is_string()) {
    return r.details.at("detail").get<std::string>();
  }
  return "";
}

std::string GallerySections(const RunData& run, const ReportOptions& options) {
  std::string s;
  // Trials with snapshots that are not failures (the first K of --snapshots K).
  std::set<std::int64_t> failed;
  for (const TrialRecord& r : run.records) {
    if (!r.IsSuccess()) failed.insert(r.index);
  }
  std::string snaps;
  std::set<std::int64_t> seen;
  for (const TrialRecord& r : run.records) {
    if (!seen.insert(r.index).second || failed.count(r.index) > 0) continue;
    const std::string images = SnapshotImages(run.dir, r.index, run.info.criteria, "", options);
    if (images.empty()) continue;
    snaps += "<div class=\"card\"><b>trial " + std::to_string(r.index) + "</b> (all " +
             "criteria succeeded)<br>" + images + "</div>\n";
  }
  if (!snaps.empty()) {
    s += "<section id=\"snapshots\">\n<h2>Snapshots of successful trials</h2>\n" + snaps +
         "</section>\n";
  }
  s += "<section id=\"failures\">\n<h2>Failures</h2>\n";
  std::map<std::string, std::vector<const TrialRecord*>> by_outcome;
  for (const TrialRecord& r : run.records) {
    if (!r.IsSuccess()) by_outcome[r.outcome].push_back(&r);
  }
  if (by_outcome.empty()) return s + "<p>No failure.</p>\n</section>\n";
  s += "<p class=\"note\">Pictures where the run kept snapshots (<code>binpick trials "
       "--snapshots K</code>: the first K trials and the first few failures of each outcome); "
       "any trial can be rendered alone with <code>binpick render --scenario F --seed " +
       std::to_string(run.info.seed) + " --index I</code>.</p>\n";
  for (const std::string& outcome : OutcomeNames(run)) {
    const auto it = by_outcome.find(outcome);
    if (it == by_outcome.end()) continue;
    s += "<h3><span class=\"swatch\" style=\"background:" + OutcomeColour(outcome) + "\"></span>" +
         Esc(outcome) + " (" + std::to_string(it->second.size()) + ")</h3>\n";
    int shown = 0;
    for (const TrialRecord* r : it->second) {
      if (shown >= options.failures_per_outcome) {
        s += "<p class=\"note\">and " +
             std::to_string(it->second.size() - static_cast<size_t>(shown)) + " more.</p>\n";
        break;
      }
      ++shown;
      s += "<div class=\"card\"><b>trial " + std::to_string(r->index) + "</b>, " +
           Esc(r->criterion) + ": " + Esc(Detail(*r)) + "<br><span class=\"note\">points " +
           std::to_string(r->points) + ", grasp " +
           Esc(r->grasp_type.empty() ? "none" : r->grasp_type) + ", trial seed " +
           std::to_string(r->trial_seed) + "</span><br>" +
           SnapshotImages(run.dir, r->index, run.info.criteria, r->criterion, options) +
           ReplayLink(run.dir, r->index, r->criterion) + "</div>\n";
    }
  }
  return s + "</section>\n";
}

}  // namespace

std::string RunReportHtml(const std::string& dir, const ReportOptions& options) {
  const RunData run = LoadRun(dir);
  std::string html = PageStart("binpick report: " + fs::path(dir).filename().string());
  html += "<h1>binpick trials report</h1>\n<p class=\"meta\">" + Esc(fs::path(dir).string()) +
          ": " + std::to_string(run.records.size()) + " trial records, seed " +
          std::to_string(run.info.seed) + ", written by binpick " BINPICK_VERSION "</p>\n";
  html += Nav(false);
  html += ScenarioSection(run);
  html += CriteriaSection(run);
  html += OutcomesSection(run);
  html += HistogramsSection(run);
  html += SweepValueSection(run);
  html += ComparisonsSection(run);
  html += GallerySections(run, options);
  return html + "</body>\n</html>\n";
}

std::vector<std::string> WriteReport(const std::string& dir, const ReportOptions& options) {
  std::error_code ec;
  std::vector<std::string> written;
  if (fs::is_regular_file(fs::path(dir) / "sweep.json", ec)) {
    const json sweep = ReadJson((fs::path(dir) / "sweep.json").string());
    for (const json& point : sweep.value("points", json::array())) {
      const std::string folder = point.is_object() ? point.value("folder", "") : "";
      if (folder.empty() || !fs::is_regular_file(fs::path(dir) / folder / "run.json", ec)) continue;
      const std::string path = (fs::path(dir) / folder / "report.html").string();
      WriteFileAtomically(path, RunReportHtml((fs::path(dir) / folder).string(), options));
      written.push_back(path);
    }
    const std::string path = (fs::path(dir) / "report.html").string();
    WriteFileAtomically(path, SweepReportHtml(dir, options));
    written.push_back(path);
    return written;
  }
  if (!fs::is_regular_file(fs::path(dir) / "run.json", ec)) {
    throw core::InputError(dir + ": not a trials output folder (no run.json or sweep.json)");
  }
  const std::string path = (fs::path(dir) / "report.html").string();
  WriteFileAtomically(path, RunReportHtml(dir, options));
  written.push_back(path);
  return written;
}

}  // namespace binpick::eval
