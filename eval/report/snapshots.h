// Off-screen snapshots of pick trials: the views of one trial rendered into a folder
// (TrialSnapshotter, used by `binpick render` and by `binpick trials --snapshots K`), the
// policy of which trials of a run get snapshots (SelectSnapshotTrials), and the replay
// that renders them after the run (WriteRunSnapshots).
//
// Files of one trial's folder (criterion names with characters other than letters,
// digits, '-' and '_' replaced by '_'):
//   pile.png               the settled pile, oblique view of the bin, no overlay
//   top.png                top view of the bin: laser path, silhouette, primitives
//                          (top_part<k>.png for the k-th further part a pick searched)
//   grasps_<C>.png         close-up top view of the part: the three best grasps of
//                          criterion C as translucent fingers, over the silhouette
//                          (grasps_<C>_part<k>.png for further parts)
//   closed_<C>.png         the grip closed (oblique, at the hand)
//   lifted_<C>.png         after lift and hold (oblique, at the hand)
//   placed_<C>.png         the end, on the table (the table camera)
//   snapshot.json          what was rendered: seed, index, criteria, outcomes, files
// Views are rendered as the trial reaches them; a pick that ends early has fewer.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/silhouette/breakpoint_follower.h"
#include "core/planner/grasp.h"
#include "core/geometry/silhouette.h"
#include "eval/report/snapshots_layout.h"
#include "eval/io/trial_record.h"
#include "sim/scene/mujoco_handles.h"
#include "sim/pick/pick_trial.h"
#include "sim/render/overlays.h"
#include "sim/render/renderer.h"
#include "sim/render/replay_recorder.h"
#include "sim/scene/scenario.h"

namespace binpick::sim {
class GlContext;
}

namespace binpick::eval {

/// Picture size and cameras. Unset cameras: the defaults of sim/renderer.h (top of the
/// bin, oblique, table) and close-ups aimed from the trial's own data.
struct SnapshotOptions {
  int width = 1280;
  int height = 960;
  bool shadows = false;
  std::optional<sim::RenderCamera> top, oblique, table;
  /// Also record each trial and write its 3D replay (replay.html, eval/report/replay_html.h).
  bool replay = false;
  /// WriteRunSnapshots: prepares each replaying PickTrial (adds a run's in-process grasp
  /// sources, see eval/run/pick_trial_worker.h). Empty: nothing to do.
  std::function<void(sim::PickTrial&)> setup_trial;
};

/// Renders the views of trials of one scene into folders. Owns an off-screen GL context
/// and a renderer: construct, use and destroy it on one thread. Reusable: Begin() starts
/// the next trial's folder.
class TrialSnapshotter {
 public:
  /// `model` (the pick trial's scene model) and `scenario` must outlive the snapshotter.
  /// Throws sim::RenderError if no GL context can be made, core::InputError for a bad
  /// size.
  TrialSnapshotter(const mjModel& model, const sim::Scenario& scenario,
                   const SnapshotOptions& options);
  ~TrialSnapshotter();

  /// Next trial: files go to `folder` (created with its parents).
  void Begin(const std::string& folder, std::uint64_t seed, std::int64_t index,
             const std::vector<std::string>& criteria);
  /// The settled pile (before sensing): pile.png, and kept for the later views.
  void OnPile(const mjData& pile);
  /// Part k of the pick was sensed: top.png (top_part<k>.png).
  void OnPart(int k, const core::BreakpointResult& search, const core::Silhouette& normalized);
  /// Criterion `criterion` ranked part k's grasps, best first: grasps_<C>.png.
  void OnRanked(const std::string& criterion, int k, const std::vector<core::Grasp>& ranked);
  /// A checkpoint of criterion's pick ("closed", "lifted", "placed"): <name>_<C>.png.
  void OnCheckpoint(const std::string& criterion, const std::string& name, const mjData& data);
  /// Writes snapshot.json with `outcomes` (criterion -> outcome name) and the files
  /// written since Begin(); returns its content.
  nlohmann::ordered_json Finish(const std::map<std::string, std::string>& outcomes);

  /// Files written since Begin() (names inside the folder), in order.
  const std::vector<std::string>& files() const { return files_; }
  /// Lists a file written into the folder by someone else (the replay).
  void AddFile(const std::string& name) { files_.push_back(name); }
  const SnapshotOptions& options() const { return options_; }
  /// Wall-clock seconds spent rendering (GL and read-back) since construction, and the
  /// number of frames.
  double render_seconds() const { return render_seconds_; }
  int frames() const { return frames_; }

