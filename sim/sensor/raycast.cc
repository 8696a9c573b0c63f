#include "sim/sensor/raycast.h"

#include <algorithm>
#include <functional>
#include <map>
#include <numeric>

namespace binpick::sim {
namespace {

// Does the segment o + t d, t in [0, tmax], meet the box [lo - r, hi + r]?
bool SegmentMeetsBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double tmax,
                     const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double r) {
  double t0 = 0.0, t1 = tmax;
  for (int a = 0; a < 3; ++a) {
    const double l = lo[a] - r, h = hi[a] + r;
    if (d[a] == 0.0) {
      if (o[a] < l || o[a] > h) return false;
      continue;
    }
    const double inv = 1.0 / d[a];
    double ta = (l - o[a]) * inv, tb = (h - o[a]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

RayScene::MeshBvh RayScene::BuildBvh(const mjModel& model, int mesh) {
  MeshBvh bvh;
  const int vert = model.mesh_vertadr[mesh];
  const int face = model.mesh_faceadr[mesh];
  const int n = model.mesh_facenum[mesh];
  auto vertex = [&](int i) {
    const float* v = model.mesh_vert + 3 * (vert + i);
    return Eigen::Vector3d(static_cast<double>(v[0]), static_cast<double>(v[1]),
                           static_cast<double>(v[2]));
  };
  for (int f = 0; f < n; ++f) {
    const int* idx = model.mesh_face + 3 * (face + f);
    bvh.a.push_back(vertex(idx[0]));
    bvh.b.push_back(vertex(idx[1]));
    bvh.c.push_back(vertex(idx[2]));
  }
  bvh.order.resize(static_cast<size_t>(n));
  std::iota(bvh.order.begin(), bvh.order.end(), 0);
  std::vector<Eigen::Vector3d> centroid(static_cast<size_t>(n));
  for (size_t f = 0; f < centroid.size(); ++f) centroid[f] = (bvh.a[f] + bvh.b[f] + bvh.c[f]) / 3.0;

  // Median split on the longest axis of the centroids' box.
  std::function<int(int, int)> build = [&](int first, int count) -> int {
    MeshBvh::Node node;
    node.lo = Eigen::Vector3d::Constant(1e300);
    node.hi = Eigen::Vector3d::Constant(-1e300);
    Eigen::Vector3d clo = node.lo, chi = node.hi;
    for (int i = first; i < first + count; ++i) {
      const size_t f = static_cast<size_t>(bvh.order[static_cast<size_t>(i)]);
      for (const Eigen::Vector3d* p : {&bvh.a[f], &bvh.b[f], &bvh.c[f]}) {
        node.lo = node.lo.cwiseMin(*p);
        node.hi = node.hi.cwiseMax(*p);
      }
      clo = clo.cwiseMin(centroid[f]);
      chi = chi.cwiseMax(centroid[f]);
    }
    const int index = static_cast<int>(bvh.nodes.size());
    bvh.nodes.push_back(node);
    constexpr int kLeaf = 4;
    if (count <= kLeaf) {
      bvh.nodes[static_cast<size_t>(index)].first = first;
      bvh.nodes[static_cast<size_t>(index)].count = count;
      return index;
    }
    int axis = 0;
    (chi - clo).maxCoeff(&axis);
    const int half = count / 2;
    std::nth_element(bvh.order.begin() + first, bvh.order.begin() + first + half,
                     bvh.order.begin() + first + count, [&](int x, int y) {
                       return centroid[static_cast<size_t>(x)][axis] <
                              centroid[static_cast<size_t>(y)][axis];
                     });
    const int left = build(first, half);
    const int right = build(first + half, count - half);
    bvh.nodes[static_cast<size_t>(index)].left = left;
    bvh.nodes[static_cast<size_t>(index)].right = right;
    return index;
  };
  if (n > 0) build(0, n);
  return bvh;
}

RayScene::RayScene(const mjModel& model, const mjData& data, RayVisibility visibility)
    : model_(model), data_(data), visibility_(std::move(visibility)) {
  for (int g : visibility_.groups) {
    if (g >= 0 && g < mjNGROUP) geomgroup_[g] = 1;
  }
  // Select the visible geoms once: group, body and alpha as in mj_ray's elimination.
  std::map<int, int> mesh_slot;  // mesh id -> index into meshes_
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
    int slot = -1;
    if (type == mjGEOM_MESH) {
      const int mesh = model_.geom_dataid[i];
      auto it = mesh_slot.find(mesh);
      if (it == mesh_slot.end()) {
        it = mesh_slot.emplace(mesh, static_cast<int>(meshes_.size())).first;
        meshes_.push_back(BuildBvh(model_, mesh));
      }
      slot = it->second;
    }
    // Half extents of the geom's box in its own frame (primitives).
    const mjtNum* size = model_.geom_size + 3 * i;
    Eigen::Vector3d half = Eigen::Vector3d::Constant(model_.geom_rbound[i]);
    switch (type) {
      case mjGEOM_BOX:
      case mjGEOM_ELLIPSOID:
        half = Eigen::Vector3d(size[0], size[1], size[2]);
        break;
      case mjGEOM_SPHERE:
        half = Eigen::Vector3d::Constant(size[0]);
        break;
      case mjGEOM_CAPSULE:
        half = Eigen::Vector3d(size[0], size[0], size[1] + size[0]);
        break;
      case mjGEOM_CYLINDER:
        half = Eigen::Vector3d(size[0], size[0], size[1]);
        break;
      default:
        break;
    }
    geoms_.push_back({i, always, slot, Eigen::Vector3d::Zero(), model_.geom_rbound[i], half});
  }
  Update();
}

void RayScene::Update() {
  for (GeomBound& g : geoms_) {
    g.center = Eigen::Vector3d(data_.geom_xpos[3 * g.id], data_.geom_xpos[3 * g.id + 1],
                               data_.geom_xpos[3 * g.id + 2]);
  }
}

void RayScene::ToLocal(int geom, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                       Eigen::Vector3d& lo, Eigen::Vector3d& ld) const {
  // geom_xmat is row-major: local = R^T (world - xpos).
  const mjtNum* r = data_.geom_xmat + 9 * geom;
  const mjtNum* p = data_.geom_xpos + 3 * geom;
  const Eigen::Vector3d rel(origin.x() - p[0], origin.y() - p[1], origin.z() - p[2]);
  for (int a = 0; a < 3; ++a) {
    lo[a] = r[a] * rel.x() + r[3 + a] * rel.y() + r[6 + a] * rel.z();
    ld[a] = r[a] * dir.x() + r[3 + a] * dir.y() + r[6 + a] * dir.z();
  }
}

void RayScene::Candidates(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double radius,
                          double max_distance, RayCandidates& candidates) const {
  candidates.Clear();
  for (const GeomBound& g : geoms_) {
    if (!g.always) {
      // Distance from the sphere centre to the segment, against the fattened radius.
      const Eigen::Vector3d rel = g.center - origin;
      const double t = std::clamp(rel.dot(dir), 0.0, max_distance);
      const double r = g.radius + radius;
      if ((rel - t * dir).squaredNorm() > r * r) continue;
    }
    const int type = model_.geom_type[g.id];
    if (type == mjGEOM_PLANE) {
      // One-sided: only a segment reaching the plane's front side from above it hits.
      Eigen::Vector3d lo, ld;
      ToLocal(g.id, origin, dir, lo, ld);
      if (std::min(lo.z(), lo.z() + max_distance * ld.z()) > radius) continue;
    } else if (g.mesh_slot < 0 && type != mjGEOM_HFIELD) {
      // Primitive: its box in its own frame (tighter than the sphere for walls and plates).
      Eigen::Vector3d lo, ld;
      ToLocal(g.id, origin, dir, lo, ld);
      if (!SegmentMeetsBox(lo, ld, max_distance, -g.half_extent, g.half_extent, radius)) continue;
    }
    if (g.mesh_slot < 0) {
      candidates.geoms.push_back(g.id);
      continue;
    }
    // Mesh: the triangles of the BVH leaves the fattened segment meets.
    const MeshBvh& bvh = meshes_[static_cast<size_t>(g.mesh_slot)];
    if (bvh.nodes.empty()) continue;
    Eigen::Vector3d lo, ld;
    ToLocal(g.id, origin, dir, lo, ld);
    const int first = static_cast<int>(candidates.triangles.size());
    stack_.clear();
    stack_.push_back(0);
    while (!stack_.empty()) {
      const MeshBvh::Node& node = bvh.nodes[static_cast<size_t>(stack_.back())];
      stack_.pop_back();
      if (!SegmentMeetsBox(lo, ld, max_distance, node.lo, node.hi, radius)) continue;
      if (node.left < 0) {
        for (int i = node.first; i < node.first + node.count; ++i) {
          candidates.triangles.push_back(bvh.order[static_cast<size_t>(i)]);
        }
      } else {
        stack_.push_back(node.left);
        stack_.push_back(node.right);
      }
    }
    const int count = static_cast<int>(candidates.triangles.size()) - first;
    if (count > 0) candidates.meshes.push_back({g.id, g.mesh_slot, first, count});
  }
}

double RayScene::MeshTriangleDistance(const MeshBvh& bvh, int triangle, const Eigen::Vector3d& o,
                                      const Eigen::Vector3d& d) const {
  // Moller-Trumbore, both faces.
  const size_t f = static_cast<size_t>(triangle);
  const Eigen::Vector3d e1 = bvh.b[f] - bvh.a[f], e2 = bvh.c[f] - bvh.a[f];
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  if (det == 0.0) return -1.0;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = o - bvh.a[f];
  const double u = s.dot(p) * inv;
  if (u < 0.0 || u > 1.0) return -1.0;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < 0.0 || u + v > 1.0) return -1.0;
  const double t = e2.dot(q) * inv;
  return t >= 0.0 ? t : -1.0;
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

RayHit RayScene::CastAmong(const RayCandidates& candidates, const Eigen::Vector3d& origin,
                           const Eigen::Vector3d& dir, double max_distance) const {
  RayHit best;
  auto consider = [&](int geom, double t) {
    if (t >= 0.0 && t <= max_distance && (best.geom < 0 || t < best.distance)) {
      best.distance = t;
      best.geom = geom;
    }
  };
  for (int geom : candidates.geoms) consider(geom, GeomDistance(geom, origin, dir));
  for (const RayCandidates::MeshTriangles& m : candidates.meshes) {
    const MeshBvh& bvh = meshes_[static_cast<size_t>(m.mesh_slot)];
    Eigen::Vector3d lo, ld;
    ToLocal(m.geom, origin, dir, lo, ld);
    for (int i = m.first; i < m.first + m.count; ++i) {
      consider(m.geom,
               MeshTriangleDistance(bvh, candidates.triangles[static_cast<size_t>(i)], lo, ld));
    }
  }
  return best;
}

bool RayScene::AnyHitAmong(const RayCandidates& candidates, const Eigen::Vector3d& origin,
                           const Eigen::Vector3d& dir, double max_distance) const {
  for (int geom : candidates.geoms) {
    const double t = GeomDistance(geom, origin, dir);
    if (t >= 0.0 && t <= max_distance) return true;
  }
  for (const RayCandidates::MeshTriangles& m : candidates.meshes) {
    const MeshBvh& bvh = meshes_[static_cast<size_t>(m.mesh_slot)];
    Eigen::Vector3d lo, ld;
    ToLocal(m.geom, origin, dir, lo, ld);
    for (int i = m.first; i < m.first + m.count; ++i) {
      const double t =
          MeshTriangleDistance(bvh, candidates.triangles[static_cast<size_t>(i)], lo, ld);
      if (t >= 0.0 && t <= max_distance) return true;
    }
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
    if (g.mesh_slot >= 0) total += model_.mesh_facenum[model_.geom_dataid[g.id]];
  }
  return total;
}

}  // namespace binpick::sim
