#include "eval/report/snapshots.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "core/checks.h"
#include "core/errors.h"
#include "core/planner/grasp.h"
#include "eval/io/output_file.h"
#include "eval/report/replay_html.h"
#include "eval/run/run_folder.h"
#include "eval/stats/summary.h"
#include "sim/render/gl_context.h"
#include "sim/pick/gripper_def.h"
#include "sim/pick/gripper_model.h"
#include "sim/render/overlays.h"

namespace binpick::eval {
namespace {

// Line thickness of the overlays in pixels (converted to metres at the view's depth).
constexpr double kLinePixels = 1.5;
constexpr double kMinLineRadius = 0.0005;

// Close-ups: field of view, and the view of the hand at the checkpoints.
constexpr double kCloseUpFovy = 30.0;
constexpr double kClosedDistance = 0.55, kClosedElevationDeg = 35.0;
constexpr double kLiftedDistance = 0.75, kLiftedElevationDeg = 30.0;

// The silhouette is drawn this far above the search's origin (the top of the part).
constexpr double kSilhouetteLift = 0.004;

sim::RenderCamera LookingAt(const Eigen::Vector3d& target, double distance, double elevation_deg,
                            double fovy_deg) {
  sim::RenderCamera c;
  const double el = elevation_deg * core::kPi / 180.0;
  c.target_W = target;
  c.eye_W = target + distance * Eigen::Vector3d(0.0, -std::cos(el), std::sin(el));
  c.up_W = Eigen::Vector3d::UnitZ();
  c.fovy_deg = fovy_deg;
  return c;
}

// Snapshots and a recording of the same trial: every call to both.
class SnapshotAndReplay : public sim::PickTrialObserver {
 public:
  SnapshotAndReplay(sim::PickTrialObserver* snapshots, sim::ReplayRecorder* replay)
      : snapshots_(snapshots), replay_(replay) {}
  void OnPile(const mjData& pile) override {
    snapshots_->OnPile(pile);
    replay_->OnPile(pile);
  }
  void OnPart(int k, const sim::SensedPart& part) override {
    snapshots_->OnPart(k, part);
    replay_->OnPart(k, part);
  }
  void OnRanked(const std::string& criterion, int k,
                const std::vector<core::Grasp>& ranked) override {
    snapshots_->OnRanked(criterion, k, ranked);
    replay_->OnRanked(criterion, k, ranked);
  }
  void OnCheckpoint(const std::string& criterion, sim::PickCheckpoint checkpoint,
                    const mjData& data) override {
    snapshots_->OnCheckpoint(criterion, checkpoint, data);
    replay_->OnCheckpoint(criterion, checkpoint, data);
  }
  sim::StepObserver* StepsOf(const std::string& criterion) override {
    return replay_->StepsOf(criterion);
  }

 private:
  sim::PickTrialObserver* snapshots_;
  sim::ReplayRecorder* replay_;
};

}  // namespace

TrialSnapshotter::TrialSnapshotter(const mjModel& model, const sim::Scenario& scenario,
                                   const SnapshotOptions& options)
    : model_(model), scenario_(scenario), options_(options) {
  gl_ = std::make_unique<sim::GlContext>();
  renderer_ = std::make_unique<sim::Renderer>(model, options.width, options.height);
}

TrialSnapshotter::~TrialSnapshotter() {
  // The renderer's GL objects belong to the context: free them while it is current.
  if (gl_) gl_->MakeCurrent();
  renderer_.reset();
  gl_.reset();
}

void TrialSnapshotter::Begin(const std::string& folder, std::uint64_t seed, std::int64_t index,
                             const std::vector<std::string>& criteria) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (!std::filesystem::is_directory(folder)) {
    throw std::runtime_error(folder + ": cannot create the snapshot folder");
  }
  folder_ = folder;
  seed_ = seed;
  index_ = index;
  criteria_ = criteria;
  pile_.reset();
  parts_.clear();
  files_.clear();
}

