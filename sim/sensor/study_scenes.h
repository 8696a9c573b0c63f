// Small MJCF scenes of the sensor's own studies (flat targets, benchmarks), compiled from
// text through MuJoCo's virtual file system, data after mj_kinematics. Scenes of piles
// come from sim/scene.h instead.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

namespace binpick::sim {

struct SensorScene {
  std::unique_ptr<mjModel, void (*)(mjModel*)> model{nullptr, mj_deleteModel};
  std::unique_ptr<mjData, void (*)(mjData*)> data{nullptr, mj_deleteData};
};

/// Compiles `xml` (a whole MJCF document). Throws std::runtime_error with MuJoCo's
/// message if it does not compile.
SensorScene CompileSensorScene(const std::string& xml);

}  // namespace binpick::sim
