#include "sim/sensor/laser_sensor.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>

#include "core/checks.h"
#include "core/errors.h"

namespace binpick::sim {
namespace {

// splitmix64: the project's way to derive independent streams from (seed, index).
std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Uniform in (0, 1], from the top 53 bits (platform independent).
double Uniform(std::uint64_t& state) {
  return (static_cast<double>(SplitMix64(state) >> 11) + 1.0) * 0x1.0p-53;
}

// Standard normals by Box-Muller, both values of each pair used.
class NormalStream {
 public:
  explicit NormalStream(std::uint64_t& state) : state_(state) {}
  double Next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(Uniform(state_)));
    const double phi = 2.0 * core::kPi * Uniform(state_);
    spare_ = r * std::sin(phi);
    has_spare_ = true;
    return r * std::cos(phi);
  }

 private:
  std::uint64_t& state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// Two unit vectors completing the unit vector d to an orthonormal frame.
void Basis(const core::Vec3& d, core::Vec3& e1, core::Vec3& e2) {
  const core::Vec3 helper = std::abs(d.x()) < 0.9 ? core::Vec3::UnitX() : core::Vec3::UnitY();
  e1 = (helper - helper.dot(d) * d).normalized();
  e2 = d.cross(e1);
}

// Offsets of the sub-rays in the spot disc, in units of the spot radius. Equal-area rings
// with evenly spaced points, so the pattern's centroid is the beam axis: one ring of n
// points for n <= 6, else a centre point and rings of 6, 12, 18, ...; a last ring of a
// single point is merged into the ring before it.
std::vector<Eigen::Vector2d> SpotPattern(int n) {
  std::vector<Eigen::Vector2d> pattern;
  if (n == 1) return {Eigen::Vector2d::Zero()};
  std::vector<int> rings;
  if (n <= 6) {
    rings.push_back(n);
  } else {
    rings.push_back(1);
    int left = n - 1;
    for (int j = 1; left > 0; ++j) {
      const int m = std::min(6 * j, left);
      rings.push_back(m);
      left -= m;
    }
    if (rings.back() == 1 && rings.size() > 2) {
      rings.pop_back();
      ++rings.back();
    }
  }
  int before = 0;
  for (size_t j = 0; j < rings.size(); ++j) {
    const int m = rings[j];
    // Radius enclosing half of this ring's area share.
    const double radius = (m == 1) ? 0.0 : std::sqrt((before + 0.5 * m) / n);
    for (int i = 0; i < m; ++i) {
      const double phi = 2.0 * core::kPi * (i + 0.5 * static_cast<double>(j % 2)) / m;
      pattern.emplace_back(radius * std::cos(phi), radius * std::sin(phi));
    }
    before += m;
  }
  return pattern;
}

}  // namespace

const char* LaserStatusName(LaserStatus status) {
  switch (status) {
    case LaserStatus::kOk:
      return "ok";
    case LaserStatus::kOutOfField:
      return "out_of_field";
    case LaserStatus::kNoHit:
      return "no_hit";
    case LaserStatus::kTooFewCameras:
      return "too_few_cameras";
    case LaserStatus::kWeakSignal:
      return "weak_signal";
    case LaserStatus::kIllConditioned:
      return "ill_conditioned";
  }
  return "unknown";
}

LaserSensor::LaserSensor(const mjModel& model, const mjData& data, SensorDef def,
                         std::uint64_t seed, std::vector<int> exclude_bodies)
    : def_(std::move(def)),
      seed_(seed),
      scene_(model, data, RayVisibility{def_.visible_geom_groups, std::move(exclude_bodies)}),
      spot_pattern_(SpotPattern(def_.spot_rays)) {
  core::ThrowUnless(!def_.cameras.empty() && def_.cameras.size() <= kMaxCameras,
                    "sensor: 1 to " + std::to_string(kMaxCameras) + " cameras needed");
  for (const LineCameraDef& cd : def_.cameras) {
    Camera cam;
    cam.center = cd.position;
    cam.axis = (cd.look_at - cd.position).normalized();
    core::Vec3 dir = cd.array_direction;
    if (dir.squaredNorm() == 0.0) {
      // Radial: horizontal, from the sensor axis towards the camera.
      dir = core::Vec3(cd.position.x() - def_.laser_pivot.x(),
                       cd.position.y() - def_.laser_pivot.y(), 0.0);
    }
    cam.array_dir = (dir - dir.dot(cam.axis) * cam.axis).normalized();
    cam.diodes = cd.diodes;
    cam.half_diodes = 0.5 * cd.diodes;
    cam.focal_diodes = cam.half_diodes / std::tan(0.5 * cd.field_of_view);
    cams_.push_back(cam);
  }
  spots_.reserve(spot_pattern_.size());
  visible_.resize(spot_pattern_.size());
  normals_.resize(spot_pattern_.size());
}

