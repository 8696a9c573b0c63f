#include "sim/scene/mujoco_handles.h"

#include <mujoco/mjxmacro.h>

#include <cstddef>
#include <cstring>
#include <mutex>

namespace binpick::sim {
namespace {

// Warnings are recorded per thread: MuJoCo's callbacks are process-wide, but every
// mjData lives on one thread at a time.
thread_local std::vector<std::string> tls_warnings;

void OnMujocoError(const char* message) {
  // MuJoCo expects the handler not to return; throwing unwinds through its C frames
  // (built with unwind tables on this platform, as MuJoCo's own Python bindings rely on).
  throw MujocoError(std::string("MuJoCo error: ") + message);
}

void OnMujocoWarning(const char* message) { tls_warnings.emplace_back(message); }

struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = OnMujocoError;
    mju_user_warning = OnMujocoWarning;
  });
}

std::vector<std::string> TakeMujocoWarnings() {
  std::vector<std::string> out;
  out.swap(tls_warnings);
  return out;
}

ModelPtr CompileMjcf(const std::string& xml, const std::vector<VirtualFile>& files) {
  InstallMujocoHandlers();
  TakeMujocoWarnings();
  // An mjVFS is about 2 MB: keep it on the heap.
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const std::string model_name = "binpick_model.xml";
  auto add = [&](const std::string& name, const std::string& content) {
    const int status =
        mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(content.size()));
    if (status != 0) {
      throw MujocoError("cannot add '" + name + "' to MuJoCo's virtual file system (status " +
                        std::to_string(status) + ")");
    }
    const int index = mj_findFileVFS(vfs.get(), name.c_str());
    std::memcpy(vfs->filedata[index], content.data(), content.size());
  };
  add(model_name, xml);
  for (const VirtualFile& file : files) add(file.name, file.content);

  char error[1024] = {0};
  ModelPtr model(mj_loadXML(model_name.c_str(), vfs.get(), error, sizeof(error)));
  std::vector<std::string> warnings = TakeMujocoWarnings();
  if (!model) throw MujocoError(std::string("MuJoCo cannot compile the model: ") + error);
  if (error[0] != '\0') warnings.emplace_back(error);
  if (!warnings.empty()) {
    throw MujocoError("MuJoCo warned while compiling the model: " + warnings.front());
  }
  return model;
}

DataPtr MakeData(const mjModel& model) {
  InstallMujocoHandlers();
  DataPtr data(mj_makeData(&model));
  if (!data) throw MujocoError("mj_makeData failed (out of memory?)");
  return data;
}

namespace {

// Rows of an mjData array of `rows_field` rows (a field of the model) that hold values.
int RowsInUse(const mjModel& m, const mjData& d, const int* rows_field) {
  if (rows_field == &m.njmax) return d.nefc;
  if (rows_field == &m.nconmax) return d.ncon;
  return *rows_field;
}

template <typename T>
void CopyRows(T* dst, const T* src, int rows, int columns) {
  if (rows <= 0 || columns <= 0) return;
  std::memcpy(dst, src, sizeof(T) * static_cast<size_t>(rows) * static_cast<size_t>(columns));
}

}  // namespace

void CopyDataInUse(const mjModel& model, const mjData& src, mjData* dst) {
  if (src.nbuffer != dst->nbuffer || src.nstack != dst->nstack) {
    throw MujocoError("CopyDataInUse: the two mjData were made for models of different sizes");
  }
  // The info header (sizes, counters, warnings, time) precedes the buffer pointers.
  std::memcpy(static_cast<void*>(dst), &src, offsetof(mjData, buffer));
  const mjModel* m = &model;
  MJDATA_POINTERS_PREAMBLE(m)
#define X(type, name, nr, nc) CopyRows(dst->name, src.name, RowsInUse(model, src, &model.nr), nc);
  MJDATA_POINTERS
#undef X
}

std::string DescribeDataWarnings(const mjData& data) {
  static const char* const kAdvice[mjNWARNING] = {
      "a body has (near) singular inertia",          "contact buffer full: raise physics.nconmax",
      "constraint buffer full: raise physics.njmax", "visual geom buffer full",
      "bad number in qpos (simulation unstable)",    "bad number in qvel (simulation unstable)",
      "bad number in qacc (simulation unstable)",    "bad number in ctrl",
  };
  std::string out;
  for (int i = 0; i < mjNWARNING; ++i) {
    if (data.warning[i].number == 0) continue;
    if (!out.empty()) out += "; ";
    out += std::string(kAdvice[i]) + " (" + std::to_string(data.warning[i].number) +
           " times, last info " + std::to_string(data.warning[i].lastinfo) + ")";
  }
  return out;
}

std::string MujocoVersion() { return mj_versionString(); }

}  // namespace binpick::sim
