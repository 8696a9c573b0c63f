// The source tree's data folders (models/, scenarios/) and the built-in models in models/.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/errors.h"
#include "sim/scene/workpiece.h"

namespace binpick::sim {

namespace fs = std::filesystem;

std::string FindDataDir(const std::string& sub) {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("BINPICK_SOURCE_DIR"); env != nullptr && *env != '\0') {
    candidates.push_back(fs::path(env) / sub);
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path() / ".." / sub);
    candidates.push_back(exe.parent_path() / ".." / ".." / sub);
    candidates.push_back(exe.parent_path() / ".." / "share" / "binpick" / sub);
  }
#ifdef BINPICK_SOURCE_DIR
  candidates.push_back(fs::path(BINPICK_SOURCE_DIR) / sub);
#endif
  candidates.push_back(fs::current_path(ec) / sub);
  for (const fs::path& c : candidates) {
    if (fs::is_directory(c, ec)) return fs::weakly_canonical(c, ec).string();
  }
  return "";
}

std::string ModelsDir() {
  if (const char* env = std::getenv("BINPICK_MODELS_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  const std::string dir = FindDataDir("models");
  core::ThrowUnless(
      !dir.empty(),
      "cannot find the models/ folder: set BINPICK_SOURCE_DIR to the binpick source tree");
  return dir;
}

std::vector<std::string> BuiltinModelNames() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(ModelsDir(), ec)) {
    if (entry.path().extension() == ".obj") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string BuiltinModelPath(const std::string& name) {
  const std::vector<std::string> names = BuiltinModelNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw core::InputError("unknown model '" + name + "' (built-in models: " + list + ")");
  }
  return (fs::path(ModelsDir()) / (name + ".obj")).string();
}

}  // namespace binpick::sim
