#include "eval/report/report_page.h"

#include <cmath>
#include <cstdio>
#include <map>

#include "core/errors.h"
#include "eval/io/output_file.h"
#include "eval/report/report.h"
#include "eval/report/svg.h"

namespace binpick::eval::report_page {

using nlohmann::json;

namespace {

const char* kCss = R"css(
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 2em auto;
       max-width: 1100px; color: #222; line-height: 1.4; padding: 0 1em; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; } h2 { border-bottom: 1px solid #ddd; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.92em; }
th, td { border: 1px solid #ddd; padding: 3px 8px; text-align: right; }
th { background: #f4f4f4; } td.l, th.l { text-align: left; }
.meta { color: #666; font-size: 0.9em; } .note { color: #555; font-size: 0.9em; }
nav a { margin-right: 1em; } .plots { display: flex; flex-wrap: wrap; gap: 1em; }
.card { border: 1px solid #ddd; border-radius: 4px; padding: 0.5em; margin: 0.5em 0; }
.card img { width: 300px; margin: 2px; border: 1px solid #ccc; }
.swatch { display: inline-block; width: 0.8em; height: 0.8em; margin-right: 0.3em; }
pre { background: #f8f8f8; padding: 0.6em; overflow: auto; max-height: 30em; font-size: 0.85em; }
)css";

}  // namespace

std::string OutcomeColour(const std::string& outcome) {
  static const std::map<std::string, std::string> colours = {{"success", "#2ca02c"},
                                                             {"no_workpiece", "#7f7f7f"},
                                                             {"no_grasp", "#bcbd22"},
                                                             {"approach_collision", "#9467bd"},
                                                             {"missed", "#17becf"},
                                                             {"dropped_lift", "#d62728"},
                                                             {"dropped_transport", "#ff7f0e"},
                                                             {"wrong_part", "#8c564b"},
                                                             {"double_pick", "#e377c2"},
                                                             {"physics_failure", "#1f1f1f"},
                                                             {"planner_error", "#aec7e8"},
                                                             {"error", "#000000"}};
  const auto it = colours.find(outcome);
  return it == colours.end() ? "#c7c7c7" : it->second;
}

std::string Esc(const std::string& s) { return XmlEscape(s); }

// 1 decimal and a % sign for the report's tables: display text, not core::FormatNumber.
std::string Percent(double x) {
  if (!std::isfinite(x)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * x);
  return buf;
}

// A number or "-" for null / missing.
double Get(const json& j, const std::string& key) {
  if (!j.is_object() || !j.contains(key) || !j.at(key).is_number()) return NAN;
  return j.at(key).get<double>();
}
double Get(const json& j, const std::string& key, const std::string& sub) {
  if (!j.is_object() || !j.contains(key)) return NAN;
  return Get(j.at(key), sub);
}
std::pair<double, double> Interval(const json& j, const std::string& key) {
  if (!j.is_object() || !j.contains(key) || !j.at(key).is_array() || j.at(key).size() != 2 ||
      !j.at(key)[0].is_number() || !j.at(key)[1].is_number()) {
    return {NAN, NAN};
  }
  return {j.at(key)[0].get<double>(), j.at(key)[1].get<double>()};
}
std::string IntervalText(const std::pair<double, double>& i) {
  if (!std::isfinite(i.first)) return "-";
  return "[" + Percent(i.first) + ", " + Percent(i.second) + "]";
}

json ReadJson(const std::string& path) {
  const std::string text = ReadFileOrThrow(path);
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    throw core::InputError(path + ": not valid JSON: " + e.what());
  }
}

std::string PageStart(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
         Esc(title) + "</title>\n<style>" + kCss + "</style>\n</head>\n<body>\n";
}

std::string Nav(bool sweep) {
  if (sweep) return "<nav><a href=\"#sweep\">sweep</a><a href=\"#points\">points</a></nav>\n";
  return "<nav><a href=\"#scenario\">scenario</a><a href=\"#criteria\">criteria</a><a "
         "href=\"#outcomes\">outcomes</a><a href=\"#slip\">slip</a><a "
         "href=\"#points\">points</a><a "
         "href=\"#sweep\">sweeps</a><a href=\"#comparisons\">comparisons</a><a "
         "href=\"#failures\">failures</a></nav>\n";
}

}  // namespace binpick::eval::report_page

namespace binpick::eval {

std::string Base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto n = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i]) << 16 |
                                              static_cast<unsigned char>(bytes[i + 1]) << 8 |
                                              static_cast<unsigned char>(bytes[i + 2]));
    out += table[(n >> 18) & 63];
    out += table[(n >> 12) & 63];
    out += table[(n >> 6) & 63];
    out += table[n & 63];
  }
  if (i < bytes.size()) {
    std::uint32_t n = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i]) << 16);
    if (i + 1 < bytes.size())
      n |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += table[(n >> 18) & 63];
    out += table[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

}  // namespace binpick::eval