sim::OverlayScale TrialSnapshotter::ScaleFor(const sim::RenderCamera& camera, double z) const {
  // Metres per pixel at the overlay's depth along the view.
  const Eigen::Vector3d forward = (camera.target_W - camera.eye_W).normalized();
  const Eigen::Vector3d at(camera.target_W.x(), camera.target_W.y(), z);
  const double depth = std::max(0.05, (at - camera.eye_W).dot(forward));
  const double per_pixel =
      2.0 * depth * std::tan(0.5 * camera.fovy_deg * core::kPi / 180.0) / options_.height;
  sim::OverlayScale scale;
  scale.line_radius = std::max(kMinLineRadius, kLinePixels * per_pixel);
  return scale;
}

sim::Image TrialSnapshotter::Render(const mjData& data, const sim::RenderCamera& camera,
                                    const sim::Overlay& overlay) {
  gl_->MakeCurrent();
  sim::RenderOptions ro;
  ro.shadows = options_.shadows;
  const auto start = std::chrono::steady_clock::now();
  sim::Image image = renderer_->Render(data, camera, overlay, ro);
  render_seconds_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ++frames_;
  return image;
}

void TrialSnapshotter::Write(const std::string& name, const sim::Image& image) {
  WriteFileAtomically(folder_ + "/" + name, sim::EncodePng(image));
  files_.push_back(name);
}

void TrialSnapshotter::OnPile(const mjData& pile) {
  pile_ = sim::MakeData(model_);
  mj_copyData(pile_.get(), &model_, &pile);
  const sim::RenderCamera camera =
      options_.oblique ? *options_.oblique : sim::ObliqueBinCamera(scenario_.bin);
  Write("pile.png", Render(pile, camera, {}));
}

void TrialSnapshotter::OnPart(int k, const core::BreakpointResult& search,
                              const core::Silhouette& normalized) {
  parts_[k] = Part{search, normalized};
  if (!pile_) return;
  const sim::RenderCamera camera =
      options_.top ? *options_.top
                   : sim::TopBinCamera(scenario_.bin, static_cast<double>(options_.width) /
                                                          static_cast<double>(options_.height));
  const double z = search.origin_W.z() + kSilhouetteLift;
  const sim::OverlayScale scale = ScaleFor(camera, z);
  sim::Overlay overlay = sim::LaserPathOverlay(search, scale);
  std::vector<core::Primitive> primitives;
  if (!normalized.contours.empty()) {
    primitives = core::SegmentPrimitives(normalized, sim::ToGrasper(scenario_.gripper));
  }
  overlay.Append(sim::SilhouetteOverlay(normalized, primitives, z, scale));
  Write(k == 0 ? "top.png" : "top_part" + std::to_string(k) + ".png",
        Render(*pile_, camera, overlay));
}

void TrialSnapshotter::OnRanked(const std::string& criterion, int k,
                                const std::vector<core::Grasp>& ranked) {
  const auto part = parts_.find(k);
  if (!pile_ || part == parts_.end()) return;
  const Part& p = part->second;
  // A close-up straight down over the part: the silhouette's box and the fingers' reach.
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e9), hi = -lo;
  for (const core::Contour& c : p.normalized.contours) {
    for (const core::Vec2& q : c.points) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  }
  if (lo.x() > hi.x()) lo = hi = p.search.origin_W.head<2>();
  const double reach = 0.5 * scenario_.gripper.max_opening + scenario_.gripper.finger_thickness;
  const double aspect = static_cast<double>(options_.width) / static_cast<double>(options_.height);
  const double half =
      std::max(0.5 * (hi.y() - lo.y()), 0.5 * (hi.x() - lo.x()) / aspect) + 0.5 * reach;
  sim::RenderCamera camera;
  camera.fovy_deg = kCloseUpFovy;
  const Eigen::Vector2d mid = 0.5 * (lo + hi);
  const double top_z = p.search.origin_W.z();
  camera.target_W = Eigen::Vector3d(mid.x(), mid.y(), top_z);
  camera.eye_W = Eigen::Vector3d(mid.x(), mid.y(),
                                 top_z + scenario_.gripper.finger_depth +
                                     1.1 * half / std::tan(0.5 * kCloseUpFovy * core::kPi / 180.0));
  camera.up_W = Eigen::Vector3d::UnitY();
  // The outline over the fingers' tops, so that it shows through nothing.
  const double tip = sim::FingertipDrawHeight(p.search, scenario_.gripper);
  const double z = std::max(top_z, tip + scenario_.gripper.finger_depth) + kSilhouetteLift;
  const sim::OverlayScale scale = ScaleFor(camera, z);
  sim::Overlay overlay = sim::SilhouetteOverlay(p.normalized, {}, z, scale);
  overlay.Append(sim::GraspFingersOverlay(ranked, scenario_.gripper, tip));
  const std::string stem = "grasps_" + SnapshotFileStem(criterion);
  Write(k == 0 ? stem + ".png" : stem + "_part" + std::to_string(k) + ".png",
        Render(*pile_, camera, overlay));
}

