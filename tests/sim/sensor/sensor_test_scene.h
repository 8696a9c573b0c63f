// Small MJCF scenes for the laser sensor tests, compiled from inline text through MuJoCo's
// virtual file system; the data is after mj_kinematics.
#pragma once

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace binpick::sim::testing {

struct SensorTestScene {
  std::unique_ptr<mjModel, void (*)(mjModel*)> model{nullptr, mj_deleteModel};
  std::unique_ptr<mjData, void (*)(mjData*)> data{nullptr, mj_deleteData};
};

/// Compiles `<mujoco><worldbody>` + worldbody + `</worldbody></mujoco>` (or a whole
/// document when `worldbody` starts with "<mujoco"). Throws std::runtime_error with
/// MuJoCo's message.
inline SensorTestScene LoadScene(const std::string& worldbody, const std::string& asset = "") {
  const std::string xml = worldbody.rfind("<mujoco", 0) == 0
                              ? worldbody
                              : "<mujoco><compiler autolimits=\"true\"/><asset>" + asset +
                                    "</asset><worldbody>" + worldbody + "</worldbody></mujoco>";
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("VFS full");
  }
  const int index = mj_findFileVFS(vfs.get(), name);
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[index]));
  char error[1000] = "";
  SensorTestScene scene;
  scene.model.reset(mj_loadXML(name, vfs.get(), error, sizeof(error)));
  mj_deleteVFS(vfs.get());
  if (!scene.model) throw std::runtime_error(std::string("MJCF: ") + error);
  scene.data.reset(mj_makeData(scene.model.get()));
  mj_kinematics(scene.model.get(), scene.data.get());
  return scene;
}

}  // namespace binpick::sim::testing
