// The 3D replay of a trial as one self-contained HTML file: the recording
// (sim/render/replay_recorder.h) as JSON inside the page, with three.js and its orbit
// controls (Debian's libjs-three) embedded at write time: no network access, no CDN.
// The format and the viewer's controls: docs/replay.md.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/pick/pick_trial.h"
#include "sim/render/replay_recorder.h"

namespace binpick::eval {

/// Name of a trial's replay in its snapshot folder.
inline constexpr const char* kReplayFile = "replay.html";

/// Where three.js is read from (libjs-three).
inline constexpr const char* kThreeJsDir = "/usr/share/javascript/three";

/// The recording and the trial's results (one per criterion, the run's order) as the
/// viewer's data ("format": "binpick-replay/1"); arrays of numbers as base64 of
/// little-endian float32 / uint32 / uint8.
nlohmann::ordered_json ReplayToJson(const sim::Replay& replay,
                                    const std::vector<sim::PickTrialResult>& results,
                                    std::uint64_t seed, std::int64_t index);

/// The page: `data` (ReplayToJson) and the scripts of `three_dir` inlined. Throws
/// core::InputError naming the file if three.min.js or OrbitControls.js is missing.
std::string ReplayHtml(const nlohmann::ordered_json& data,
                       const std::string& three_dir = kThreeJsDir);

/// Writes ReplayHtml(ReplayToJson(...)) to `path` atomically; returns its size in bytes.
std::size_t WriteReplayHtml(const std::string& path, const sim::Replay& replay,
                            const std::vector<sim::PickTrialResult>& results, std::uint64_t seed,
                            std::int64_t index);

/// A link to trial `index`'s replay in run folder `dir` (relative: snapshots/...), opened
/// on `criterion`'s pick; "" when the run has no replay of that trial.
std::string ReplayLink(const std::string& dir, std::int64_t index, const std::string& criterion);

/// The viewer's page around the data and scripts (eval/report/replay_viewer.cc).
std::string ReplayViewerPage(const std::string& three_js, const std::string& orbit_js,
                             const std::string& data_json);

}  // namespace binpick::eval
