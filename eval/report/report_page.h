// The pieces every report page shares (eval/report/report.cc, sweep_report.cc): the page
// head and style, the navigation bar, outcome colours, number formatting and the lookups
// of numbers in summary documents.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>

namespace binpick::eval::report_page {

/// Outcome colours: success green, the failures in a fixed palette (report order).
std::string OutcomeColour(const std::string& outcome);
std::string Esc(const std::string& s);
/// 1 decimal and a % sign for the report's tables: display text, not core::FormatNumber.
std::string Percent(double x);
/// j[key] (or j[key][sub]) as a number, NaN for null / missing.
double Get(const nlohmann::json& j, const std::string& key);
double Get(const nlohmann::json& j, const std::string& key, const std::string& sub);
/// j[key] as a [lo, hi] pair, NaN for null / missing.
std::pair<double, double> Interval(const nlohmann::json& j, const std::string& key);
/// "[lo%, hi%]", or "-".
std::string IntervalText(const std::pair<double, double>& i);
/// The JSON document in a file. Throws core::InputError naming the file.
nlohmann::json ReadJson(const std::string& path);
/// The page's head with its style, up to the opening <body>.
std::string PageStart(const std::string& title);
/// The links to the sections of a run report, or of a sweep report.
std::string Nav(bool sweep);

}  // namespace binpick::eval::report_page
