#include "sim/pick/grasp_source.h"

#include <stdlib.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "core/errors.h"
#include "core/silhouette/heightmap.h"
#include "sim/sensor/capture_io.h"
#include "sim/sensor/depth_camera.h"
#include "sim/pick/external_planner.h"
#include "sim/pick/gripper_model.h"

namespace binpick::sim {
namespace {

namespace fs = std::filesystem;

constexpr const char* kDenseAntipodal = "dense-antipodal";
constexpr const char* kExecPrefix = "exec:";
// The sampler's stream, derived from the plan's seed (the frame uses the seed itself).
constexpr std::uint64_t kSamplerStream = 0xA971B0D5ULL;

PlannedGrasp FromDense(const core::DenseGrasp& g) {
  PlannedGrasp p;
  p.position_W = g.center_W;
  p.approach_W = Eigen::Vector3d(0.0, 0.0, -1.0);
  p.closing_W = Eigen::Vector3d(-std::sin(g.theta), std::cos(g.theta), 0.0);
  p.opening = g.opening;
  p.score = g.robustness;
  return p;
}

class DenseAntipodalSource : public GraspSource {
 public:
  explicit DenseAntipodalSource(const Scenario& scenario)
      : name_(kDenseAntipodal),
        camera_def_(scenario.depth_camera),
        params_(DenseAntipodalParamsFor(scenario)) {}
  const std::string& name() const override { return name_; }
  SourcePlan Plan(const Scene& scene, const mjData& state, std::uint64_t seed) override {
    SourcePlan plan;
    const DepthCamera camera(scene.model(), camera_def_);
    DepthFrame frame = camera.Capture(state, seed);
    core::DenseAntipodalStats stats;
    const std::vector<core::DenseGrasp> grasps = core::PlanDenseAntipodal(
        frame.image, params_, core::SplitMix64(seed ^ kSamplerStream), &stats);
    for (const core::DenseGrasp& g : grasps) plan.grasps.push_back(FromDense(g));
    plan.points = frame.points;
    plan.sensing_time_s = frame.sensing_time_s;
    plan.planning_time_s = stats.time_s;
    plan.depth = std::move(frame.image);
    return plan;
  }

 private:
  std::string name_;
  DepthCameraDef camera_def_;
  core::DenseAntipodalParams params_;
};

// A fresh private folder for one request's files, removed when done.
class TempDir {
 public:
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string pattern =
        std::string(base != nullptr && *base != '\0' ? base : "/tmp") + "/binpick-planner-XXXXXX";
    if (mkdtemp(&pattern[0]) == nullptr) {
      throw std::runtime_error("cannot create a temporary folder for the planner's files (" +
                               pattern + ")");
    }
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// A planner that exited with a non-zero status and wrote no reply (not one that timed out,
// crashed on a signal or replied with an error document).
bool RefusedTheRequest(const PlannerProcessResult& run) {
  return !run.error.empty() && run.exit_status > 0 && run.output.find_first_not_of(" \t\r\n") ==
                                                          std::string::npos;
}

// The request as protocol 1 wrote it: the same fields but the version and reply_protocols.
std::string AsProtocolV1(const std::string& request) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(request);
  j["protocol"] = kPlannerProtocolV1;
  j.erase("reply_protocols");
  return j.dump() + "\n";
}

class ExecSource : public GraspSource {
 public:
  ExecSource(std::string name, std::string command, const Scenario& scenario, double timeout_s)
      : name_(std::move(name)),
        command_(std::move(command)),
        scenario_(scenario),
        timeout_s_(timeout_s) {}
  const std::string& name() const override { return name_; }
  SourcePlan Plan(const Scene& scene, const mjData& state, std::uint64_t seed) override {
    SourcePlan plan;
    const DepthCamera camera(scene.model(), scenario_.depth_camera);
    DepthFrame frame = camera.Capture(state, seed);
    plan.points = frame.points;
    plan.sensing_time_s = frame.sensing_time_s;
    std::string request;
    std::optional<TempDir> dir;
    try {
      dir.emplace();
      nlohmann::ordered_json extra;
      extra["seed"] = seed;
      extra["frame_time_s"] = frame.sensing_time_s;
      extra["max_incidence_rad"] = scenario_.depth_camera.noise.max_incidence;
      const CaptureFiles files = WriteCapture(dir->path(), frame.image, extra);
      request =
          PlannerRequestJson(files, QuantizeDepth(frame.image), scenario_, seed).dump() + "\n";
    } catch (const std::exception& e) {
      plan.error = std::string("cannot prepare the planner's request: ") + e.what();
      plan.depth = std::move(frame.image);
      return plan;
    }
    PlannerProcessResult run = RunPlannerProcess(command_, request, timeout_s_);
    double wall = run.wall_time_s, cpu = run.cpu_time_s;
    if (RefusedTheRequest(run)) {
      // A protocol-1 planner may insist on "binpick-planner/1": ask it again in those words.
      PlannerProcessResult v1 = RunPlannerProcess(command_, AsProtocolV1(request), timeout_s_);
      wall += v1.wall_time_s;
      cpu = cpu >= 0.0 && v1.cpu_time_s >= 0.0 ? cpu + v1.cpu_time_s : -1.0;
      if (v1.error.empty()) {
        plan.request_protocol = kPlannerProtocolV1;
        run = std::move(v1);
      }
    }
    plan.planning_time_s = wall;
    if (cpu >= 0.0) plan.planning_cpu_time_s = cpu;
    plan.stderr_log = run.stderr_log;
    plan.depth = std::move(frame.image);
    if (!run.error.empty()) {
      plan.error = "planner " + run.error;
      return plan;
    }
    std::string error;
    PlannerReplyExtras extras;
    plan.grasps = ParsePlannerReply(run.output, &error, &extras);
    plan.reply_protocol = extras.protocol;
    plan.info = std::move(extras.info);
    if (!error.empty()) plan.error = error;
    return plan;
  }

