// Inline MJCF scenes for the gripper and pick tests: a floor (the bin floor, z = 0), the
// gripper and the table from a GripperDef, and steel parts given as MJCF bodies.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "sim/pick/gripper_model.h"

namespace binpick::sim::testing {

/// Solver settings of a test scene (the scenario's `physics` section in real runs).
struct TestPhysics {
  double timestep = 0.002;
  std::string cone = "elliptic";
  double impratio = 10.0;
  int noslip_iterations = 0;
  std::string solver = "Newton";
  int iterations = 50;
};

inline std::string Num(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", x);
  return buffer;
}

/// A free steel box body named `name` with half-sizes `half`, resting on z = 0 at (x, y),
/// turned by `yaw` about z. Steel 7850 kg/m^3, friction 0.4.
inline std::string BoxPart(const std::string& name, const Eigen::Vector3d& half, double x, double y,
                           double yaw = 0.0, double z_bottom = 0.0) {
  return "<body name=\"" + name + "\" pos=\"" + Num(x) + " " + Num(y) + " " +
         Num(z_bottom + half.z()) + "\" euler=\"0 0 " + Num(yaw) + "\">\n  <freejoint/>\n" +
         "  <geom name=\"" + name + "_g0\" type=\"box\" size=\"" + Num(half.x()) + " " +
         Num(half.y()) + " " + Num(half.z()) +
         "\" density=\"7850\" friction=\"0.4 0.005 0.0001\"/>\n</body>\n";
}

/// A complete MJCF document: options, floor, `parts` (body elements) and the gripper.
inline std::string SceneXml(const std::string& parts, const GripperDef& def,
                            const TestPhysics& physics = {}) {
  const std::string base =
      "<mujoco model=\"pick_test\">\n"
      "<compiler angle=\"radian\" autolimits=\"true\"/>\n"
      "<option timestep=\"" +
      Num(physics.timestep) + "\" cone=\"" + physics.cone + "\" impratio=\"" +
      Num(physics.impratio) + "\" noslip_iterations=\"" +
      std::to_string(physics.noslip_iterations) + "\" solver=\"" + physics.solver +
      "\" iterations=\"" + std::to_string(physics.iterations) +
      "\"/>\n"
      "<size nconmax=\"200\" njmax=\"1000\" nstack=\"1000000\"/>\n"
      "<worldbody>\n"
      "<geom name=\"bin_floor\" type=\"plane\" size=\"2 2 0.1\" friction=\"0.4 0.005 0.0001\"/>\n" +
      parts + "</worldbody>\n</mujoco>\n";
  return InsertGripperMjcf(base, BuildGripperMjcf(def));
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

/// A compiled test scene with its data, loaded from memory through MuJoCo's VFS.
struct LoadedScene {
  std::unique_ptr<mjModel, ModelDeleter> model;
  std::unique_ptr<mjData, DataDeleter> data;
};

inline LoadedScene LoadScene(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* kName = "scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("VFS full");
  }
  const int index = mj_findFileVFS(vfs.get(), kName);
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[index]));
  char error[1000] = "";
  LoadedScene scene;
  scene.model.reset(mj_loadXML(kName, vfs.get(), error, sizeof(error)));
  mj_deleteVFS(vfs.get());
  if (!scene.model) throw std::runtime_error(std::string("MJCF: ") + error);
  if (error[0] != '\0') throw std::runtime_error(std::string("MJCF warning: ") + error);
  scene.data.reset(mj_makeData(scene.model.get()));
  return scene;
}

/// Steps `data` for `seconds` (the parts settle on the floor).
inline void Settle(const mjModel& m, mjData* d, double seconds) {
  const long n = static_cast<long>(seconds / m.opt.timestep);
  for (long i = 0; i < n; ++i) mj_step(&m, d);
}

/// Total count of MuJoCo warnings recorded in `data`.
inline int WarningCount(const mjData& d) {
  int n = 0;
  for (int i = 0; i < mjNWARNING; ++i) n += d.warning[i].number;
  return n;
}

}  // namespace binpick::sim::testing
