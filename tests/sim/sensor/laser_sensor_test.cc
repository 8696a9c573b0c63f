#include "sim/sensor/laser_sensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/errors.h"
#include "sim/sensor/precision.h"
#include "tests/sim/sensor/sensor_test_scene.h"

namespace binpick::sim {
namespace {

using core::Vec2;
using core::Vec3;
using testing::LoadScene;

// Bin-sized floor: a box whose top is z = 0 (group 1 like the bin).
const char* kFloor =
    R"(<geom name="floor" type="box" size="0.5 0.5 0.01" pos="0 0 -0.01" group="1"/>)";

TEST(LaserSensor, MirrorAnglesAimTheBeamThroughTheTarget) {
  auto scene = LoadScene(kFloor);
  const LaserSensor sensor(*scene.model, *scene.data, SensorDef(), 1);
  for (const Vec2& target : {Vec2(0, 0), Vec2(0.3, -0.2), Vec2(-0.37, 0.37), Vec2(0.01, 0.3)}) {
    const MirrorAngles m = sensor.AimMirrors(target);
    const Vec3 d = LaserSensor::BeamDirection(m);
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    // The ray from the pivot along d passes through (x, y, aim_height).
    const Vec3 o = sensor.def().laser_pivot;
    const double t = (sensor.def().aim_height - o.z()) / d.z();
    EXPECT_NEAR((o + t * d).x(), target.x(), 1e-12);
    EXPECT_NEAR((o + t * d).y(), target.y(), 1e-12);
  }
  // 30 cm off-axis at 4 m is an optical deflection of ~4.3 degrees: mirrors turn half.
  EXPECT_NEAR(sensor.AimMirrors(Vec2(0.3, 0)).x, 0.5 * std::atan(0.3 / 4.0), 1e-12);
  EXPECT_DOUBLE_EQ(sensor.AimMirrors(Vec2(0.3, 0)).y, 0.0);
}

TEST(LaserSensor, ReadingPlaneContainsThePoint) {
  auto scene = LoadScene(kFloor);
  const LaserSensor sensor(*scene.model, *scene.data, SensorDef(), 1);
  const Vec3 p(0.12, -0.3, 0.41);
  for (int c = 0; c < 3; ++c) {
    const double s = sensor.ImageCoordinate(c, p);
    EXPECT_GT(s, 0.0);
    EXPECT_LT(s, 1024.0);
    const auto [n, offset] = sensor.ReadingPlane(c, s);
    EXPECT_NEAR(n.dot(p) - offset, 0.0, 1e-12);
    // A point half a diode away is off the plane by about D / f / 2.
    const auto [n2, offset2] = sensor.ReadingPlane(c, s + 0.5);
    const double distance = (sensor.def().cameras[static_cast<size_t>(c)].position - p).norm();
    EXPECT_NEAR(std::abs(n2.dot(p) - offset2), 0.5 * distance / sensor.FocalLengthDiodes(c),
                0.1 * distance / sensor.FocalLengthDiodes(c));
  }
}

// The precision test: flat targets at three heights across the bin; the RMS error must be
// within 25% of the analytic value derived from the geometry and the diode model.
TEST(LaserSensor, PrecisionOnPlanesMatchesAnalyticModel) {
  for (const double height : {0.0, 0.375}) {
    const std::string plate = "<geom type=\"box\" size=\"0.5 0.5 0.01\" pos=\"0 0 " +
                              std::to_string(height - 0.01) + "\" group=\"1\"/>";
    auto scene = LoadScene(plate);
    SensorDef def;
    def.spot_rays = 19;  // closer to the ideal disc the analysis assumes
    LaserSensor sensor(*scene.model, *scene.data, def, 7);
    double sq_z = 0, sq_xy = 0, exp_z = 0, exp_xy = 0;
    int n = 0;
    for (int i = 0; i < 21; ++i) {
      for (int j = 0; j < 21; ++j) {
        // An irrational-ish grid so sub-diode phases spread over [0, 1).
        const Vec2 target(-0.33 + 0.0317 * i, -0.33 + 0.0313 * j);
        const LaserMeasurement m = sensor.MeasureDetailed(target);
        ASSERT_EQ(m.status, LaserStatus::kOk) << target.transpose();
        ASSERT_EQ(m.cameras_used, 3);
        const Vec3 e = m.p_WS - m.truth_W;
        sq_z += e.z() * e.z();
        sq_xy += 0.5 * e.head<2>().squaredNorm();
        const ExpectedPrecision ex = ExpectedPrecisionAt(sensor, m.truth_W);
        ASSERT_TRUE(ex.valid);
        exp_z += ex.sigma_z * ex.sigma_z;
        exp_xy += ex.sigma_xy * ex.sigma_xy;
        ++n;
      }
    }
    const double sigma_z = std::sqrt(sq_z / n), sigma_xy = std::sqrt(sq_xy / n);
    const double expected_z = std::sqrt(exp_z / n), expected_xy = std::sqrt(exp_xy / n);
    EXPECT_NEAR(sigma_z / expected_z, 1.0, 0.25) << sigma_z << " vs " << expected_z;
    EXPECT_NEAR(sigma_xy / expected_xy, 1.0, 0.25) << sigma_xy << " vs " << expected_xy;
    // The paper's order of magnitude (0.7 mm in z) and z worse than x, y.
    EXPECT_GT(sigma_z, 0.2e-3);
    EXPECT_LT(sigma_z, 1.5e-3);
    EXPECT_LT(sigma_xy, sigma_z);
  }
}

TEST(LaserSensor, CentroidErrorAnalysis) {
  // A wide image: only the 1/8 quantisation is left, (1/8) / sqrt(12) diode.
  EXPECT_NEAR(CentroidRmsError(6.0, 0.0, 8), 1.0 / (8 * std::sqrt(12.0)), 0.004);
  // A narrow image locks to diode centres: for width -> 0 the error is uniform on
  // [-1/2, 1/2], RMS 1/sqrt(12) = 0.289.
  EXPECT_NEAR(CentroidRmsError(0.01, 0.0, 8), 1.0 / std::sqrt(12.0), 0.01);
  // Blur removes the locking.
  EXPECT_LT(CentroidRmsError(0.66, 1.0, 8), 0.05);
  EXPECT_GT(CentroidRmsError(0.66, 0.0, 8), 0.08);
}

TEST(LaserSensor, StepEdgeGivesMixedReturns) {
  // A 10 cm step whose right face is at x = 0.1: the beam (tilted by x / 4 m) runs past
  // the top edge down to the floor 2.5 mm beyond the face.
  auto scene = LoadScene(std::string(kFloor) +
                         R"(<geom name="step" type="box" size="0.1 0.2 0.05" pos="0 0 0.05"/>)");
  LaserSensor sensor(*scene.model, *scene.data, SensorDef(), 3);
  const double x_edge_aim = 0.1 * 4.0 / 3.9;  // aim whose beam grazes the top edge
  int mixed = 0, split = 0;
  for (int i = -40; i <= 40; ++i) {
    // The spot centre crosses the edge in 0.025 mm steps.
    const LaserMeasurement m = sensor.MeasureDetailed(Vec2(x_edge_aim + 2.5e-5 * i, 0.05));
    const bool straddles = m.depth_spread > 0.05;
    if (straddles) {
      ++split;
      EXPECT_EQ(m.distinct_geoms_hit, 2);
    }
    if (m.status != LaserStatus::kOk) continue;
    if (!straddles) {
      // Away from the edge: the surface the centre hits, within the noise.
      EXPECT_NEAR(m.p_WS.z(), m.truth_W.z(), 3e-3) << i;
    }
    if (m.p_WS.z() > 0.01 && m.p_WS.z() < 0.09) ++mixed;
  }
  EXPECT_GT(split, 10);  // the spot straddles the edge for ~0.7 mm of the scan
  EXPECT_GT(mixed, 0);   // ... and some readings lie between the two surfaces
}

// A small plate between the spot and camera 0 (at (0, 0.375, 4)) hides the spot from it.
const char* kOccluderForCamera0 =
    R"(<geom name="occluder" type="box" size="0.05 0.03 0.005" pos="0 0.2375 2"/>)";

TEST(LaserSensor, SpotHiddenFromOneCameraIsMeasuredByTheOtherTwo) {
  auto scene = LoadScene(std::string(kFloor) + kOccluderForCamera0);
  LaserSensor sensor(*scene.model, *scene.data, SensorDef(), 5);
  const LaserMeasurement m = sensor.MeasureDetailed(Vec2(0.0, 0.1));
  ASSERT_EQ(m.status, LaserStatus::kOk);
  EXPECT_EQ(m.cameras[0].visible_sub_spots, 0);
  EXPECT_FALSE(m.cameras[0].used);
  EXPECT_TRUE(m.cameras[1].used);
  EXPECT_TRUE(m.cameras[2].used);
  EXPECT_EQ(m.cameras_used, 2);
  EXPECT_NEAR(m.truth_W.z(), 0.0, 1e-9);  // the beam itself is not blocked
  EXPECT_LT((m.p_WS - m.truth_W).norm(), 3e-3);
  EXPECT_EQ(sensor.stats().reduced_returns, 1);

  // The same spot with all three cameras required: no return.
  SensorDef strict;
  strict.min_cameras = 3;
  LaserSensor strict_sensor(*scene.model, *scene.data, strict, 5);
  EXPECT_EQ(strict_sensor.MeasureDetailed(Vec2(0.0, 0.1)).status, LaserStatus::kTooFewCameras);
  EXPECT_FALSE(strict_sensor.Measure(Vec2(0.0, 0.1)).has_value());
  // Elsewhere all three see it.
  EXPECT_EQ(sensor.MeasureDetailed(Vec2(0.0, -0.2)).cameras_used, 3);
}

TEST(LaserSensor, NoReturnWhenAllCamerasAreOccludedOrOffTheBin) {
  // A 2.4 cm chimney, 40 cm tall, around the vertical beam at the axis: the cameras look
  // in at ~5 degrees and see only its walls.
  auto scene = LoadScene(std::string(kFloor) + R"(
      <geom type="box" size="0.002 0.014 0.2" pos="-0.014 0 0.2"/>
      <geom type="box" size="0.002 0.014 0.2" pos="0.014 0 0.2"/>
      <geom type="box" size="0.014 0.002 0.2" pos="0 0.014 0.2"/>
      <geom type="box" size="0.014 0.002 0.2" pos="0 -0.014 0.2"/>)");
  LaserSensor sensor(*scene.model, *scene.data, SensorDef(), 9);
  const LaserMeasurement m = sensor.MeasureDetailed(Vec2(0.0, 0.0));
  EXPECT_EQ(m.truth_W.z(), 0.0);                     // the beam reaches the floor ...
  EXPECT_EQ(m.status, LaserStatus::kTooFewCameras);  // ... but no camera sees the spot
  EXPECT_EQ(m.cameras_used, 0);

  // Off the floor: the beam hits nothing.
  EXPECT_EQ(sensor.MeasureDetailed(Vec2(0.6, 0.0)).status, LaserStatus::kNoHit);
  // Beyond the mirrors' range (0.1 rad mechanical = 0.2 rad optical ~ 0.81 m at 4 m).
  const LaserMeasurement far = sensor.MeasureDetailed(Vec2(1.0, 0.0));
  EXPECT_EQ(far.status, LaserStatus::kOutOfField);
  EXPECT_EQ(far.time, 0.0);
  EXPECT_EQ(sensor.stats().returns, 0);
  EXPECT_EQ(sensor.stats().points, 3);
  EXPECT_THROW(sensor.Measure(Vec2(std::nan(""), 0.0)), core::InputError);
}

TEST(LaserSensor, WeakSignalGivesNoReturn) {
  auto scene = LoadScene(kFloor);
  SensorDef def;
  def.signal_electrons = 1000.0;  // below min_signal_electrons even with all light
  LaserSensor sensor(*scene.model, *scene.data, def, 1);
  EXPECT_EQ(sensor.MeasureDetailed(Vec2(0.1, 0.1)).status, LaserStatus::kWeakSignal);
}

TEST(LaserSensor, BeamTriangulationWithOneCamera) {
  auto scene = LoadScene(kFloor);
  SensorDef def;
  def.cameras.resize(1);
  def.min_cameras = 1;
  def.beam_triangulation = true;
  LaserSensor sensor(*scene.model, *scene.data, def, 1);
  const LaserMeasurement m = sensor.MeasureDetailed(Vec2(0.1, -0.2));
  ASSERT_EQ(m.status, LaserStatus::kOk);
  EXPECT_EQ(m.cameras_used, 1);
  EXPECT_LT((m.p_WS - m.truth_W).norm(), 4e-3);
}

// A small random heap of primitives and meshes: the broad phase gives mj_ray's answers,
// and measured points agree with mj_ray's ground truth within the noise.
std::string RandomHeap(int parts, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto u = [&](double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  };
  std::string xml = kFloor;
  for (int i = 0; i < parts; ++i) {
    const std::string pos = std::to_string(u(-0.3, 0.3)) + " " + std::to_string(u(-0.3, 0.3)) +
                            " " + std::to_string(u(0.02, 0.3));
    const std::string euler =
        std::to_string(u(-3, 3)) + " " + std::to_string(u(-3, 3)) + " " + std::to_string(u(-3, 3));
    const char* shapes[] = {
        "type=\"box\" size=\"0.05 0.03 0.02\"", "type=\"capsule\" size=\"0.02 0.05\"",
        "type=\"cylinder\" size=\"0.03 0.02\"", "type=\"ellipsoid\" size=\"0.04 0.03 0.02\"",
        "type=\"mesh\" mesh=\"tet\""};
    xml += "<body pos=\"" + pos + "\" euler=\"" + euler + "\"><geom " + shapes[i % 5] + "/></body>";
  }
  return xml;
}

const char* kTetAsset =
    R"(<mesh name="tet" vertex="0 0 0  0.08 0 0  0 0.06 0  0 0 0.05  0.05 0.05 0.04"/>)";

TEST(LaserSensor, BroadPhaseEqualsMjRay) {
  auto scene = LoadScene(RandomHeap(25, 11), kTetAsset);
  LaserSensor sensor(*scene.model, *scene.data, SensorDef(), 1);
  std::mt19937_64 rng(5);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 o(0.001 * static_cast<double>(rng() % 800) - 0.4,
                 0.001 * static_cast<double>(rng() % 800) - 0.4, 4.0);
    const Vec3 target(0.001 * static_cast<double>(rng() % 800) - 0.4,
                      0.001 * static_cast<double>(rng() % 800) - 0.4, 0.0);
    const Vec3 d = (target - o).normalized();
    const RayHit mine = sensor.scene().Cast(o, d, 10.0);
    int geomid = -1;
    const mjtNum pnt[3] = {o.x(), o.y(), o.z()}, vec[3] = {d.x(), d.y(), d.z()};
    const double t = mj_ray(scene.model.get(), scene.data.get(), pnt, vec,
                            sensor.scene().geomgroup(), 1, -1, &geomid);
    ASSERT_EQ(mine.geom, geomid) << i;
    if (geomid >= 0) {
      ++hits;
      EXPECT_NEAR(mine.distance, t, 1e-12);
    }
  }
  EXPECT_GT(hits, 1500);
}

TEST(LaserSensor, AgreesWithMjRayGroundTruthWithinTheNoise) {
  auto scene = LoadScene(RandomHeap(25, 12), kTetAsset);
  LaserSensor sensor(*scene.model, *scene.data, SensorDef(), 2);
  std::mt19937_64 rng(6);
  int returns = 0, clean = 0;
  double sq = 0.0;
  for (int i = 0; i < 600; ++i) {
    const Vec2 target(0.001 * static_cast<double>(rng() % 700) - 0.35,
                      0.001 * static_cast<double>(rng() % 700) - 0.35);
    const LaserMeasurement m = sensor.MeasureDetailed(target);
    // mj_ray along the beam axis is the ground truth.
    int geomid = -1;
    const mjtNum pnt[3] = {m.beam_origin_W.x(), m.beam_origin_W.y(), m.beam_origin_W.z()};
    const mjtNum vec[3] = {m.beam_dir_W.x(), m.beam_dir_W.y(), m.beam_dir_W.z()};
    const double t = mj_ray(scene.model.get(), scene.data.get(), pnt, vec,
                            sensor.scene().geomgroup(), 1, -1, &geomid);
    ASSERT_GE(geomid, 0);
    const Vec3 truth = m.beam_origin_W + t * m.beam_dir_W;
    EXPECT_LT((truth - m.truth_W).norm(), 1e-9);
    if (m.status != LaserStatus::kOk) continue;
    ++returns;
    // Mixed returns (the spot across a step) are not point measurements.
    if (m.distinct_geoms_hit > 1 || m.depth_spread > 2e-3) continue;
    ++clean;
    const Vec3 e = m.p_WS - truth;
    sq += e.squaredNorm();
    // Curved and tilted surfaces move the spot centroid away from the axis hit by up to
    // the spot radius; 6 sigma_z of the noise on top.
    EXPECT_LT(e.norm(), 5e-3) << target.transpose() << " geom " << geomid;
  }
  EXPECT_GT(returns, 450);
  EXPECT_GT(clean, 400);
  EXPECT_LT(std::sqrt(sq / clean), 1.5e-3);
}

TEST(LaserSensor, DeterministicFromTheSeed) {
  auto scene = LoadScene(RandomHeap(10, 3), kTetAsset);
  LaserSensor a(*scene.model, *scene.data, SensorDef(), 42);
  LaserSensor b(*scene.model, *scene.data, SensorDef(), 42);
  LaserSensor c(*scene.model, *scene.data, SensorDef(), 43);
  int differ = 0;
  for (int i = 0; i < 200; ++i) {
    const Vec2 t(-0.3 + 0.003 * i, 0.2 - 0.002 * i);
    const LaserMeasurement ma = a.MeasureDetailed(t), mb = b.MeasureDetailed(t),
                           mc = c.MeasureDetailed(t);
    ASSERT_EQ(ma.status, mb.status);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(ma.cameras[k].signal, mb.cameras[k].signal);
      if (ma.cameras[k].signal != mc.cameras[k].signal) ++differ;
    }
    if (ma.status == LaserStatus::kOk) {
      EXPECT_EQ(ma.p_WS, mb.p_WS);
    }
  }
  // Another seed, other photon noise (it rarely moves a reading across a 1/8-diode
  // rounding boundary, so the points themselves mostly agree).
  EXPECT_GT(differ, 300);
}

