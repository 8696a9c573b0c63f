// What the pick trial's files (pick_trial*.cc) share: the wall clock, the stream mixer,
// the part stride of the streams and the exclusion margin of parts already tried.
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "sim/pick/gripper_model.h"

namespace binpick::sim::pick_trial_internal {

using Clock = std::chrono::steady_clock;

inline double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// SplitMix64 finaliser (PickFrom's streams from its one seed).
inline std::uint64_t Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
// Trial streams: TrialStreamSeed and the stream numbers of sim/silhouette_trial.h.
// Streams of the k-th part tried in a pick: the ones above + k * kPartStride.
constexpr std::uint64_t kPartStride = 1000;
// A part already tried is excluded from the next search within its break points' disc
// grown by this much (so the next origin is not a point on its rim).
constexpr double kExclusionMargin = 0.01;

inline std::vector<int> GripperBodies(const GripperIds& ids) {
  return {ids.hand_body, ids.finger_body[0], ids.finger_body[1]};
}

}  // namespace binpick::sim::pick_trial_internal
