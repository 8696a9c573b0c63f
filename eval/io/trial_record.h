// One pick trial's record for one ranking criterion, and its line in trials.jsonl.
//
// A line is one JSON object (keys in the order of the struct below), written whole and
// followed by '\n'. Units: seconds, millimetres, degrees. Fields that a trial could not
// measure are JSON null (e.g. slip when the part was never held).
//
// Determinism: every field except the wall-clock ones (WallClockKeys(): measured
// computer time) is a function of (scenario, seed, index, criterion) alone, so trials.jsonl
// and summary.json are byte-identical across thread counts, shards and resumed runs once
// those keys are removed (StripWallClock).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace binpick::eval {

/// The outcome written for a trial whose trial function threw: the runner's own
/// category, counted as a failure, with the exception's message in `error`.
inline constexpr const char* kErrorOutcome = "error";

/// Outcome names in report order: the pick outcomes of sim/pick_outcome.h (issue 6),
/// then kErrorOutcome. Summaries list every one of them, with zero counts.
const std::vector<std::string>& KnownOutcomes();

struct TrialRecord {
  std::uint64_t seed = 0;             ///< the run's master seed.
  std::int64_t index = 0;             ///< trial index, 0-based.
  std::uint64_t trial_seed = 0;       ///< TrialSeed(seed, index): the trial's own stream.
  std::string criterion;              ///< ranking criterion name.
  std::string outcome;                ///< a KnownOutcomes() name (or another non-empty name).
  std::optional<double> slip_mm;      ///< translation of the part in the hand frame from
                                      ///< closing to the end of transport, mm; null if the
                                      ///< part was never held.
  std::optional<double> slip_deg;     ///< rotation, same span, degrees; null likewise.
  std::int64_t points = 0;            ///< range measurements used (incl. landing checks).
  double sensing_time_s = 0.0;        ///< simulated sensor time for those points, s.
  double planning_time_s = 0.0;       ///< wall-clock time spent planning grasps, s.
  /// An external planner process's CPU time (user + system, from wait4), s; written
  /// only when measured (exec: planners), beside planning_time_s.
  std::optional<double> planning_cpu_time_s;
  double simulated_time_s = 0.0;      ///< simulated pick-cycle time (sensing, motion), s.
  double wall_time_s = -1.0;          ///< wall-clock time of this record's pick, s; < 0
                                      ///< means unset (the runner then fills it in).
  std::string grasp_type;             ///< e.g. "trapezoid"; empty when no grasp executed.
  std::optional<double> grasp_score;  ///< the criterion's score of the executed grasp.
  std::string binpick_version;
  std::string mujoco_version;
  std::string scenario_hash;  ///< ScenarioHash() of the scenario the run used.
  std::string error;          ///< empty, or what went wrong (outcome kErrorOutcome).
  /// Optional deterministic extras from the trial (e.g. slip after each stage); written
  /// only when not null. Must not contain wall-clock times.
  nlohmann::json details;

  bool IsSuccess() const { return outcome == "success"; }
};

/// The JSON line of a record, without the trailing newline.
std::string TrialRecordToJsonLine(const TrialRecord& record);

/// Parses one line of trials.jsonl. Throws core::InputError naming `file`, the line
/// number and the field when the line is malformed or a field has the wrong type.
TrialRecord ParseTrialRecordLine(const std::string& line, const std::string& file,
                                 std::int64_t line_number);

/// Parses every line of a trials.jsonl text (empty lines skipped) with
/// ParseTrialRecordLine; `file` names it in errors. The text must end with a newline
/// (a cut-off last line is core::InputError: finish the run with --resume first).
std::vector<TrialRecord> ParseTrialRecords(const std::string& text, const std::string& file);

/// Keys holding wall-clock (computer-dependent) values, in records and in summaries:
/// "wall_time_s", "planning_time_s", "wall_time_per_trial_s", "planning_time_per_trial_s",
/// "timing" and "planning_cpu_time_s".
const std::vector<std::string>& WallClockKeys();

/// A copy of `j` with every WallClockKeys() member removed at any depth.
nlohmann::json StripWallClock(const nlohmann::json& j);

/// FNV-1a 64-bit hash of `text`, as 16 lower-case hex digits.
std::string Fnv1a64Hex(const std::string& text);

/// The scenario hash written in every record: Fnv1a64Hex of the scenario JSON dumped
/// canonically (nlohmann's dump(): keys sorted, no whitespace, shortest round-trip
/// numbers), after --set overrides. Mesh file contents are not part of it.
std::string ScenarioHash(const nlohmann::json& scenario);

/// The SplitMix64 finaliser (Steele, Lea & Flood 2014).
std::uint64_t SplitMix64Mix(std::uint64_t z);

/// Trial i's seed: the (i + 1)-th output of a SplitMix64 generator started at `seed`,
/// i.e. SplitMix64Mix(seed + (i + 1) * 0x9E3779B97F4A7C15). Depends on (seed, i) alone.
std::uint64_t TrialSeed(std::uint64_t seed, std::int64_t index);

}  // namespace binpick::eval
