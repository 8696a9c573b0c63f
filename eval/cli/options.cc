#include "eval/cli/options.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <sstream>

#include "core/checks.h"
#include "core/errors.h"
#include "sim/scene/scenario.h"

namespace binpick::eval::cli {
namespace {

// "--index,--trial" -> "--index": the name messages use.
std::string FirstName(const std::string& names) { return names.substr(0, names.find(',')); }

// An optional '-', then digits without a leading zero (strtoll base 0 reads "010" as 8).
bool IsDecimalInteger(const std::string& text) {
  const size_t start = !text.empty() && text[0] == '-' ? 1 : 0;
  if (start >= text.size()) return false;
  if (text[start] == '0' && text.size() > start + 1) return false;
  return std::all_of(text.begin() + static_cast<std::ptrdiff_t>(start), text.end(),
                     [](char c) { return c >= '0' && c <= '9'; });
}

std::string DescribeInts(const IntRange& r) {
  if (r.max == IntRange::kUnbounded) return std::string(r.what) + " >= " + std::to_string(r.min);
  return std::string(r.what) + " in [" + std::to_string(r.min) + ", " + std::to_string(r.max) + "]";
}

// 6 significant digits (the help text and messages are pinned by tests).
std::string FormatBound(double v) { return core::FormatNumber(v, 6); }

std::string DescribeNumbers(const NumberRange& r) {
  const bool has_min = std::isfinite(r.min), has_max = std::isfinite(r.max);
  const std::string what = r.what;
  if (has_min && has_max) {
    return what + " in " + (r.min_open ? "(" : "[") + FormatBound(r.min) + ", " +
           FormatBound(r.max) + (r.max_open ? ")" : "]");
  }
  if (has_min) return what + (r.min_open ? " > " : " >= ") + FormatBound(r.min);
  if (has_max) return what + (r.max_open ? " < " : " <= ") + FormatBound(r.max);
  return "a finite number";
}

bool InRange(double v, const NumberRange& r) {
  const bool above = r.min_open ? v > r.min : v >= r.min;
  const bool below = r.max_open ? v < r.max : v <= r.max;
  return above && below;
}

}  // namespace

double ParseNumberOption(const std::string& option, const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  const int error = errno;
  core::ThrowUnless(!text.empty() && end && *end == '\0' && (std::isfinite(v) || error == ERANGE),
                    "option " + option + ": expected a finite number, got '" + text + "'");
  core::ThrowUnless(error != ERANGE,
                    "option " + option + ": '" + text + "' is out of the range of a normal double");
  return v;
}

double ParseNumberOption(const std::string& option, const std::string& text,
                         const NumberRange& range) {
  const double v = ParseNumberOption(option, text);
  core::ThrowUnless(InRange(v, range), "option " + option + ": expected " + DescribeNumbers(range) +
                                           ", got '" + text + "'");
  return v;
}

std::int64_t ParseIntOption(const std::string& option, const std::string& text,
                            const IntRange& range, std::int64_t type_max) {
  const std::string message =
      "option " + option + ": expected " + DescribeInts(range) + ", got '" + text + "'";
  core::ThrowUnless(IsDecimalInteger(text), message);
  errno = 0;
  const long long v = std::strtoll(text.c_str(), nullptr, 10);
  const bool overflow = errno == ERANGE;
  const std::int64_t max = std::min(range.max, type_max);
  // Beyond the type an unbounded range says its real limit.
  const bool too_large = overflow ? text[0] != '-' : v > max;
  core::ThrowUnless(!too_large || range.max != IntRange::kUnbounded,
                    message + " (at most " + std::to_string(max) + ")");
  core::ThrowUnless(!overflow && v >= range.min && v <= max, message);
  return static_cast<std::int64_t>(v);
}

std::uint64_t ParseSeedOption(const std::string& option, const std::string& text) {
  const std::string message =
      "option " + option + ": expected a non-negative integer, got '" + text + "'";
  core::ThrowUnless(IsDecimalInteger(text) && text[0] != '-', message);
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
  core::ThrowUnless(errno != ERANGE, message + " (at most 18446744073709551615)");
  return static_cast<std::uint64_t>(v);
}

namespace {

// An option read as text and handed, with its first name, to `store`, which parses,
// checks and keeps it: every typed option below is one of these.
CLI::Option* AddTextOption(CLI::App& app, const std::string& names, const char* type_name,
                           const std::string& help,
                           std::function<void(const std::string&, const std::string&)> store) {
  const std::string option = FirstName(names);
  return app
      .add_option_function<std::string>(
          names, [option, store](const std::string& text) { store(option, text); }, help)
      ->type_name(type_name);
}

}  // namespace

CLI::Option* AddIntOption(CLI::App& app, const std::string& names, std::int64_t* value,
                          const IntRange& range, const std::string& help) {
  return AddTextOption(app, names, "INT", help, [=](const std::string& o, const std::string& t) {
    *value = ParseIntOption(o, t, range);
  });
}

CLI::Option* AddIntOption(CLI::App& app, const std::string& names, int* value,
                          const IntRange& range, const std::string& help) {
  return AddTextOption(app, names, "INT", help, [=](const std::string& o, const std::string& t) {
    *value = static_cast<int>(ParseIntOption(o, t, range, std::numeric_limits<int>::max()));
  });
}

CLI::Option* AddIntFlag(CLI::App& app, const std::string& name, int default_value, int* value,
                        const IntRange& range, const std::string& help) {
  // CLI11 hands each value, the default for the bare flag, to `each` as text.
  return app.add_flag(name + "{" + std::to_string(default_value) + "}", help)
      ->each([=](const std::string& text) {
        *value =
            static_cast<int>(ParseIntOption(name, text, range, std::numeric_limits<int>::max()));
      });
}

CLI::Option* AddNumberOption(CLI::App& app, const std::string& names, double* value,
                             const NumberRange& range, const std::string& help) {
  return AddTextOption(app, names, "FLOAT", help, [=](const std::string& o, const std::string& t) {
    *value = ParseNumberOption(o, t, range);
  });
}

CLI::Option* AddNumberOption(CLI::App& app, const std::string& names, std::optional<double>* value,
                             const NumberRange& range, const std::string& help) {
  return AddTextOption(app, names, "FLOAT", help, [=](const std::string& o, const std::string& t) {
    *value = ParseNumberOption(o, t, range);
  });
}

CLI::Option* AddSeedOption(CLI::App& app, const std::string& names, std::uint64_t* value,
                           bool* given, const std::string& help) {
  return AddTextOption(app, names, "UINT", help, [=](const std::string& o, const std::string& t) {
    *value = ParseSeedOption(o, t);
    if (given != nullptr) *given = true;
  });
}

CLI::Option* AddOutputFolder(CLI::App& app, std::string* folder, const std::string& help) {
  return app.add_option_function<std::string>(
      "--out",
      [folder](const std::string& text) {
        core::ThrowUnless(!text.empty(), "option --out: expected a folder, got ''");
        *folder = text;
      },
      help);
}

void AddSceneOptions(CLI::App& app, SceneOptions* options, const SceneOptionsHelp& help) {
  app.add_option("--scenario", options->scenario, help.scenario);
  AddSeedOption(app, "--seed", &options->seed, &options->seed_given, help.seed);
  if (help.index_names.empty()) return;
  const std::string option = FirstName(help.index_names);
  app.add_option_function<std::string>(
         help.index_names,
         [options, option](const std::string& text) {
           options->index = ParseIntOption(option, text, TrialIndex());
           options->index_given = true;
         },
         help.index)
      ->type_name("INT");
}

std::string ScenarioFile(const SceneOptions& options) {
  return options.scenario.empty() ? sim::DefaultScenarioPath() : options.scenario;
}

}  // namespace binpick::eval::cli