MirrorAngles LaserSensor::AimMirrors(const core::Vec2& target_W) const {
  // Beam direction d = (sin bx cos by, sin by, -cos bx cos by) for optical angles bx, by;
  // the mirrors turn by half of them.
  const core::Vec3 aim(target_W.x(), target_W.y(), def_.aim_height);
  const core::Vec3 d = (aim - def_.laser_pivot).normalized();
  MirrorAngles m;
  m.x = 0.5 * std::atan2(d.x(), -d.z());
  m.y = 0.5 * std::asin(std::clamp(d.y(), -1.0, 1.0));
  return m;
}

core::Vec3 LaserSensor::BeamDirection(const MirrorAngles& mirrors) {
  const double bx = 2.0 * mirrors.x;
  const double by = 2.0 * mirrors.y;
  return {std::sin(bx) * std::cos(by), std::sin(by), -std::cos(bx) * std::cos(by)};
}

double LaserSensor::ImageCoordinate(int camera, const core::Vec3& p_W) const {
  const Camera& cam = cams_[static_cast<size_t>(camera)];
  const core::Vec3 r = p_W - cam.center;
  const double depth = r.dot(cam.axis);
  if (depth <= 0.0) return std::nan("");
  return cam.half_diodes + cam.focal_diodes * r.dot(cam.array_dir) / depth;
}

std::pair<core::Vec3, double> LaserSensor::ReadingPlane(int camera, double coordinate) const {
  const Camera& cam = cams_[static_cast<size_t>(camera)];
  // Points with image coordinate s satisfy r.u = t r.a, t = (s - half) / f: a plane
  // through the optical centre containing the direction across the array.
  const double t = (coordinate - cam.half_diodes) / cam.focal_diodes;
  const core::Vec3 n = (cam.array_dir - t * cam.axis).normalized();
  return {n, n.dot(cam.center)};
}

std::optional<core::Vec3> LaserSensor::Measure(const core::Vec2& target_W) {
  const LaserMeasurement m = MeasureDetailed(target_W);
  if (m.status != LaserStatus::kOk) return std::nullopt;
  return m.p_WS;
}

LaserMeasurement LaserSensor::MeasureDetailed(const core::Vec2& target_W) {
  if (!std::isfinite(target_W.x()) || !std::isfinite(target_W.y())) {
    std::ostringstream msg;
    msg << "laser sensor: non-finite target (" << target_W.x() << ", " << target_W.y() << ")";
    throw core::InputError(msg.str());
  }
  LaserMeasurement out;
  out.target_W = target_W;
  out.camera_count = static_cast<int>(cams_.size());
  // This measurement's noise stream: from the seed and the measurement's index.
  std::uint64_t rng = seed_ ^ 0x6a09e667f3bcc909ULL;
  std::uint64_t index = measurement_index_++;
  rng ^= SplitMix64(index);
  ++stats_.points;
  const auto finish = [&](LaserStatus status) -> LaserMeasurement& {
    out.status = status;
    ++stats_.by_status[static_cast<size_t>(status)];
    return out;
  };
  // 1. Mirrors and timing (a request beyond the mirrors' range costs no sensor time).
  if (!AimMirrorsAndTime(out)) return finish(LaserStatus::kOutOfField);
  // 2. The beam and its sub-rays.
  const Beam beam = CastSubRays(out);
  if (spots_.empty()) return finish(LaserStatus::kNoHit);
  // 3. Surface normal per sub-spot.
  FitSubSpotNormals(beam, out);
  // 4. Each camera's view of the sub-spots and its reading.
  const int cameras_seeing = ReadCameras(rng, out);
  // 5. The measured point from the cameras' reading planes.
  const LaserStatus status = Triangulate(beam, cameras_seeing, out);
  if (status == LaserStatus::kOk) {
    ++stats_.returns;
    if (out.cameras_used < static_cast<int>(cams_.size())) ++stats_.reduced_returns;
    if (recording_) recorded_.push_back({out.p_WS, target_W, out.cameras_used, out.depth_spread});
  }
  return finish(status);
}