TEST(LaserSensor, TimingCountsPointsAndGalvanometerSlew) {
  auto scene = LoadScene(kFloor);
  SensorDef def;
  def.settle_time = 2e-4;
  LaserSensor sensor(*scene.model, *scene.data, def, 1);
  sensor.Measure(Vec2(0.0, 0.0));  // mirrors already at 0: no slew
  EXPECT_DOUBLE_EQ(sensor.stats().sensor_time, 1e-3);
  sensor.Measure(Vec2(0.0, 0.0));
  EXPECT_DOUBLE_EQ(sensor.stats().sensor_time, 2e-3);
  const LaserMeasurement small = sensor.MeasureDetailed(Vec2(0.01, 0.0));
  const LaserMeasurement large = sensor.MeasureDetailed(Vec2(0.31, 0.0));
  const double step_small = sensor.AimMirrors(Vec2(0.01, 0)).x;
  const double step_large = sensor.AimMirrors(Vec2(0.31, 0)).x - step_small;
  EXPECT_NEAR(small.time, 1e-3 + 2e-4 + 0.01 * step_small, 1e-15);
  EXPECT_NEAR(large.time, 1e-3 + 2e-4 + 0.01 * step_large, 1e-15);
  EXPECT_GT(large.time, small.time);
  EXPECT_EQ(sensor.stats().points, 4);
  EXPECT_EQ(sensor.stats().returns, 4);
  EXPECT_NEAR(sensor.stats().sensor_time, 4e-3 + small.time + large.time - 2e-3, 1e-15);
}

TEST(LaserSensor, ExcludedBodiesAndGroupsAreNotSeen) {
  auto scene =
      LoadScene(std::string(kFloor) +
                R"(<body name="gripper" pos="0 0 1"><geom type="box" size="0.1 0.1 0.01"/></body>
                            <geom type="box" size="0.05 0.05 0.01" pos="0.2 0 0.5" group="3"/>)");
  const int gripper = mj_name2id(scene.model.get(), mjOBJ_BODY, "gripper");
  LaserSensor blind(*scene.model, *scene.data, SensorDef(), 1, {gripper});
  LaserSensor seeing(*scene.model, *scene.data, SensorDef(), 1);
  EXPECT_NEAR(blind.MeasureDetailed(Vec2(0, 0)).truth_W.z(), 0.0, 1e-9);
  EXPECT_NEAR(seeing.MeasureDetailed(Vec2(0, 0)).truth_W.z(), 1.01, 1e-9);
  EXPECT_NEAR(seeing.MeasureDetailed(Vec2(0.2, 0)).truth_W.z(), 0.0, 1e-9);  // group 3
}

}  // namespace
}  // namespace binpick::sim