void TrialSnapshotter::OnCheckpoint(const std::string& criterion, const std::string& name,
                                    const mjData& data) {
  const sim::GripperIds ids = sim::FindGripperIds(model_);
  const Eigen::Vector3d hand(data.xpos[3 * ids.hand_body], data.xpos[3 * ids.hand_body + 1],
                             data.xpos[3 * ids.hand_body + 2]);
  sim::RenderCamera camera;
  if (name == "placed") {
    camera = options_.table ? *options_.table : sim::TableCamera(scenario_.gripper);
  } else if (name == "lifted") {
    camera = LookingAt(hand - Eigen::Vector3d(0.0, 0.0, 0.05), kLiftedDistance, kLiftedElevationDeg,
                       45.0);
  } else {
    camera = LookingAt(hand + Eigen::Vector3d(0.0, 0.0, 0.02), kClosedDistance, kClosedElevationDeg,
                       45.0);
  }
  Write(SnapshotFileStem(name) + "_" + SnapshotFileStem(criterion) + ".png",
        Render(data, camera, {}));
}

nlohmann::ordered_json TrialSnapshotter::Finish(
    const std::map<std::string, std::string>& outcomes) {
  nlohmann::ordered_json j;
  j["seed"] = seed_;
  j["index"] = index_;
  j["criteria"] = criteria_;
  nlohmann::ordered_json o = nlohmann::ordered_json::object();
  for (const std::string& c : criteria_) {
    const auto it = outcomes.find(c);
    o[c] =
        it == outcomes.end() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(it->second);
  }
  j["outcomes"] = o;
  j["width"] = options_.width;
  j["height"] = options_.height;
  j["files"] = files_;
  WriteFileAtomically(folder_ + "/snapshot.json", j.dump(2) + "\n");
  return j;
}

std::vector<std::int64_t> SelectSnapshotTrials(const std::vector<TrialRecord>& records,
                                               std::int64_t first, int failures_per_outcome) {
  std::set<std::int64_t> indices;
  for (const TrialRecord& r : records) indices.insert(r.index);
  std::set<std::int64_t> chosen;
  for (const std::int64_t i : indices) {
    if (static_cast<std::int64_t>(chosen.size()) >= first) break;
    chosen.insert(i);
  }
  // Failures by outcome, in index order (records may come in any order).
  std::map<std::string, std::set<std::int64_t>> failures;
  for (const TrialRecord& r : records) {
    if (!r.IsSuccess()) failures[r.outcome].insert(r.index);
  }
  for (const auto& [outcome, with] : failures) {
    int taken = 0;
    for (const std::int64_t i : with) {
      if (taken >= failures_per_outcome) break;
      chosen.insert(i);
      ++taken;
    }
  }
  return {chosen.begin(), chosen.end()};
}