bool LaserSensor::AimMirrorsAndTime(LaserMeasurement& out) {
  out.mirrors = AimMirrors(out.target_W);
  if (std::abs(out.mirrors.x) > def_.max_mirror_angle ||
      std::abs(out.mirrors.y) > def_.max_mirror_angle) {
    return false;
  }
  const double step = std::max(std::abs(out.mirrors.x - last_mirrors_.x),
                               std::abs(out.mirrors.y - last_mirrors_.y));
  const double slew = step > 0.0 ? def_.settle_time + def_.slew_time_per_radian * step : 0.0;
  last_mirrors_ = out.mirrors;
  out.time = def_.point_time + slew;
  stats_.sensor_time += out.time;
  stats_.slew_time += slew;
  return true;
}

LaserSensor::Beam LaserSensor::CastSubRays(LaserMeasurement& out) {
  Beam beam;
  beam.origin = def_.laser_pivot;
  beam.d = BeamDirection(out.mirrors);
  const core::Vec3& origin = beam.origin;
  const core::Vec3& d = beam.d;
  out.beam_origin_W = origin;
  out.beam_dir_W = d;
  Basis(d, beam.e1, beam.e2);
  // Every sub-ray is among the candidates of the beam's cylinder.
  const double radius = 0.5 * def_.spot_diameter;
  scene_.Candidates(origin, d, radius, def_.max_range, candidates_);
  // The central ray is the ground truth (the pattern's first ray when it is central).
  const bool central_first = spot_pattern_[0].squaredNorm() == 0.0;
  if (!central_first) {
    const RayHit centre = scene_.CastAmong(candidates_, origin, d, def_.max_range);
    if (centre.Hit()) {
      out.truth_W = origin + centre.distance * d;
      out.truth_geom = centre.geom;
    }
  }
  spots_.clear();
  const double weight = 1.0 / static_cast<double>(spot_pattern_.size());
  for (const Eigen::Vector2d& q : spot_pattern_) {
    const core::Vec3 o = origin + radius * (q.x() * beam.e1 + q.y() * beam.e2);
    const RayHit hit = scene_.CastAmong(candidates_, o, d, def_.max_range);
    if (central_first && &q == &spot_pattern_[0] && hit.Hit()) {
      out.truth_W = o + hit.distance * d;
      out.truth_geom = hit.geom;
    }
    if (!hit.Hit()) continue;
    beam.offsets[spots_.size()] = radius * q;
    spots_.push_back({o + hit.distance * d, hit.geom, weight});
  }
  out.sub_rays_hit = static_cast<int>(spots_.size());
  if (spots_.empty()) return beam;
  // Depth spread of the sub-spots along the beam.
  double near = 1e300, far = -1e300;
  for (const SubSpot& spot : spots_) {
    const double t = (spot.hit - origin).dot(d);
    near = std::min(near, t);
    far = std::max(far, t);
  }
  out.depth_spread = far - near;
  return beam;
}

