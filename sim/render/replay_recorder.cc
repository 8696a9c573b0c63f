#include "sim/render/replay_recorder.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "sim/scene/mujoco_handles.h"

namespace binpick::sim {

// Samples one timeline: a frame at every 1/fps of simulated time and at each phase's
// first step, so that no phase goes without a frame.
class ReplayRecorder::Track : public StepObserver {
 public:
  Track(ReplayTrack* out, const std::vector<int>* moving, double fps)
      : out_(out), moving_(moving), period_(1.0 / fps) {}

  void OnPhase(const char* phase) override {
    out_->phases.emplace_back(phase, out_->frames());
    force_ = true;
  }

  void OnStep(const mjModel& model, const mjData& data) override {
    time_ += model.opt.timestep;
    if (!force_ && time_ + 1e-9 < next_) return;
    force_ = false;
    next_ = time_ + period_;
    out_->times.push_back(static_cast<float>(time_));
    for (const int b : *moving_) {
      for (int k = 0; k < 3; ++k) out_->poses.push_back(static_cast<float>(data.xpos[3 * b + k]));
      for (int k = 0; k < 4; ++k) out_->poses.push_back(static_cast<float>(data.xquat[4 * b + k]));
    }
  }

 private:
  ReplayTrack* out_;
  const std::vector<int>* moving_;
  double period_;
  double time_ = 0.0;
  double next_ = 0.0;
  bool force_ = false;
};

namespace {

template <size_t N, typename T>
std::array<float, N> Floats(const T* v) {
  std::array<float, N> out{};
  for (size_t i = 0; i < N; ++i) out[i] = static_cast<float>(v[i]);
  return out;
}

ReplayMesh MeshOf(const mjModel& m, int id) {
  ReplayMesh mesh;
  const int v0 = m.mesh_vertadr[id], nv = m.mesh_vertnum[id];
  const int f0 = m.mesh_faceadr[id], nf = m.mesh_facenum[id];
  mesh.vertices.assign(m.mesh_vert + 3 * v0, m.mesh_vert + 3 * (v0 + nv));
  for (int i = 3 * f0; i < 3 * (f0 + nf); ++i) {
    mesh.faces.push_back(static_cast<std::uint32_t>(m.mesh_face[i]));
  }
  return mesh;
}

}  // namespace

ReplayMesh SimplifyMesh(const ReplayMesh& mesh, int max_faces) {
  if (static_cast<int>(mesh.faces.size() / 3) <= max_faces || mesh.vertices.empty()) return mesh;
  std::array<float, 3> lo{}, hi{};
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = mesh.vertices[static_cast<size_t>(k)];
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], mesh.vertices[i]);
    hi[i % 3] = std::max(hi[i % 3], mesh.vertices[i]);
  }
  ReplayMesh out;
  // Coarser grids until few enough faces survive (a 2-cell grid always does).
  for (int cells = 256; cells >= 2; cells /= 2) {
    out = ReplayMesh();
    std::unordered_map<std::int64_t, std::uint32_t> cell_of;
    std::vector<std::uint32_t> remap(mesh.vertices.size() / 3);
    std::vector<float> count;
    for (size_t v = 0; v < remap.size(); ++v) {
      std::int64_t key = 0;
      for (int k = 0; k < 3; ++k) {
        const float extent = std::max(hi[k] - lo[k], 1e-9f);
        const auto c = static_cast<std::int64_t>(
            std::min<float>(static_cast<float>(cells - 1),
                            (mesh.vertices[3 * v + static_cast<size_t>(k)] - lo[k]) / extent *
                                static_cast<float>(cells)));
        key = key * cells + c;
      }
      const auto [it, fresh] = cell_of.emplace(key, static_cast<std::uint32_t>(count.size()));
      if (fresh) {
        count.push_back(0.0f);
        out.vertices.insert(out.vertices.end(), {0.0f, 0.0f, 0.0f});
      }
      remap[v] = it->second;
      count[it->second] += 1.0f;
      for (int k = 0; k < 3; ++k) {
        out.vertices[3 * it->second + static_cast<size_t>(k)] +=
            mesh.vertices[3 * v + static_cast<size_t>(k)];
      }
    }
    for (size_t v = 0; v < count.size(); ++v) {
      for (size_t k = 0; k < 3; ++k) out.vertices[3 * v + k] /= count[v];
    }
    for (size_t f = 0; f + 2 < mesh.faces.size(); f += 3) {
      const std::uint32_t a = remap[mesh.faces[f]], b = remap[mesh.faces[f + 1]],
                          c = remap[mesh.faces[f + 2]];
      if (a != b && b != c && a != c) out.faces.insert(out.faces.end(), {a, b, c});
    }
    if (static_cast<int>(out.faces.size() / 3) <= max_faces) break;
  }
  return out;
}