void SnapshotObserver::OnPile(const mjData& pile) { snapshotter_->OnPile(pile); }

void SnapshotObserver::OnPart(int k, const sim::SensedPart& part) {
  snapshotter_->OnPart(k, part.silhouette, part.normalized);
}

void SnapshotObserver::OnRanked(const std::string& criterion, int k,
                                const std::vector<core::Grasp>& ranked) {
  snapshotter_->OnRanked(criterion, k, ranked);
}

void SnapshotObserver::OnCheckpoint(const std::string& criterion, sim::PickCheckpoint checkpoint,
                                    const mjData& data) {
  snapshotter_->OnCheckpoint(criterion, sim::PickCheckpointName(checkpoint), data);
}

std::vector<sim::PickTrialResult> RenderTrial(sim::PickTrial* trial, TrialSnapshotter* snapshotter,
                                              const std::string& folder, std::uint64_t seed,
                                              std::int64_t index,
                                              const std::vector<std::string>& criteria,
                                              sim::ReplayRecorder* recorder,
                                              std::size_t* replay_bytes) {
  snapshotter->Begin(folder, seed, index, criteria);
  SnapshotObserver snapshots(snapshotter);
  if (recorder != nullptr) recorder->Begin();
  SnapshotAndReplay both(&snapshots, recorder);
  trial->set_observer(recorder != nullptr ? static_cast<sim::PickTrialObserver*>(&both)
                                          : &snapshots);
  std::vector<sim::PickTrialResult> results;
  try {
    results = trial->Run(seed, index, criteria);
  } catch (...) {
    trial->set_observer(nullptr);
    throw;
  }
  trial->set_observer(nullptr);
  if (recorder != nullptr) {
    const std::size_t bytes = WriteReplayHtml(folder + "/" + kReplayFile, recorder->replay(),
                                              results, seed, index);
    if (replay_bytes != nullptr) *replay_bytes = bytes;
    snapshotter->AddFile(kReplayFile);
  }
  std::map<std::string, std::string> outcomes;
  for (const sim::PickTrialResult& r : results)
    outcomes[r.criterion] = sim::PickOutcomeName(r.outcome);
  snapshotter->Finish(outcomes);
  return results;
}

namespace {

// What the replays found: per selected trial, each criterion's outcome and the files.
struct Replays {
  std::vector<std::map<std::string, std::string>> outcomes;
  std::vector<std::vector<std::string>> files;
};

// Replays `trials` into DIR/snapshots/: worker w renders trials w, w + T, ... of the
// selection (each trial's files depend on its replay alone); adds frames and render
// time to `result`. Rethrows the first worker's failure after all have ended.
Replays ReplayTrials(const std::string& dir, const RunInfo& info, const sim::Scenario& scenario,
                     int threads, const SnapshotOptions& options, RunSnapshotsResult* result) {
  const std::vector<std::int64_t>& trials = result->trials;
  const int workers = std::max(1, std::min<int>(threads, static_cast<int>(trials.size())));
  Replays replays{std::vector<std::map<std::string, std::string>>(trials.size()),
                  std::vector<std::vector<std::string>>(trials.size())};
  std::mutex mutex;
  std::exception_ptr failure;
  const auto work = [&](int w) {
    try {
      sim::PickTrial trial(scenario);
      if (options.setup_trial) options.setup_trial(trial);
      TrialSnapshotter snapshotter(trial.scene().model(), trial.scene().scenario(), options);
      std::unique_ptr<sim::ReplayRecorder> recorder;
      if (options.replay) recorder = std::make_unique<sim::ReplayRecorder>(trial.scene().model());
      std::size_t bytes = 0, recorded = 0;
      for (size_t i = static_cast<size_t>(w); i < trials.size(); i += static_cast<size_t>(workers)) {
        const std::int64_t index = trials[i];
        std::size_t size = 0;
        const auto results =
            RenderTrial(&trial, &snapshotter, dir + "/snapshots/" + SnapshotTrialFolder(index),
                        info.seed, index, info.criteria, recorder.get(), &size);
        bytes += size;
        recorded += recorder ? 1 : 0;
        for (const sim::PickTrialResult& r : results) {
          replays.outcomes[i][r.criterion] = sim::PickOutcomeName(r.outcome);
        }
        replays.files[i] = snapshotter.files();
      }
      std::lock_guard<std::mutex> lock(mutex);
      result->frames += snapshotter.frames();
      result->render_seconds += snapshotter.render_seconds();
      result->replay_bytes += bytes;
      result->replays += recorded;
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!failure) failure = std::current_exception();
    }
  };
  if (workers == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w) pool.emplace_back(work, w);
    for (std::thread& t : pool) t.join();
  }
  if (failure) std::rethrow_exception(failure);
  return replays;
}

