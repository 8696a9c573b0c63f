// `binpick report DIR`: one HTML page that a reader can take in at a glance, readable
// offline (inline CSS and SVG, no script, no network): the scenario, per-criterion
// success with intervals, outcomes, slippage, points per pick, paired comparisons,
// success against swept values, and a gallery of failures with their snapshots.
//
// DIR is a trials output folder (run.json, trials.jsonl, summary.json; snapshots/ if the
// run kept any) or a sweep folder (sweep.json and one run folder per point). Pictures
// are referenced by paths relative to DIR only when the file exists, or embedded as
// data URIs (ReportOptions::embed_images). The page is a function of the folder's files
// alone except for wall-clock figures, which it does not show.
#pragma once

#include <string>
#include <vector>

namespace binpick::eval {

struct ReportOptions {
  /// Embed the snapshot PNGs as data: URIs (one self-contained file) instead of linking.
  bool embed_images = false;
  /// Failed trials listed per outcome (the rest are counted).
  int failures_per_outcome = 12;
};

/// HTML of the report of a run folder. Throws core::InputError naming the file for a
/// missing or malformed run.json / trials.jsonl / summary.json.
std::string RunReportHtml(const std::string& dir, const ReportOptions& options = {});

/// HTML of the report of a sweep folder (DIR/sweep.json). Links each point's report
/// (DIR/<folder>/report.html) when that file exists.
std::string SweepReportHtml(const std::string& dir, const ReportOptions& options = {});

/// Writes DIR/report.html (for a sweep, first every point's DIR/<folder>/report.html,
/// then the sweep's), atomically; returns the files written. Throws core::InputError
/// when DIR holds neither run.json nor sweep.json.
std::vector<std::string> WriteReport(const std::string& dir, const ReportOptions& options = {});

/// Base64 (RFC 4648, with padding) of bytes.
std::string Base64(const std::string& bytes);

}  // namespace binpick::eval