// A plane fitted to the sub-spots on the same geom (hit distance linear in the disc
// offsets); -d when fewer than three.
void LaserSensor::FitSubSpotNormals(const Beam& beam, LaserMeasurement& out) {
  const core::Vec3& d = beam.d;
  const size_t n_spots = spots_.size();
  for (size_t k = 0; k < n_spots; ++k) normals_[k] = core::Vec3::Zero();
  for (size_t k = 0; k < n_spots; ++k) {
    if (normals_[k].squaredNorm() > 0.0) continue;
    const int geom = spots_[k].geom;
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Vector3d atb = Eigen::Vector3d::Zero();
    int count = 0;
    for (size_t j = k; j < n_spots; ++j) {
      if (spots_[j].geom != geom) continue;
      const Eigen::Vector3d row(1.0, beam.offsets[j].x(), beam.offsets[j].y());
      ata += row * row.transpose();
      atb += row * (spots_[j].hit - beam.origin).dot(d);
      ++count;
    }
    ++out.distinct_geoms_hit;
    core::Vec3 normal = -d;
    if (count >= 3 && std::abs(ata.determinant()) > 1e-30) {
      const Eigen::Vector3d g = ata.ldlt().solve(atb);
      normal = (beam.e1 + g[1] * d).cross(beam.e2 + g[2] * d).normalized();
      if (normal.dot(d) > 0.0) normal = -normal;
    }
    for (size_t j = k; j < n_spots; ++j) {
      if (spots_[j].geom == geom) normals_[j] = normal;
    }
  }
}

// Occlusion rays from the sub-spots to each camera, their image, the reading; returns
// the number of cameras that see at least one sub-spot.
int LaserSensor::ReadCameras(std::uint64_t& rng, LaserMeasurement& out) {
  const size_t n_spots = spots_.size();
  const core::Vec3 ref = spots_[0].hit;
  double spread = 0.0;
  for (size_t k = 0; k < n_spots; ++k) spread = std::max(spread, (spots_[k].hit - ref).norm());
  RayCandidates& occluders = candidates_;  // the beam's candidates are no longer needed
  int cameras_seeing = 0;
  for (size_t c = 0; c < cams_.size(); ++c) {
    CameraReading& reading = out.cameras[c];
    const core::Vec3 to_cam = cams_[c].center - ref;
    scene_.Candidates(ref, to_cam.normalized(), spread + 1e-6, to_cam.norm(), occluders);
    for (size_t k = 0; k < n_spots; ++k) {
      const core::Vec3 v = cams_[c].center - spots_[k].hit;
      const double dist = v.norm();
      const core::Vec3 u = v / dist;
      bool visible = normals_[k].dot(u) > 0.0;
      if (visible) {
        constexpr double kLift = 1e-5;  // start just off the surface
        visible = !scene_.AnyHitAmong(occluders, spots_[k].hit + kLift * u, u, dist - kLift);
      }
      if (visible) {
        const double s = ImageCoordinate(static_cast<int>(c), spots_[k].hit);
        visible = std::isfinite(s) && s >= 0.0 && s <= cams_[c].diodes;
      }
      visible_[k][c] = visible;
      if (visible) ++reading.visible_sub_spots;
    }
    if (out.truth_geom >= 0) {
      reading.true_coordinate = ImageCoordinate(static_cast<int>(c), out.truth_W);
    }
    if (reading.visible_sub_spots > 0) {
      ++cameras_seeing;
      ImageOnCamera(static_cast<int>(c), rng, reading);
    }
  }
  return cameras_seeing;
}

