// RAII handles for MuJoCo objects, and the one place that turns MuJoCo's error and
// warning callbacks into C++ exceptions and recorded warnings.
//
// MuJoCo's default handlers print and exit the process. Every binpick entry point into
// MuJoCo goes through the functions here (or calls InstallMujocoHandlers() first), so an
// error becomes a MujocoError and a warning is recorded for the calling thread.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace binpick::sim {

/// A MuJoCo error (mju_error) or a model that fails to compile. Not a user error by
/// itself; callers that know the cause was user input rethrow as core::InputError.
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
/// Owning handles. An mjModel is shared read-only between threads; one mjData per thread.
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

/// Installs the error and warning handlers (idempotent, thread-safe). The error handler
/// throws MujocoError; the warning handler appends the message to the calling thread's
/// warning list (see TakeMujocoWarnings).
void InstallMujocoHandlers();

/// Returns and clears the MuJoCo warnings recorded on the calling thread.
std::vector<std::string> TakeMujocoWarnings();

/// A file placed into MuJoCo's virtual file system next to the model text.
struct VirtualFile {
  std::string name;     ///< file name as referenced from the MJCF (no directories).
  std::string content;  ///< bytes.
};

/// Compiles MJCF text (and the files it references) from memory. Throws MujocoError with
/// MuJoCo's compile message on failure, and also when compiling produced any warning.
ModelPtr CompileMjcf(const std::string& xml, const std::vector<VirtualFile>& files = {});

/// A fresh mjData for `model` (mj_makeData). Throws MujocoError if allocation fails.
DataPtr MakeData(const mjModel& model);

/// mj_copyData without the parts of `src` no computation reads: the arrays sized by
/// njmax or nconmax are copied up to the rows in use (nefc constraints, ncon contacts)
/// and the solver's scratch stack is not copied. What a step computes from `dst` is
/// bit-identical to what it computes after mj_copyData; a heap's mjData is mostly the
/// dual solver's njmax x njmax matrix, which the Newton solver leaves untouched, so this
/// moves a few hundred kilobytes instead of tens of megabytes. Both were made for
/// models of equal sizes; throws MujocoError otherwise.
void CopyDataInUse(const mjModel& model, const mjData& src, mjData* dst);

/// Empty when `data` has recorded no warning (buffer overflow, bad qacc, singular
/// inertia, ...); otherwise one line describing each kind of warning with its count and
/// the setting to change.
std::string DescribeDataWarnings(const mjData& data);

/// MuJoCo's version string, e.g. "2.2.2".
std::string MujocoVersion();

}  // namespace binpick::sim
