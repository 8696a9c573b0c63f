#include "sim/sensor/depth_camera.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/silhouette/heightmap.h"
#include "sim/scene/scene.h"
#include "sim/sensor/raycast.h"

namespace binpick::sim {
namespace {

constexpr int kTile = 8;  // pixels per side of a broad-phase tile

// Independent 64-bit draw number `index` of stream `stream` of `seed`.
std::uint64_t Draw(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  return core::SplitMix64(core::SplitMix64(seed ^ (stream * 0xD1B54A32D192ED03ULL)) +
                          index * 0x9E3779B97F4A7C15ULL);
}

// Uniform in (0, 1) from 64 bits (never 0: a log follows).
double OpenUnit(std::uint64_t bits) { return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53; }

// Standard normal from two draws (Box-Muller).
double Normal(std::uint64_t a, std::uint64_t b) {
  return std::sqrt(-2.0 * std::log(OpenUnit(a))) *
         std::cos(2.0 * 3.14159265358979323846 * OpenUnit(b));
}

// Gamma(shape, 1 / shape) (mean 1) by Marsaglia and Tsang, shape >= 1.
double GammaMeanOne(double shape, std::uint64_t seed) {
  const double d = shape - 1.0 / 3.0;
  const double c = 1.0 / std::sqrt(9.0 * d);
  for (std::uint64_t k = 0;; k += 3) {
    const double x = Normal(Draw(seed, 1, k), Draw(seed, 1, k + 1));
    const double v = std::pow(1.0 + c * x, 3.0);
    if (v <= 0.0) continue;
    const double u = OpenUnit(Draw(seed, 1, k + 2));
    if (std::log(u) < 0.5 * x * x + d - d * v + d * std::log(v)) return d * v / shape;
  }
}

enum Stream : std::uint64_t { kGamma = 1, kCorrelated = 2, kPixel = 3, kEdge = 4 };

std::uint64_t PixelIndex(int w, int u, int v) {
  return static_cast<std::uint64_t>(v) * static_cast<std::uint64_t>(w) +
         static_cast<std::uint64_t>(u);
}

// The surface tangent at pixel (u, v) (point p at depth z) along the image axis (da, db),
// from the steps to both neighbours; sets *edge at a depth edge. Steps beyond
// edge_threshold are a depth edge, unless both go the same way and are alike (within 3x):
// a steep surface, whose tangent is the central difference.
Eigen::Vector3d SurfaceTangent(const core::DepthImage& ideal, const DepthNoiseDef& noise, int u,
                               int v, double z, const Eigen::Vector3d& p, int da, int db,
                               bool* edge) {
  const int a0 = u - da, b0 = v - db, a1 = u + da, b1 = v + db;
  const bool has0 = ideal.Inside(a0, b0), has1 = ideal.Inside(a1, b1);
  const double z0 = has0 ? ideal.At(a0, b0) : 0.0, z1 = has1 ? ideal.At(a1, b1) : 0.0;
  if ((has0 && z0 <= 0.0) || (has1 && z1 <= 0.0)) *edge = true;  // next to a hole
  const bool ok0 = has0 && z0 > 0.0, ok1 = has1 && z1 > 0.0;
  const double s0 = z - z0, s1 = z1 - z;
  const double t = noise.edge_threshold;
  if (ok0 && ok1 && (std::abs(s0) > t || std::abs(s1) > t)) {
    const double lo = std::min(std::abs(s0), std::abs(s1)),
                 hi = std::max(std::abs(s0), std::abs(s1));
    if (s0 * s1 > 0.0 && hi <= 3.0 * lo) return ideal.PointC(a1, b1, z1) - ideal.PointC(a0, b0, z0);
    *edge = true;
  } else if ((ok0 && std::abs(s0) > t) || (ok1 && std::abs(s1) > t)) {
    *edge = true;
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  if (ok0 && std::abs(s0) <= t) sum += p - ideal.PointC(a0, b0, z0);
  if (ok1 && std::abs(s1) <= t) sum += ideal.PointC(a1, b1, z1) - p;
  return sum;
}

// Returns lost, by cause.
struct DropCounts {
  int incidence = 0, edges = 0;
};

// Where the sensor loses the return (1): grazing incidence (normals from the noise-free
// neighbours on the same surface) and, with probability edge_dropout, depth edges.
std::vector<char> DropoutMask(const DepthNoiseDef& noise, std::uint64_t seed,
                              const core::DepthImage& ideal, DropCounts* counts) {
  const int w = ideal.width(), h = ideal.height();
  const double cos_max = std::cos(noise.max_incidence);
  std::vector<char> drop(ideal.depth.size(), 0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const double z = ideal.At(u, v);
      if (z <= 0.0) continue;
      const Eigen::Vector3d p = ideal.PointC(u, v, z);
      bool edge = false;
      const Eigen::Vector3d tu = SurfaceTangent(ideal, noise, u, v, z, p, 1, 0, &edge);
      const Eigen::Vector3d tv = SurfaceTangent(ideal, noise, u, v, z, p, 0, 1, &edge);
      const Eigen::Vector3d n = tu.cross(tv);
      if (noise.max_incidence < 1.5707963267948966 && n.norm() > 0.0) {
        const double c = std::abs(n.normalized().dot(p.normalized()));
        if (c < cos_max) {
          drop[PixelIndex(w, u, v)] = 1;
          ++counts->incidence;
          continue;
        }
      }
      if (edge && noise.edge_dropout > 0.0 &&
          core::UnitDouble(Draw(seed, kEdge, PixelIndex(w, u, v))) < noise.edge_dropout) {
        drop[PixelIndex(w, u, v)] = 1;
        ++counts->edges;
      }
    }
  }
  return drop;
}

// Gaussian nodes of std correlated_sigma every `cell` pixels (gw x gh), or none.
std::vector<double> CorrelatedGrid(const DepthNoiseDef& noise, std::uint64_t seed, int gw, int gh) {
  std::vector<double> grid;
  if (noise.correlated_sigma > 0.0) {
    grid.resize(static_cast<size_t>(gw) * static_cast<size_t>(gh));
    for (size_t i = 0; i < grid.size(); ++i) {
      grid[i] = noise.correlated_sigma *
                Normal(Draw(seed, kCorrelated, 2 * i), Draw(seed, kCorrelated, 2 * i + 1));
    }
  }
  return grid;
}

// Depth noise on the kept pixels: z * g + correlated (bilinear in the grid) + per pixel.
void AddDepthNoise(const DepthNoiseDef& noise, std::uint64_t seed, double g,
                   const std::vector<char>& drop, core::DepthImage* image) {
  core::DepthImage& im = *image;
  const int w = im.width(), h = im.height();
  const int cell = noise.correlated_cell;
  const int gw = w / cell + 2, gh = h / cell + 2;
  const std::vector<double> grid = CorrelatedGrid(noise, seed, gw, gh);
  const auto node = [&](int i, int j) {
    return grid[static_cast<size_t>(j) * static_cast<size_t>(gw) + static_cast<size_t>(i)];
  };
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      double& z = im.At(u, v);
      if (z <= 0.0) continue;
      if (drop[PixelIndex(w, u, v)]) {
        z = 0.0;
        continue;
      }
      double out = z * g;
      if (!grid.empty()) {
        const double gu = static_cast<double>(u) / cell, gv = static_cast<double>(v) / cell;
        const int i0 = static_cast<int>(gu), j0 = static_cast<int>(gv);
        const double fu = gu - i0, fv = gv - j0;
        out += (1 - fv) * ((1 - fu) * node(i0, j0) + fu * node(i0 + 1, j0)) +
               fv * ((1 - fu) * node(i0, j0 + 1) + fu * node(i0 + 1, j0 + 1));
      }
      if (noise.gaussian_sigma > 0.0) {
        const std::uint64_t i = PixelIndex(w, u, v);
        out +=
            noise.gaussian_sigma * Normal(Draw(seed, kPixel, 2 * i), Draw(seed, kPixel, 2 * i + 1));
      }
      z = out > 0.0 ? out : 0.0;
    }
  }
}

}  // namespace

