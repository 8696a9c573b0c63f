// The external-planner protocol: binpick runs a planner COMMAND (through /bin/sh -c, in
// its own process group) once per pick, writes one JSON request on its standard input and
// reads one JSON reply from its standard output. README "External planners" documents
// both documents field by field.
//
// Failures are values, never exceptions or crashes of binpick: a planner that does not
// reply within the timeout (its whole process group is killed), exits with a non-zero
// status or by a signal, writes more than kMaxReplyBytes, or replies with something that
// is not a valid grasp list gives a one-line error, which a pick records as the outcome
// planner_error.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/depth/depth_image.h"
#include "sim/sensor/capture_io.h"
#include "sim/pick/grasp_source.h"
#include "sim/scene/scenario.h"

namespace binpick::sim {

/// Version string of the request ("protocol"); a reply may name either version.
inline constexpr const char* kPlannerProtocol = "binpick-planner/2";
inline constexpr const char* kPlannerProtocolV1 = "binpick-planner/1";
/// Largest serialised reply `info` object kept (bytes); a larger one is a malformed reply.
inline constexpr std::size_t kMaxInfoBytes = 4096;
/// Largest standard-error tail kept for the per-trial planner log (bytes).
inline constexpr std::size_t kPlannerLogBytes = 16384;
/// Largest reply read (standard output), bytes.
inline constexpr std::size_t kMaxReplyBytes = 16u << 20;

/// How one run of the planner process went.
struct PlannerProcessResult {
  std::string error;        ///< "" if it exited with status 0 in time; else one line.
  std::string output;       ///< its standard output.
  std::string stderr_tail;  ///< the last 2 KiB of its standard error.
  std::string stderr_log;   ///< the last kPlannerLogBytes of it (for the planner log).
  int exit_status = -1;     ///< exit status, or -1 (killed, signalled or not started).
  double wall_time_s = 0.0;
  /// User + system CPU time of the process and the children it waited for (wait4's
  /// rusage), s; -1 when not started.
  double cpu_time_s = -1.0;
};

/// Runs `command` with /bin/sh -c, `input` on its standard input; waits at most
/// `timeout_s` seconds for it to exit and close its output, then kills its process group.
/// Thread-safe (no global state is changed; SIGPIPE is blocked in the calling thread while
/// writing).
PlannerProcessResult RunPlannerProcess(const std::string& command, const std::string& input,
                                       double timeout_s);

/// What a reply carries beyond its grasps.
struct PlannerReplyExtras {
  std::string protocol;  ///< kPlannerProtocolV1 or kPlannerProtocol (v2 when not given).
  nlohmann::json info;   ///< the reply's "info" object (v2), or null.
};

/// The grasps of a reply document: {"grasps": [{"position": [x, y, z], "approach": [..],
/// "closing": [..], "opening": w, "score": s}, ...]} in the world frame, ranked; or, when
/// the reply is malformed (or the planner reports {"error": "..."}), an empty list and
/// the reason in *error. Directions are normalised; other keys are ignored. Protocol 2
/// (a reply without "protocol", or "binpick-planner/2") also reads each grasp's optional
/// "pre_grasp_opening" and the optional "info" object (at most kMaxInfoBytes
/// serialised); a reply naming "binpick-planner/1" is read by v1 rules (both ignored).
std::vector<PlannedGrasp> ParsePlannerReply(const std::string& reply, std::string* error,
                                            PlannerReplyExtras* extras = nullptr);

/// The request document for a capture written to `files` (see the README).
nlohmann::ordered_json PlannerRequestJson(const CaptureFiles& files, const core::DepthImage& image,
                                          const Scenario& scenario, std::uint64_t seed);

}  // namespace binpick::sim