ReplayScene ReplaySceneOf(const mjModel& m, std::vector<int>* moving) {
  ReplayScene scene;
  moving->clear();
  std::vector<int> index(static_cast<size_t>(m.nbody), -1);
  for (int b = 1; b < m.nbody; ++b) {
    if (m.body_weldid[b] == 0 && m.body_mocapid[b] < 0) continue;
    index[static_cast<size_t>(b)] = static_cast<int>(moving->size());
    moving->push_back(b);
    const char* name = mj_id2name(&m, mjOBJ_BODY, b);
    scene.bodies.push_back(name != nullptr ? name : "body" + std::to_string(b));
  }
  // Static geoms in the world frame: the model's rest state places them.
  DataPtr rest = MakeData(m);
  mj_kinematics(&m, rest.get());
  std::vector<int> mesh_index(static_cast<size_t>(m.nmesh), -1);
  for (int g = 0; g < m.ngeom; ++g) {
    ReplayGeom geom;
    geom.body = index[static_cast<size_t>(m.geom_bodyid[g])];
    geom.type = m.geom_type[g];
    geom.group = m.geom_group[g];
    geom.size = Floats<3>(m.geom_size + 3 * g);
    const int mat = m.geom_matid[g];
    geom.rgba = Floats<4>(mat >= 0 ? m.mat_rgba + 4 * mat : m.geom_rgba + 4 * g);
    if (geom.body >= 0) {
      geom.pos = Floats<3>(m.geom_pos + 3 * g);
      geom.quat = Floats<4>(m.geom_quat + 4 * g);
    } else {
      mjtNum q[4];
      mju_mat2Quat(q, rest->geom_xmat + 9 * g);
      geom.pos = Floats<3>(rest->geom_xpos + 3 * g);
      geom.quat = Floats<4>(q);
    }
    if (geom.type == mjGEOM_MESH) {
      const int id = m.geom_dataid[g];
      int& slot = mesh_index[static_cast<size_t>(id)];
      if (slot < 0) {
        slot = static_cast<int>(scene.meshes.size());
        scene.meshes.push_back(SimplifyMesh(MeshOf(m, id), kReplayMaxMeshFaces));
      }
      geom.mesh = slot;
    }
    scene.geoms.push_back(geom);
  }
  return scene;
}

ReplayRecorder::ReplayRecorder(const mjModel& model, double fps) : model_(model) {
  if (!(fps > 0.0 && fps <= 1000.0)) {
    throw std::invalid_argument("replay: fps must be in (0, 1000], got " + std::to_string(fps));
  }
  replay_.fps = fps;
  replay_.scene = ReplaySceneOf(model_, &moving_);
}

ReplayRecorder::~ReplayRecorder() = default;

void ReplayRecorder::Begin() {
  ReplayScene scene = std::move(replay_.scene);
  const double fps = replay_.fps;
  replay_ = Replay();
  replay_.scene = std::move(scene);
  replay_.fps = fps;
  tracks_.clear();
}

void ReplayRecorder::OnPart(int k, const SensedPart& part) {
  ReplayPart out;
  out.k = k;
  for (const core::MeasurementRecord& m : part.silhouette.trace) {
    if (!m.p_WS) {
      ++out.misses;
      continue;
    }
    for (int i = 0; i < 3; ++i) out.points.push_back(static_cast<float>((*m.p_WS)[i]));
    out.kinds.push_back(static_cast<std::uint8_t>(m.kind));
  }
  out.sensor_time = part.sensor_time;
  out.top_z = part.silhouette.origin_W.z();
  out.silhouette = part.normalized;
  replay_.parts.push_back(std::move(out));
}

void ReplayRecorder::OnRanked(const std::string& criterion, int k,
                              const std::vector<core::Grasp>& ranked) {
  const size_t n = std::min(ranked.size(), kMaxGrasps);
  replay_.ranked[criterion].emplace_back(
      k, std::vector<core::Grasp>(ranked.begin(), ranked.begin() + static_cast<long>(n)));
}

StepObserver* ReplayRecorder::StepsOf(const std::string& criterion) {
  auto& track = tracks_[criterion];
  if (!track) {
    ReplayTrack* out = criterion.empty() ? &replay_.pile : &replay_.picks[criterion];
    track = std::make_unique<Track>(out, &moving_, replay_.fps);
  }
  return track.get();
}

}  // namespace binpick::sim