// Least squares over the planes of the cameras that read the spot (and the beam line when
// two cameras do, or always in beam_triangulation mode); sets out.p_WS when kOk.
LaserStatus LaserSensor::Triangulate(const Beam& beam, int cameras_seeing, LaserMeasurement& out) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  int used = 0;
  for (size_t c = 0; c < cams_.size(); ++c) {
    if (!out.cameras[c].used) continue;
    const auto [n, offset] = ReadingPlane(static_cast<int>(c), out.cameras[c].coordinate);
    ata += n * n.transpose();
    atb += n * offset;
    ++used;
  }
  out.cameras_used = used;
  if (used < def_.min_cameras) {
    return cameras_seeing >= def_.min_cameras ? LaserStatus::kWeakSignal
                                              : LaserStatus::kTooFewCameras;
  }
  if (used < 3 || def_.beam_triangulation) {
    for (const core::Vec3& e : {beam.e1, beam.e2}) {
      ata += e * e.transpose();
      atb += e * e.dot(beam.origin);
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(ata, Eigen::EigenvaluesOnly);
  constexpr double kMinEigenvalue = 1e-6;  // rows are unit normals: ~ sin^2 of the angles
  if (!(eig.eigenvalues()[0] > kMinEigenvalue)) return LaserStatus::kIllConditioned;
  out.p_WS = ata.ldlt().solve(atb);
  return LaserStatus::kOk;
}

void LaserSensor::ImageOnCamera(int c, std::uint64_t& rng, CameraReading& reading) {
  const Camera& cam = cams_[static_cast<size_t>(c)];
  const double blur = def_.optics_blur_diodes;
  const double sub_size = def_.spot_diameter / std::sqrt(static_cast<double>(spot_pattern_.size()));
  const size_t n_spots = spots_.size();

  // Image window: all visible sub-spot images plus margins for blur and noise.
  double lo = 1e300, hi = -1e300;
  for (size_t k = 0; k < n_spots; ++k) {
    if (!visible_[k][static_cast<size_t>(c)]) continue;
    const double s = ImageCoordinate(c, spots_[k].hit);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  // One diode beyond the image (readout noise alone exceeds the threshold of 5 sigma with
  // probability 3e-7 per diode: diodes outside the window are taken as dark).
  const double margin = 1.0 + 4.0 * blur + cam.focal_diodes * def_.spot_diameter;
  const int first = std::max(0, static_cast<int>(std::floor(lo - margin)));
  const int last = std::min(cam.diodes - 1, static_cast<int>(std::ceil(hi + margin)));
  if (last < first) return;
  diode_charge_.assign(static_cast<size_t>(last - first + 1), 0.0);

  // Mean charge: each visible sub-spot is a box of its projected width (blurred by a
  // Gaussian of sigma `blur`) carrying its Lambertian share of the signal.
  // Cumulative of a unit-area box [a, b] convolved with N(0, blur^2), at x.
  auto box_cdf = [blur](double x, double a, double b) {
    if (blur <= 0.0) return std::clamp((x - a) / (b - a), 0.0, 1.0);
    // Integral of Phi(u / blur) du = u Phi + blur phi.
    auto g = [blur](double u) {
      const double z = u / blur;
      return u * 0.5 * std::erfc(-z / std::sqrt(2.0)) +
             blur * std::exp(-0.5 * z * z) / std::sqrt(2.0 * core::kPi);
    };
    return (g(x - a) - g(x - b)) / (b - a);
  };
  for (size_t k = 0; k < n_spots; ++k) {
    if (!visible_[k][static_cast<size_t>(c)]) continue;
    const core::Vec3 v = cam.center - spots_[k].hit;
    const double dist = v.norm();
    const double cos_view = normals_[k].dot(v / dist);
    const double ratio = def_.reference_distance / dist;
    const double charge = def_.signal_electrons * spots_[k].weight * cos_view * ratio * ratio;
    const double s = ImageCoordinate(c, spots_[k].hit);
    const double half_width = 0.5 * std::max(sub_size * cam.focal_diodes / dist, 1e-6);
    const double a = s - half_width, b = s + half_width;
    const int i0 = std::max(first, static_cast<int>(std::floor(a - 4.0 * blur)));
    const int i1 = std::min(last, static_cast<int>(std::ceil(b + 4.0 * blur)));
    double below = box_cdf(i0, a, b);
    for (int i = i0; i <= i1; ++i) {
      const double above = box_cdf(i + 1, a, b);
      diode_charge_[static_cast<size_t>(i - first)] += charge * (above - below);
      below = above;
    }
  }

  // Noise, saturation, threshold and the centroid of the significantly lit diodes.
  const double threshold = def_.readout_noise_electrons > 0.0
                               ? def_.diode_threshold_sigmas * def_.readout_noise_electrons
                               : 0.0;
  double sum = 0.0, moment = 0.0;
  NormalStream normal(rng);
  for (size_t i = 0; i < diode_charge_.size(); ++i) {
    double q = diode_charge_[i];
    if (def_.noise)
      q += std::sqrt(q) * normal.Next() + def_.readout_noise_electrons * normal.Next();
    q = std::clamp(q, 0.0, def_.full_well_electrons);
    if (q <= threshold) continue;
    sum += q;
    moment += q * (static_cast<double>(first + static_cast<int>(i)) + 0.5);
  }
  reading.signal = sum;
  if (sum <= 0.0 || sum < def_.min_signal_electrons) return;
  const double steps = def_.interpolation_steps;
  reading.coordinate = std::round(moment / sum * steps) / steps;
  reading.used = true;
}

}  // namespace binpick::sim