 private:
  std::string name_, command_;
  Scenario scenario_;
  double timeout_s_;
};

}  // namespace

core::DenseAntipodalParams DenseAntipodalParamsFor(const Scenario& scenario) {
  const GripperDef& g = scenario.gripper;
  core::DenseAntipodalParams p;
  p.finger_length = g.finger_length;
  p.finger_thickness = g.finger_thickness;
  p.finger_depth = g.finger_depth;
  p.max_opening = g.max_opening;
  p.approach_margin = g.approach_margin;
  p.opening_clearance = kMinOpeningClearance;
  p.insertion_depth = g.insertion_depth;
  p.landing_clearance = g.landing_clearance;
  p.palm_half_extents = PalmHalfExtents(g);
  p.friction = std::min(0.5, g.pad_friction);
  p.region_min =
      Eigen::Vector2d(-0.5 * scenario.bin.inner_size[0], -0.5 * scenario.bin.inner_size[1]);
  p.region_max = -p.region_min;
  return p;
}

namespace {

// For "NAME=exec:COMMAND": the position of '=', else npos.
std::size_t NamedExecSplit(const std::string& spec) {
  if (spec.rfind(kExecPrefix, 0) == 0) return std::string::npos;
  const std::size_t eq = spec.find('=');
  if (eq == 0 || eq == std::string::npos || spec.compare(eq + 1, 5, kExecPrefix) != 0)
    return std::string::npos;
  for (std::size_t i = 0; i < eq; ++i) {
    const char c = spec[i];
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.')
      return std::string::npos;
  }
  return eq;
}

}  // namespace

bool IsGraspSourceName(const std::string& name) {
  const std::size_t eq = NamedExecSplit(name);
  const std::string rest = eq == std::string::npos ? name : name.substr(eq + 1);
  return rest == kDenseAntipodal ? eq == std::string::npos
                                 : rest.rfind(kExecPrefix, 0) == 0 && rest.size() > 5;
}

std::string GraspSourceLabel(const std::string& spec) {
  const std::size_t eq = NamedExecSplit(spec);
  return eq == std::string::npos ? spec : spec.substr(0, eq);
}

std::unique_ptr<GraspSource> MakeGraspSource(const std::string& name, const Scenario& scenario,
                                             double timeout_s) {
  if (name == kDenseAntipodal) return std::make_unique<DenseAntipodalSource>(scenario);
  const std::size_t eq = NamedExecSplit(name);
  const std::string spec = eq == std::string::npos ? name : name.substr(eq + 1);
  if (spec.rfind(kExecPrefix, 0) == 0) {
    const std::string command = spec.substr(5);
    core::ThrowUnless(command.find_first_not_of(" \t") != std::string::npos,
                      "planner '" + name + "': expected exec:COMMAND with a command");
    core::ThrowUnless(
        std::isfinite(timeout_s) && timeout_s > 0.0,
        "planner timeout: expected a number of seconds > 0, got " + std::to_string(timeout_s));
    return std::make_unique<ExecSource>(GraspSourceLabel(name), command, scenario, timeout_s);
  }
  return nullptr;
}

double PartTopFromDepth(const core::DepthImage& depth, const PlannedGrasp& grasp,
                        const GripperDef& gripper) {
  const Eigen::Vector2d n2 = grasp.closing_W.head<2>();
  if (depth.depth.empty() || n2.norm() < 1e-9 || !grasp.position_W.allFinite()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const Eigen::Vector2d n = n2.normalized(), u(n.y(), -n.x());
  const Eigen::Vector2d c = grasp.position_W.head<2>();
  const double hu = 0.5 * gripper.finger_length, hn = 0.5 * grasp.opening;
  // The pixels the strip can appear in, for surfaces from the fingertips up to 1 m higher.
  double u0 = 1e300, v0 = 1e300, u1 = -1e300, v1 = -1e300;
  for (const double dz : {0.0, 1.0}) {
    for (const int a : {-1, 1}) {
      for (const int b : {-1, 1}) {
        const Eigen::Vector2d xy = c + a * hu * u + b * hn * n;
        double pu = 0, pv = 0, pz = 0;
        if (!depth.Project(Eigen::Vector3d(xy.x(), xy.y(), grasp.position_W.z() + dz), &pu, &pv,
                           &pz))
          continue;
        u0 = std::min(u0, pu), v0 = std::min(v0, pv), u1 = std::max(u1, pu), v1 = std::max(v1, pv);
      }
    }
  }
  double top = std::numeric_limits<double>::quiet_NaN();
  if (u0 > u1) return top;
  const int iu0 = std::max(0, static_cast<int>(std::floor(u0))),
            iv0 = std::max(0, static_cast<int>(std::floor(v0)));
  const int iu1 = std::min(depth.width() - 1, static_cast<int>(std::ceil(u1)));
  const int iv1 = std::min(depth.height() - 1, static_cast<int>(std::ceil(v1)));
  for (int v = iv0; v <= iv1; ++v) {
    for (int x = iu0; x <= iu1; ++x) {
      const double z = depth.At(x, v);
      if (z <= 0.0) continue;
      const Eigen::Vector3d p = depth.PointW(x, v, z);
      const Eigen::Vector2d r = p.head<2>() - c;
      if (std::abs(r.dot(u)) <= hu && std::abs(r.dot(n)) <= hn && !(p.z() <= top)) top = p.z();
    }
  }
  return top;
}

std::optional<PickRequest> ToPickRequest(const PlannedGrasp& grasp, const GripperDef& gripper,
                                         double part_top_z, std::string* why_not) {
  const auto refuse = [why_not](const std::string& why) -> std::optional<PickRequest> {
    if (why_not != nullptr) *why_not = why;
    return std::nullopt;
  };
  if (!grasp.position_W.allFinite() || !grasp.approach_W.allFinite() ||
      !grasp.closing_W.allFinite() || !std::isfinite(grasp.opening)) {
    return refuse("not finite");
  }
  if (grasp.approach_W.norm() < 1e-9 || grasp.closing_W.norm() < 1e-9)
    return refuse("zero direction");
  const Eigen::Vector3d approach = grasp.approach_W.normalized(),
                        closing = grasp.closing_W.normalized();
  if (approach.dot(Eigen::Vector3d(0.0, 0.0, -1.0)) < std::cos(kMaxApproachTilt))
    return refuse("not top-down");
  if (std::abs(closing.z()) > std::sin(kMaxApproachTilt))
    return refuse("closing direction not horizontal");
  if (!(grasp.opening > 0.0)) return refuse("opening not positive");
  if (grasp.opening + 2.0 * kMinOpeningClearance > gripper.max_opening)
    return refuse("opening too wide");
  const double pre = grasp.pre_grasp_opening;
  if (!std::isnan(pre)) {
    if (!std::isfinite(pre) || pre > gripper.max_opening)
      return refuse("pre_grasp_opening wider than max_opening");
    if (pre < grasp.opening + 2.0 * kMinOpeningClearance)
      return refuse("pre_grasp_opening narrower than opening + 2 x 0.004");
  }
  const Eigen::Vector2d n = closing.head<2>().normalized();
  PickRequest request;
  request.center_W = grasp.position_W.head<2>();
  request.theta = std::atan2(-n.x(), n.y());
  request.aperture = grasp.opening;
  request.pre_opening = pre;
  request.tip_z = grasp.position_W.z();
  request.part_top_z = std::isfinite(part_top_z) ? std::max(part_top_z, request.tip_z)
                                                 : request.tip_z + gripper.insertion_depth;
  if (why_not != nullptr) why_not->clear();
  return request;
}

int TargetPartAt(const Scene& scene, const mjData& state, const PlannedGrasp& grasp) {
  const mjModel& m = scene.model();
  Eigen::Vector2d n = grasp.closing_W.head<2>();
  n = n.norm() > 1e-9 ? Eigen::Vector2d(n.normalized()) : Eigen::Vector2d(1.0, 0.0);
  const mjtNum down[3] = {0.0, 0.0, -1.0};
  mjtByte groups[mjNGROUP] = {};
  groups[kPartGeomGroup] = 1;
  std::vector<int> hits(scene.parts().size(), 0);
  std::vector<double> top(scene.parts().size(), -1e300);
  constexpr double kFrom = 100.0;
  for (int k = 0; k <= 10; ++k) {
    const Eigen::Vector2d xy = grasp.position_W.head<2>() + (k / 10.0 - 0.5) * grasp.opening * n;
    const mjtNum from[3] = {xy.x(), xy.y(), kFrom};
    int geom = -1;
    const mjtNum d = mj_ray(&m, &state, from, down, groups, 1, -1, &geom);
    if (d < 0.0 || geom < 0) continue;
    for (size_t i = 0; i < scene.parts().size(); ++i) {
      if (scene.parts()[i].body_id != m.geom_bodyid[geom]) continue;
      ++hits[i];
      top[i] = std::max(top[i], kFrom - d);
    }
  }
  int best = -1;
  for (size_t i = 0; i < hits.size(); ++i) {
    if (hits[i] == 0) continue;
    if (best < 0 || hits[i] > hits[static_cast<size_t>(best)] ||
        (hits[i] == hits[static_cast<size_t>(best)] && top[i] > top[static_cast<size_t>(best)])) {
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace binpick::sim
