// Names of the snapshot files of a trial (eval/snapshots.h writes them, eval/report.h
// links them): DIR/snapshots/<SnapshotTrialFolder(index)>/<view>[_<SnapshotFileStem(
// criterion)>].png.
#pragma once

#include <cstdint>
#include <string>

namespace binpick::eval {

/// Folder of trial `index`'s snapshots inside DIR/snapshots: "trial_000012".
std::string SnapshotTrialFolder(std::int64_t index);
/// `name` with every character but letters, digits, '-' and '_' replaced by '_'.
std::string SnapshotFileStem(const std::string& name);

}  // namespace binpick::eval
