#include "sim/pick/execution.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/pick/execution_phases.h"

namespace binpick::sim {

double GripCheckTolerance(double aperture) {
  return std::max(kGripCheckMinTolerance, kGripCheckRelativeTolerance * aperture);
}

double DescentTipHeight(const GripperDef& def, double part_top_z, double landing_max_z) {
  return std::max(part_top_z - def.insertion_depth, landing_max_z + def.landing_clearance);
}

std::vector<Eigen::Vector2d> LandingZone::SamplePoints() const {
  const Eigen::Vector2d u(std::cos(theta), std::sin(theta));
  const Eigen::Vector2d n(-std::sin(theta), std::cos(theta));
  // An even grid over the rectangle, corners included, no wider apart than `spacing`.
  const auto steps = [this](double half) {
    return std::max(1, static_cast<int>(std::ceil(2.0 * half / spacing - 1e-9)));
  };
  const int su = steps(half_size.x());
  const int sn = steps(half_size.y());
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i <= su; ++i) {
    for (int j = 0; j <= sn; ++j) {
      const double a = (2.0 * i / su - 1.0) * half_size.x();
      const double b = (2.0 * j / sn - 1.0) * half_size.y();
      points.push_back(center_W + u * a + n * b);
    }
  }
  return points;
}

std::array<LandingZone, 2> FingerLandingZones(const GripperDef& def,
                                              const Eigen::Vector2d& center_W, double theta,
                                              double aperture) {
  const double opening = std::min(aperture + 2.0 * def.approach_margin, def.max_opening);
  const Eigen::Vector2d n(-std::sin(theta), std::cos(theta));
  // Along n: from just outside the contact line (the finger sweeps through it while
  // closing) to the back of the opened finger, plus the margin.
  const double inner = 0.5 * aperture + kLandingContactGap;
  const double outer = 0.5 * opening + def.finger_thickness + kLandingMargin;
  std::array<LandingZone, 2> zones;
  for (int i = 0; i < 2; ++i) {
    const double side = i == 0 ? -1.0 : 1.0;
    zones[i].theta = theta;
    zones[i].half_size =
        Eigen::Vector2d(0.5 * def.finger_length + kLandingMargin, 0.5 * (outer - inner));
    zones[i].center_W = center_W + n * (side * 0.5 * (inner + outer));
  }
  return zones;
}

const char* PickCheckpointName(PickCheckpoint checkpoint) {
  switch (checkpoint) {
    case PickCheckpoint::kClosed:
      return "closed";
    case PickCheckpoint::kLifted:
      return "lifted";
    case PickCheckpoint::kPlaced:
      return "placed";
  }
  return "unknown";
}

namespace {

// Begins the part sleep (if any) and ends it when the pick returns or throws.
class SleepScope {
 public:
  explicit SleepScope(PartSleep* sleep) : sleep_(sleep) {
    if (sleep_ != nullptr) sleep_->Begin();
  }
  ~SleepScope() {
    if (sleep_ != nullptr) sleep_->End();
  }
  SleepScope(const SleepScope&) = delete;
  SleepScope& operator=(const SleepScope&) = delete;

 private:
  PartSleep* sleep_;
};

// A request naming bodies that are not parts of this model is a caller's error.
void CheckRequestBodies(const mjModel& model, const GripperIds& ids, const PickRequest& request) {
  if (request.target_body == 0 || request.target_body < -1 || request.target_body >= model.nbody) {
    throw std::invalid_argument("pick: target body " + std::to_string(request.target_body) +
                                " is not a body of the model");
  }
  for (int b : request.part_bodies) {
    if (b <= 0 || b >= model.nbody || ids.IsGripperBody(b)) {
      throw std::invalid_argument("pick: part body " + std::to_string(b) + " is not a part");
    }
  }
  if (request.target_body >= 0 && std::find(request.part_bodies.begin(), request.part_bodies.end(),
                                            request.target_body) == request.part_bodies.end()) {
    throw std::invalid_argument("pick: the target body is not among the part bodies");
  }
  if (request.sleep != nullptr && request.sleep->model() != &model) {
    throw std::invalid_argument("pick: the part sleep was built on another model");
  }
}

}  // namespace

PickResult ExecutePick(const mjModel& model, mjData* data, const GripperIds& ids,
                       const GripperDef& def, const PickRequest& request) {
  const auto wall_start = std::chrono::steady_clock::now();
  CheckRequestBodies(model, ids, request);
  // The model's contact bitmasks are restored however the pick ends.
  const SleepScope sleep_scope(request.sleep);
  // An aperture the gripper cannot open to is no grasp, without simulating.
  if (!(request.aperture > 0.0) || !(request.aperture <= def.max_opening)) {
    PickResult result;
    result.outcome = PickOutcome::kNoGrasp;
    result.detail = "aperture " + std::to_string(request.aperture) + " m outside (0, max_opening " +
                    std::to_string(def.max_opening) + " m]";
    result.wall_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return result;
  }

  // The phases, in order (execution_phases.cc); each one that ends the pick has set the
  // result.
  using namespace pick_internal;  // the phase names alone read as the pick's story.
  mj_forward(&model, data);
  PickState state(model, data, ids, def, request, wall_start);
  if (!Approach(state) || !Descend(state) || !Close(state) || !CheckGrip(state)) {
    return state.result;
  }
  RecordGrip(state);
  if (!Lift(state) || !Transport(state) || !Place(state) || !Settle(state)) return state.result;
  Classify(state);
  return state.result;
}

}  // namespace binpick::sim
