#include "sim/sensor_raycast.h"

#include <algorithm>

namespace binpick::sim {

RayScene::RayScene(const mjModel& model, const mjData& data, RayVisibility visibility)
    : model_(model), data_(data), visibility_(std::move(visibility)) {
  for (int g : visibility_.groups) {
    if (g >= 0 && g < mjNGROUP) geomgroup_[g] = 1;
  }
  // Select the visible geoms once: group, body and alpha as in mj_ray's elimination.
  for (int i = 0; i < model_.ngeom; ++i) {
    const int group = std::clamp(model_.geom_group[i], 0, mjNGROUP - 1);
    if (!geomgroup_[group]) continue;
    const int body = model_.geom_bodyid[i];
    if (std::find(visibility_.exclude_bodies.begin(), visibility_.exclude_bodies.end(), body) !=
        visibility_.exclude_bodies.end()) {
      continue;
    }
    const int mat = model_.geom_matid[i];
    const float alpha = mat >= 0 ? model_.mat_rgba[4 * mat + 3] : model_.geom_rgba[4 * i + 3];
    if (alpha == 0.0f) continue;
    const int type = model_.geom_type[i];
    const bool always = type == mjGEOM_PLANE || type == mjGEOM_HFIELD;
    geoms_.push_back({i, always, Eigen::Vector3d::Zero(), model_.geom_rbound[i]});
  }
  Update();
}

void RayScene::Update() {
  for (GeomBound& g : geoms_) {
    g.center = Eigen::Vector3d(data_.geom_xpos[3 * g.id], data_.geom_xpos[3 * g.id + 1],
                               data_.geom_xpos[3 * g.id + 2]);
  }
}

void RayScene::Candidates(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double radius,
                          double max_distance, std::vector<int>& candidates) const {
  candidates.clear();
  for (const GeomBound& g : geoms_) {
    if (g.always) {
      candidates.push_back(g.id);
      continue;
    }
    // Distance from the sphere centre to the segment, compared with the fattened radius.
    const Eigen::Vector3d rel = g.center - origin;
    const double t = std::clamp(rel.dot(dir), 0.0, max_distance);
    const double r = g.radius + radius;
    if ((rel - t * dir).squaredNorm() <= r * r) candidates.push_back(g.id);
  }
}

double RayScene::GeomDistance(int geom, const Eigen::Vector3d& origin,
                              const Eigen::Vector3d& dir) const {
  const mjtNum pnt[3] = {origin.x(), origin.y(), origin.z()};
  const mjtNum vec[3] = {dir.x(), dir.y(), dir.z()};
  const int type = model_.geom_type[geom];
  if (type == mjGEOM_MESH) return mj_rayMesh(&model_, &data_, geom, pnt, vec);
  if (type == mjGEOM_HFIELD) return mj_rayHfield(&model_, &data_, geom, pnt, vec);
  return mju_rayGeom(data_.geom_xpos + 3 * geom, data_.geom_xmat + 9 * geom,
                     model_.geom_size + 3 * geom, pnt, vec, type);
}

RayHit RayScene::CastAmong(const std::vector<int>& candidates, const Eigen::Vector3d& origin,
                           const Eigen::Vector3d& dir, double max_distance) const {
  RayHit best;
  for (int geom : candidates) {
    const double t = GeomDistance(geom, origin, dir);
    if (t >= 0.0 && t <= max_distance && (best.geom < 0 || t < best.distance)) {
      best.distance = t;
      best.geom = geom;
    }
  }
  return best;
}

bool RayScene::AnyHitAmong(const std::vector<int>& candidates, const Eigen::Vector3d& origin,
                           const Eigen::Vector3d& dir, double max_distance) const {
  for (int geom : candidates) {
    const double t = GeomDistance(geom, origin, dir);
    if (t >= 0.0 && t <= max_distance) return true;
  }
  return false;
}

RayHit RayScene::Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                      double max_distance) const {
  Candidates(origin, dir, 0.0, max_distance, scratch_);
  return CastAmong(scratch_, origin, dir, max_distance);
}

long long RayScene::VisibleTriangleCount() const {
  long long total = 0;
  for (const GeomBound& g : geoms_) {
    if (model_.geom_type[g.id] == mjGEOM_MESH)
      total += model_.mesh_facenum[model_.geom_dataid[g.id]];
  }
  return total;
}

}  // namespace binpick::sim