// Whether trial `index`'s replayed outcomes are those of its records (error records,
// whose trial threw, match anything).
bool ReplayMatchesRecords(std::int64_t index, const std::map<std::string, std::string>& outcomes,
                          const std::vector<TrialRecord>& records) {
  for (const TrialRecord& r : records) {
    if (r.index != index) continue;
    const auto it = outcomes.find(r.criterion);
    if (r.outcome != kErrorOutcome && (it == outcomes.end() || it->second != r.outcome)) {
      return false;
    }
  }
  return true;
}

// DIR/snapshots/index.json: the trials replayed, and the check that each replay
// reproduced its record (mismatches also go to result->mismatched).
nlohmann::ordered_json SnapshotIndex(const RunInfo& info, std::int64_t first,
                                     const Replays& replays,
                                     const std::vector<TrialRecord>& records,
                                     RunSnapshotsResult* result) {
  nlohmann::ordered_json index_json;
  index_json["seed"] = info.seed;
  index_json["criteria"] = info.criteria;
  index_json["first"] = first;
  index_json["failures_per_outcome"] = kSnapshotFailuresPerOutcome;
  index_json["trials"] = nlohmann::ordered_json::array();
  for (size_t i = 0; i < result->trials.size(); ++i) {
    const std::int64_t index = result->trials[i];
    nlohmann::ordered_json t;
    t["index"] = index;
    t["folder"] = SnapshotTrialFolder(index);
    t["outcomes"] = replays.outcomes[i];
    const bool matches = ReplayMatchesRecords(index, replays.outcomes[i], records);
    t["replay_matches_record"] = matches;
    if (!matches) result->mismatched.push_back(index);
    t["files"] = replays.files[i];
    index_json["trials"].push_back(t);
  }
  return index_json;
}

}  // namespace

RunSnapshotsResult WriteRunSnapshots(const std::string& dir, std::int64_t first, int threads,
                                     const SnapshotOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const RunFolder folder(dir);
  const RunInfo info = folder.ReadInfo();
  for (const std::string& o : info.overrides) {
    if (o.rfind("--clear", 0) == 0 || o.rfind("--evaluate-all", 0) == 0) {
      throw core::InputError("--snapshots: " + o +
                             " runs do not pick as plain trials do; snapshots are for plain runs");
    }
  }
  const std::vector<TrialRecord> records = folder.ReadRecords(RunFolder::CutOff::kError);
  RunSnapshotsResult result;
  result.trials = SelectSnapshotTrials(records, first, kSnapshotFailuresPerOutcome);
  const sim::Scenario scenario = sim::ParseScenario(info.scenario, info.scenario_file);
  const Replays replays = ReplayTrials(dir, info, scenario, threads, options, &result);
  const nlohmann::ordered_json index_json = SnapshotIndex(info, first, replays, records, &result);
  if (!result.trials.empty() || std::filesystem::is_directory(dir + "/snapshots")) {
    std::filesystem::create_directories(dir + "/snapshots");
    WriteFileAtomically(dir + "/snapshots/index.json", index_json.dump(2) + "\n");
  }
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace binpick::eval