Eigen::Isometry3d DepthCameraPose(const DepthCameraDef& def) {
  const Eigen::Vector3d p(def.position[0], def.position[1], def.position[2]);
  const Eigen::Vector3d z =
      (Eigen::Vector3d(def.look_at[0], def.look_at[1], def.look_at[2]) - p).normalized();
  const Eigen::Vector3d right(def.right[0], def.right[1], def.right[2]);
  const Eigen::Vector3d x = (right - right.dot(z) * z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear().col(0) = x;
  X_WC.linear().col(1) = y;
  X_WC.linear().col(2) = z;
  X_WC.translation() = p;
  return X_WC;
}

core::CameraIntrinsics DepthCameraIntrinsics(const DepthCameraDef& def) {
  return {def.width, def.height, def.fx, def.fy, def.cx, def.cy};
}

void ApplyDepthNoise(const DepthNoiseDef& noise, std::uint64_t seed, core::DepthImage* image,
                     DepthFrame* frame) {
  // 1. Dropouts, judged on the noise-free image.
  DropCounts counts;
  const std::vector<char> drop = DropoutMask(noise, seed, *image, &counts);
  // 2. The frame's gain, then the depth noise.
  const double g =
      noise.gamma_shape > 0.0 ? GammaMeanOne(noise.gamma_shape, Draw(seed, kGamma, 0)) : 1.0;
  AddDepthNoise(noise, seed, g, drop, image);
  if (frame != nullptr) {
    frame->gamma_factor = g;
    frame->dropped_incidence = counts.incidence;
    frame->dropped_edges = counts.edges;
  }
}

DepthCamera::DepthCamera(const mjModel& model, DepthCameraDef def, std::vector<int> exclude_bodies)
    : model_(model), def_(std::move(def)), exclude_bodies_(std::move(exclude_bodies)) {
  const int table = mj_name2id(&model_, mjOBJ_GEOM, "table_top");
  if (table >= 0) exclude_geoms_.push_back(table);
}

core::DepthImage DepthCamera::CaptureIdeal(const mjData& data) const {
  core::DepthImage image = core::MakeDepthImage(DepthCameraIntrinsics(def_), DepthCameraPose(def_));
  RayVisibility visibility;
  visibility.groups = {kPartGeomGroup, kBinGeomGroup};
  visibility.exclude_bodies = exclude_bodies_;
  const RayScene scene(model_, data, visibility);
  const Eigen::Matrix3d R = image.X_WC.linear();
  const Eigen::Vector3d origin = image.X_WC.translation();
  const Eigen::Vector3d axis = R.col(2);
  RayCandidates candidates;
  const int w = def_.width, h = def_.height;
  const auto direction = [&](double u, double v) {
    return Eigen::Vector3d(R * image.RayC(u, v)).normalized();
  };
  for (int v0 = 0; v0 < h; v0 += kTile) {
    for (int u0 = 0; u0 < w; u0 += kTile) {
      const int u1 = std::min(w, u0 + kTile) - 1, v1 = std::min(h, v0 + kTile) - 1;
      // Broad phase once per tile: a segment along the tile's central ray, fattened to
      // hold every ray of the tile up to max_range.
      const Eigen::Vector3d centre = direction(0.5 * (u0 + u1), 0.5 * (v0 + v1));
      double min_cos = 1.0, max_sin = 0.0;
      for (const double cu : {static_cast<double>(u0), static_cast<double>(u1)}) {
        for (const double cv : {static_cast<double>(v0), static_cast<double>(v1)}) {
          const Eigen::Vector3d d = direction(cu, cv);
          min_cos = std::min(min_cos, d.dot(axis));
          max_sin = std::max(max_sin, d.cross(centre).norm());
        }
      }
      const double reach = def_.max_range / min_cos;
      scene.Candidates(origin, centre, reach * max_sin + 1e-6, reach, candidates);
      if (!exclude_geoms_.empty()) {
        candidates.geoms.erase(std::remove_if(candidates.geoms.begin(), candidates.geoms.end(),
                                              [&](int g) {
                                                return std::find(exclude_geoms_.begin(),
                                                                 exclude_geoms_.end(),
                                                                 g) != exclude_geoms_.end();
                                              }),
                               candidates.geoms.end());
      }
      for (int v = v0; v <= v1; ++v) {
        for (int u = u0; u <= u1; ++u) {
          const Eigen::Vector3d d = direction(u, v);
          const double along = d.dot(axis);
          const RayHit hit = scene.CastAmong(candidates, origin, d, def_.max_range / along);
          if (!hit.Hit()) continue;
          const double z = hit.distance * along;
          if (z >= def_.min_range && z <= def_.max_range) image.At(u, v) = z;
        }
      }
    }
  }
  return image;
}

DepthFrame DepthCamera::Capture(const mjData& data, std::uint64_t seed) const {
  const auto start = std::chrono::steady_clock::now();
  DepthFrame frame;
  frame.image = CaptureIdeal(data);
  ApplyDepthNoise(def_.noise, seed, &frame.image, &frame);
  frame.points = static_cast<std::int64_t>(def_.width) * def_.height;
  frame.sensing_time_s = def_.frame_time;
  frame.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return frame;
}

}  // namespace binpick::sim
