#include "sim/sensor/study_scenes.h"

#include <algorithm>
#include <stdexcept>

namespace binpick::sim {

SensorScene CompileSensorScene(const std::string& xml) {
  // mj_loadXML reports compile errors through `error` (not mju_error).
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "sensor_scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("sensor scene: MuJoCo VFS full");
  }
  std::copy(xml.begin(), xml.end(),
            static_cast<char*>(vfs->filedata[mj_findFileVFS(vfs.get(), name)]));
  char error[1000] = "";
  SensorScene scene;
  scene.model.reset(mj_loadXML(name, vfs.get(), error, sizeof(error)));
  mj_deleteVFS(vfs.get());
  if (!scene.model) throw std::runtime_error(std::string("sensor scene: ") + error);
  scene.data.reset(mj_makeData(scene.model.get()));
  if (!scene.data) throw std::runtime_error("sensor scene: mj_makeData failed");
  mj_kinematics(scene.model.get(), scene.data.get());
  return scene;
}

}  // namespace binpick::sim
