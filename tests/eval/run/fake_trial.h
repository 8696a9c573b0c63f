// A deterministic stand-in for the pick trial, for testing the runner without physics.
// Each trial draws a "pile difficulty" from its trial seed, shared by every criterion
// (so outcomes are correlated, as in the paired design), then each criterion succeeds
// with its own probability. Trials sleep a seed-dependent few hundred microseconds so
// that completion order differs between thread counts.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "eval/io/trial_record.h"
#include "eval/run/trial_runner.h"

namespace binpick::eval::testing {

inline double UnitFromBits(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

inline std::uint64_t NameBits(const std::string& name) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

struct FakeTrialOptions {
  // Success probability of a criterion: "good" 0.9, "bad" 0.6, any other name the
  // scenario's fake.p (default 0.75).
  std::int64_t throw_at_index = -1;        ///< this trial throws std::runtime_error.
  std::function<void(std::int64_t)> hook;  ///< called at the start of every trial.
  std::atomic<int>* calls = nullptr;       ///< counts trials run.
  bool sleep = true;
};

inline std::vector<TrialRecord> FakeTrial(const TrialContext& context,
                                          const FakeTrialOptions& options) {
  if (options.calls != nullptr) ++*options.calls;
  if (options.hook) options.hook(context.index);
  if (context.index == options.throw_at_index) {
    throw std::runtime_error("fake trial " + std::to_string(context.index) + " blew up");
  }
  const std::uint64_t pile = SplitMix64Mix(context.trial_seed);
  if (options.sleep) {
    std::this_thread::sleep_for(std::chrono::microseconds(50 + pile % 400));
  }
  const double difficulty = UnitFromBits(pile);
  double scenario_p = 0.75;
  if (context.scenario->contains("fake"))
    scenario_p = context.scenario->at("fake").value("p", 0.75);
  static const char* kFailures[] = {"missed", "dropped_lift", "no_grasp", "approach_collision"};
  std::vector<TrialRecord> records;
  for (const std::string& criterion : *context.criteria) {
    const double p = criterion == "good" ? 0.9 : criterion == "bad" ? 0.6 : scenario_p;
    const std::uint64_t own = SplitMix64Mix(pile ^ NameBits(criterion));
    // Mostly the shared difficulty decides; a little per-criterion noise.
    const double u = 0.8 * difficulty + 0.2 * UnitFromBits(own);
    TrialRecord r;
    r.criterion = criterion;
    const bool success = u < p;
    r.outcome = success ? "success" : kFailures[(pile >> 7) % 4];
    if (success || r.outcome == "dropped_lift") {
      r.slip_mm = 0.1 + 3.0 * UnitFromBits(own);
      r.slip_deg = 0.5 * UnitFromBits(own >> 3);
    }
    r.points = 20 + static_cast<std::int64_t>(own % 40);
    r.sensing_time_s = 0.001 * static_cast<double>(r.points);
    r.planning_time_s = 0.002;  // wall-clock in the real trial
    r.simulated_time_s = 4.0 + UnitFromBits(pile >> 1);
    r.grasp_type = r.outcome == "no_grasp" ? "" : "trapezoid";
    if (!r.grasp_type.empty()) r.grasp_score = UnitFromBits(own >> 5);
    records.push_back(r);
  }
  return records;
}

inline TrialWorkerFactory FakeTrials(FakeTrialOptions options = {}) {
  return StatelessTrials(
      [options](const TrialContext& context) { return FakeTrial(context, options); });
}

}  // namespace binpick::eval::testing
