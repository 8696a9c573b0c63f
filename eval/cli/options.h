// The option layer of every binpick command: values are taken as text from CLI11 and parsed
// here, so that every bad value gets one message naming the option, the text and the
// accepted range ("option --trials: expected an integer >= 0, got '-3'"), thrown as
// core::InputError while the command line is parsed, before a command runs or writes.
//
// Integers are decimal (an optional '-', then digits, no leading zero): CLI11's own
// conversion reads "010" as octal 8 and "-1" as 2^64 - 1 for a seed; both are refused here.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

namespace binpick::eval::cli {

/// The integers an option accepts, and how the message calls them.
struct IntRange {
  static constexpr std::int64_t kUnbounded = std::numeric_limits<std::int64_t>::max();
  std::int64_t min = 0;
  std::int64_t max = kUnbounded;  ///< kUnbounded: up to the largest value of the target type
  const char* what = "an integer";
};
inline IntRange NonNegative() { return {0, IntRange::kUnbounded, "an integer"}; }
inline IntRange Positive() { return {1, IntRange::kUnbounded, "an integer"}; }
inline IntRange IntBetween(std::int64_t min, std::int64_t max) { return {min, max, "an integer"}; }
/// A trial index: an int in the pile's stream derivation (sim::GeneratePile).
inline IntRange TrialIndex() { return {0, std::numeric_limits<int>::max(), "a trial index"}; }

/// The finite numbers an option accepts; each bound closed or open.
struct NumberRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
  const char* what = "a number";
};
inline NumberRange AnyFinite() { return {}; }
inline NumberRange AtLeast(double min, const char* what = "a number") {
  return {min, std::numeric_limits<double>::infinity(), false, false, what};
}
inline NumberRange Above(double min, const char* what = "a number") {
  return {min, std::numeric_limits<double>::infinity(), true, false, what};
}
/// [min, max): a probability below 1, say.
inline NumberRange ClosedOpen(double min, double max, const char* what = "a number") {
  return {min, max, false, true, what};
}

/// The finite number `text` (the whole string, as strtod reads it) of option `option`.
/// Throws core::InputError naming the option and the text: "expected a finite number" when
/// it is not one; "out of the range of a normal double" when it overflows or is so small that
/// it would be subnormal (strtod's ERANGE: 1e-310 is not taken for a positive length).
double ParseNumberOption(const std::string& option, const std::string& text);

/// ParseNumberOption, then `range`: "option --friction: expected a number >= 0, got '-1'".
double ParseNumberOption(const std::string& option, const std::string& text,
                         const NumberRange& range);

/// The decimal integer `text` in `range` (kUnbounded: up to `type_max`). Throws
/// core::InputError "option --top: expected an integer >= 1, got '2.5'".
std::int64_t ParseIntOption(const std::string& option, const std::string& text,
                            const IntRange& range, std::int64_t type_max = IntRange::kUnbounded);

/// A seed: any decimal integer in [0, 2^64 - 1]. Throws core::InputError
/// "option --seed: expected a non-negative integer, got 'abc'".
std::uint64_t ParseSeedOption(const std::string& option, const std::string& text);

/// Options whose value is parsed by the functions above when the command line is read; the
/// variable keeps its value when the option is not given (a default, or a "not given"
/// sentinel). `names` as CLI11 takes them ("--index,--trial"); messages use the first.
CLI::Option* AddIntOption(CLI::App& app, const std::string& names, std::int64_t* value,
                          const IntRange& range, const std::string& help);
CLI::Option* AddIntOption(CLI::App& app, const std::string& names, int* value,
                          const IntRange& range, const std::string& help);
CLI::Option* AddNumberOption(CLI::App& app, const std::string& names, double* value,
                             const NumberRange& range, const std::string& help);
/// As above; std::nullopt stays when the option is not given.
CLI::Option* AddNumberOption(CLI::App& app, const std::string& names, std::optional<double>* value,
                             const NumberRange& range, const std::string& help);
/// A flag with an optional value: `name` alone sets `default_value`, `name=K` sets K.
CLI::Option* AddIntFlag(CLI::App& app, const std::string& name, int default_value, int* value,
                        const IntRange& range, const std::string& help);
/// `given` (may be null) becomes true when the option is given.
CLI::Option* AddSeedOption(CLI::App& app, const std::string& names, std::uint64_t* value,
                           bool* given, const std::string& help);

/// --out FOLDER: a non-empty path ("option --out: expected a folder, got ''").
CLI::Option* AddOutputFolder(CLI::App& app, std::string* folder, const std::string& help);

/// --scenario, --seed and the trial index: which pile of which scenario a command works on.
struct SceneOptions {
  std::string scenario;  ///< "": the command's default (ScenarioFile)
  std::uint64_t seed = 1;
  bool seed_given = false;
  std::int64_t index = 0;  ///< in TrialIndex()
  bool index_given = false;
};

/// The help of each option (commands word them for what they do); `index_names` "" adds no
/// index option.
struct SceneOptionsHelp {
  std::string scenario = "Scenario JSON (default: scenarios/paper.json)";
  std::string seed = "Master seed of the run (default 1)";
  std::string index_names = "--index";
  std::string index = "Trial index (default 0)";
};

void AddSceneOptions(CLI::App& app, SceneOptions* options, const SceneOptionsHelp& help);

/// The scenario file given, or sim::DefaultScenarioPath() when none was.
std::string ScenarioFile(const SceneOptions& options);

}  // namespace binpick::eval::cli