 private:
  void Write(const std::string& name, const sim::Image& image);
  sim::Image Render(const mjData& data, const sim::RenderCamera& camera,
                    const sim::Overlay& overlay);
  sim::OverlayScale ScaleFor(const sim::RenderCamera& camera, double z) const;

  const mjModel& model_;
  const sim::Scenario& scenario_;
  SnapshotOptions options_;
  std::unique_ptr<sim::GlContext> gl_;
  std::unique_ptr<sim::Renderer> renderer_;
  std::string folder_;
  std::uint64_t seed_ = 0;
  std::int64_t index_ = 0;
  std::vector<std::string> criteria_;
  sim::DataPtr pile_;
  struct Part {
    core::BreakpointResult search;
    core::Silhouette normalized;
  };
  std::map<int, Part> parts_;
  std::vector<std::string> files_;
  double render_seconds_ = 0.0;
  int frames_ = 0;
};

/// Which trials of a run get snapshots: the first `first` trial indices present, and for
/// every failure outcome (any outcome but success, of any criterion) the first
/// `failures_per_outcome` indices with it, in index order. Decided from the records
/// alone, so the same at any thread count, shard split or resume. Sorted, unique.
std::vector<std::int64_t> SelectSnapshotTrials(const std::vector<TrialRecord>& records,
                                               std::int64_t first, int failures_per_outcome);

/// Failures kept per outcome by `--snapshots K`.
inline constexpr int kSnapshotFailuresPerOutcome = 2;

/// A sim::PickTrialObserver that hands every view of a trial to a TrialSnapshotter.
class SnapshotObserver : public sim::PickTrialObserver {
 public:
  explicit SnapshotObserver(TrialSnapshotter* snapshotter) : snapshotter_(snapshotter) {}
  void OnPile(const mjData& pile) override;
  void OnPart(int k, const sim::SensedPart& part) override;
  void OnRanked(const std::string& criterion, int k,
                const std::vector<core::Grasp>& ranked) override;
  void OnCheckpoint(const std::string& criterion, sim::PickCheckpoint checkpoint,
                    const mjData& data) override;

 private:
  TrialSnapshotter* snapshotter_;
};

/// Trial `index` of a run with master `seed` and `criteria` (in the run's order: criterion
/// c's landing checks use stream 100 + c) replayed on `trial` with every view rendered
/// into `folder`; returns the results (the same as PickTrial::Run's without snapshots).
/// With `recorder` (on trial->scene().model()), the trial is recorded too and its replay
/// written to folder/replay.html; `replay_bytes`, if set, receives its size.
std::vector<sim::PickTrialResult> RenderTrial(sim::PickTrial* trial, TrialSnapshotter* snapshotter,
                                              const std::string& folder, std::uint64_t seed,
                                              std::int64_t index,
                                              const std::vector<std::string>& criteria,
                                              sim::ReplayRecorder* recorder = nullptr,
                                              std::size_t* replay_bytes = nullptr);

/// What WriteRunSnapshots did.
struct RunSnapshotsResult {
  std::vector<std::int64_t> trials;  ///< indices rendered, increasing.
  int frames = 0;
  double render_seconds = 0.0;  ///< wall-clock rendering time (GL and read-back).
  double wall_seconds = 0.0;    ///< the whole replay.
  std::size_t replay_bytes = 0;  ///< total size of the replay.html files (options.replay).
  std::size_t replays = 0;       ///< how many were written.
  /// Indices whose replayed outcome differs from the record's (should be none: a trial
  /// depends on (seed, index) alone); listed in DIR/snapshots/index.json too.
  std::vector<std::int64_t> mismatched;
};

/// `binpick trials --snapshots K`, after the run: reads DIR/run.json and DIR/trials.jsonl,
/// selects SelectSnapshotTrials(records, first, kSnapshotFailuresPerOutcome), replays each
/// of those trials (`threads` PickTrials, one GL context each) and writes its views into
/// DIR/snapshots/trial_NNNNNN/, then DIR/snapshots/index.json (the trials, their
/// outcomes and files). The files depend on the records alone, not on `threads`.
/// Throws core::InputError for runs that are not plain trials (--clear, --evaluate-all:
/// their picks are not PickTrial::Run's) or a missing/malformed run folder.
RunSnapshotsResult WriteRunSnapshots(const std::string& dir, std::int64_t first, int threads,
                                     const SnapshotOptions& options = {});

}  // namespace binpick::eval
