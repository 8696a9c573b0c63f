#include "sim/render/renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>

#include "core/errors.h"
#include "core/planner/grasp.h"
#include "core/planner/ranking.h"
#include "core/geometry/silhouette.h"
#include "sim/render/gl_context.h"
#include "sim/pick/gripper_model.h"
#include "sim/pick/pick_trial.h"
#include "sim/render/overlays.h"
#include "sim/scene/scenario.h"
#include "sim/pick/silhouette_trial.h"

// stb_image (PNG only) to read back what EncodePng wrote.
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#include <stb/stb_image.h>

namespace binpick::sim {
namespace {

// Small pictures keep the suite fast (llvmpipe renders on the CPU).
constexpr int kWidth = 320, kHeight = 240;

bool Near(const std::array<std::uint8_t, 3>& pixel, const Rgba& colour, int tolerance) {
  const float c[3] = {colour.r, colour.g, colour.b};
  for (int k = 0; k < 3; ++k) {
    // Lighting only scales a channel (a zero channel stays zero); emission keeps it bright.
    const int expected = static_cast<int>(std::lround(255.0f * c[k]));
    if (expected == 0 && pixel[static_cast<size_t>(k)] > tolerance) return false;
    if (expected == 255 && pixel[static_cast<size_t>(k)] < 255 - 3 * tolerance) return false;
  }
  return true;
}

// Whether any pixel within `radius` of p has the colour.
bool ColourAround(const Image& image, const Eigen::Vector2d& p, const Rgba& colour, int radius,
                  int tolerance = 40) {
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      const int x = static_cast<int>(std::floor(p.x())) + dx;
      const int y = static_cast<int>(std::floor(p.y())) + dy;
      if (x < 0 || y < 0 || x >= image.width || y >= image.height) continue;
      if (Near(image.At(x, y), colour, tolerance)) return true;
    }
  }
  return false;
}

// A settled pile of the tiny test scenario and what trial 0's sensor found on it.
struct PileFixture {
  Scenario scenario =
      LoadScenario(std::string(BINPICK_SOURCE_DIR) + "/tests/data/trials_tiny.json");
  std::unique_ptr<PickTrial> trial = std::make_unique<PickTrial>(scenario);
  PileResult pile = trial->SettledPile(1, 0);
  TrialSilhouette sensed;
  core::Silhouette normalized;
  std::vector<core::Primitive> primitives;
  std::vector<core::Grasp> grasps;

  PileFixture() {
    const GripperIds ids = FindGripperIds(trial->scene().model());
    sensed = ExtractTrialSilhouette(trial->scene().model(), *pile.data, scenario,
                                    scenario.planner.silhouette,
                                    {ids.hand_body, ids.finger_body[0], ids.finger_body[1]}, 1, 0);
    normalized = core::NormalizeSilhouette(sensed.result.silhouette);
    const core::Grasper grasper = ToGrasper(scenario.gripper);
    primitives = core::SegmentPrimitives(normalized, grasper);
    grasps = core::FindGrasps(normalized, grasper);
    core::RankGrasps(core::FindCriterion("paper"), core::RankingContext(normalized, grasper),
                     &grasps);
  }
  const mjModel& model() const { return trial->scene().model(); }
};

PileFixture& Fixture() {
  static PileFixture* fixture = new PileFixture();  // one settled pile for the whole file
  return *fixture;
}

TEST(RendererTest, ProjectMatchesWhereAColouredBoxAppears) {
  GlContext gl;
  const std::string xml = R"(<mujoco><visual><global offwidth="64" offheight="64"/></visual>
    <worldbody><light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom type="plane" size="1 1 0.1" rgba="0.5 0.5 0.5 1"/>
    <geom type="box" pos="0.2 -0.1 0.05" size="0.03 0.03 0.05" rgba="1 0 0 1"/>
    </worldbody></mujoco>)";
  ModelPtr model = CompileMjcf(xml);
  DataPtr data = MakeData(*model);
  mj_forward(model.get(), data.get());
  Renderer renderer(*model, kWidth, kHeight);
  for (const RenderCamera& camera :
       {RenderCamera{Eigen::Vector3d(0.0, 0.0, 2.0), Eigen::Vector3d::Zero(),
                     Eigen::Vector3d::UnitY(), 40.0},
        RenderCamera{Eigen::Vector3d(0.5, -1.2, 1.0), Eigen::Vector3d(0.1, 0.0, 0.0),
                     Eigen::Vector3d::UnitZ(), 50.0}}) {
    const Image image = renderer.Render(*data, camera);
    ASSERT_EQ(image.width, kWidth);
    ASSERT_EQ(image.height, kHeight);
    // The red pixels' bounding box is that of the box's eight corners, projected.
    int x0 = kWidth, x1 = -1, y0 = kHeight, y1 = -1, n = 0;
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        const auto p = image.At(x, y);
        // Red, however lit: the grey floor has equal channels.
        if (int(p[0]) > int(p[1]) + 25 && int(p[0]) > int(p[2]) + 25) {
          x0 = std::min(x0, x);
          x1 = std::max(x1, x);
          y0 = std::min(y0, y);
          y1 = std::max(y1, y);
          ++n;
        }
      }
    }
    ASSERT_GT(n, 20);
    double cx0 = 1e9, cx1 = -1e9, cy0 = 1e9, cy1 = -1e9;
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d p(0.2 + ((corner & 1) ? 0.03 : -0.03),
                              -0.1 + ((corner & 2) ? 0.03 : -0.03), (corner & 4) ? 0.1 : 0.0);
      const auto at = renderer.Project(camera, p);
      ASSERT_TRUE(at.has_value());
      cx0 = std::min(cx0, at->x());
      cx1 = std::max(cx1, at->x());
      cy0 = std::min(cy0, at->y());
      cy1 = std::max(cy1, at->y());
    }
    // Pixel j covers [j, j + 1): the box spans the pixels whose centres it covers.
    EXPECT_NEAR(x0 + 0.5, cx0, 1.5);
    EXPECT_NEAR(x1 + 0.5, cx1, 1.5);
    EXPECT_NEAR(y0 + 0.5, cy0, 1.5);
    EXPECT_NEAR(y1 + 0.5, cy1, 1.5);
    // Behind the camera: nothing.
    EXPECT_FALSE(renderer.Project(camera, 2.0 * camera.eye_W - camera.target_W).has_value());
  }
}

TEST(RendererTest, TopViewShowsTheSilhouetteAndPrimitivesInTheirColours) {
  PileFixture& f = Fixture();
  ASSERT_EQ(f.sensed.result.status, core::BreakpointStatus::kOk);
  ASSERT_FALSE(f.primitives.empty());
  GlContext gl;
  Renderer renderer(f.model(), kWidth, kHeight);
  const RenderCamera camera = TopBinCamera(f.scenario.bin, double(kWidth) / kHeight);
  const double z = f.sensed.result.origin_W.z() + 0.004;
  OverlayScale scale;
  scale.line_radius = 0.0025;  // about 1.5 pixels at this size
  Overlay overlay = LaserPathOverlay(f.sensed.result, scale);
  overlay.Append(SilhouetteOverlay(f.normalized, f.primitives, z, scale));
  const Image with = renderer.Render(*f.pile.data, camera, overlay);
  const Image bare = renderer.Render(*f.pile.data, camera);

  int straight = 0, convex = 0, straight_seen = 0, convex_seen = 0, bare_hits = 0;
  for (const core::Primitive& p : f.primitives) {
    const bool s = p.type == core::PrimitiveType::kStraight;
    const bool v = p.type == core::PrimitiveType::kConvex;
    if (!s && !v) continue;
    const core::Vec2 mid = 0.5 * (p.segment.a + p.segment.b);
    const auto px = renderer.Project(camera, Eigen::Vector3d(mid.x(), mid.y(), z));
    ASSERT_TRUE(px.has_value());
    const Rgba colour = s ? kStraightColour : kConvexColour;
    (s ? straight : convex) += 1;
    if (ColourAround(with, *px, colour, 2)) (s ? straight_seen : convex_seen) += 1;
    if (ColourAround(bare, *px, colour, 2)) ++bare_hits;
  }
  EXPECT_GT(straight + convex, 0);
  EXPECT_EQ(straight_seen, straight);
  EXPECT_EQ(convex_seen, convex);
  EXPECT_EQ(bare_hits, 0) << "the bare pile already has the overlay colours there";

  // The search's origin is drawn white, the following points in their colour.
  const auto origin = renderer.Project(camera, f.sensed.result.origin_W);
  ASSERT_TRUE(origin.has_value());
  EXPECT_TRUE(ColourAround(with, *origin, kOriginColour, 3, 25));
  int follow = 0, follow_seen = 0;
  for (const core::MeasurementRecord& m : f.sensed.result.trace) {
    if (m.kind != core::MeasurementKind::kFollow || !m.p_WS) continue;
    ++follow;
    const auto px = renderer.Project(camera, *m.p_WS + Eigen::Vector3d(0.0, 0.0, 0.002));
    // Later dots (and the silhouette above them) may cover a dot: most must show.
    if (px &&
        (ColourAround(with, *px, kFollowColour, 2) || ColourAround(with, *px, kBisectColour, 2) ||
         ColourAround(with, *px, kStraightColour, 2) ||
         ColourAround(with, *px, kSilhouetteColour, 2) ||
         ColourAround(with, *px, kConvexColour, 2))) {
      ++follow_seen;
    }
  }
  ASSERT_GT(follow, 0);
  EXPECT_GE(follow_seen, follow * 9 / 10);
}

TEST(RendererTest, GraspSnapshotDiffersFromTheBarePile) {
  PileFixture& f = Fixture();
  ASSERT_FALSE(f.grasps.empty());
  GlContext gl;
  Renderer renderer(f.model(), kWidth, kHeight);
  const core::Grasp& best = f.grasps.front();
  RenderCamera camera;
  camera.target_W = Eigen::Vector3d(best.center.x(), best.center.y(), 0.0);
  camera.eye_W = camera.target_W + Eigen::Vector3d(0.0, 0.0, 0.6);
  camera.up_W = Eigen::Vector3d::UnitY();
  camera.fovy_deg = 30.0;
  const double tip = FingertipDrawHeight(f.sensed.result, f.scenario.gripper);
  const Image bare = renderer.Render(*f.pile.data, camera);
  const Image with =
      renderer.Render(*f.pile.data, camera, GraspFingersOverlay(f.grasps, f.scenario.gripper, tip));
  int changed = 0;
  for (size_t i = 0; i < bare.rgb.size(); i += 3) {
    if (std::abs(int(bare.rgb[i]) - int(with.rgb[i])) +
            std::abs(int(bare.rgb[i + 1]) - int(with.rgb[i + 1])) +
            std::abs(int(bare.rgb[i + 2]) - int(with.rgb[i + 2])) >
        30) {
      ++changed;
    }
  }
  EXPECT_GT(changed, 200);
  // Where the best grasp's finger 1 stands, the picture is tinted towards its colour
  // (translucent orange: more red than blue).
  const Eigen::Vector3d u(std::cos(best.theta), std::sin(best.theta), 0.0);
  const Eigen::Vector3d n(-u.y(), u.x(), 0.0);
  const double c = best.center.dot(core::Vec2(n.x(), n.y()));
  const Eigen::Vector3d finger1 = best.delta * u + (c - 0.5 * best.aperture - 0.005) * n +
                                  Eigen::Vector3d(0.0, 0.0, tip + f.scenario.gripper.finger_depth);
  const auto px = renderer.Project(camera, finger1);
  ASSERT_TRUE(px.has_value());
  const auto p = with.At(static_cast<int>(px->x()), static_cast<int>(px->y()));
  EXPECT_GT(int(p[0]), int(p[2]) + 40) << int(p[0]) << " " << int(p[1]) << " " << int(p[2]);
}

TEST(RendererTest, RenderingIsDeterministicAndPngRoundTrips) {
  PileFixture& f = Fixture();
  GlContext gl;
  Renderer renderer(f.model(), 96, 64);
  const RenderCamera camera = ObliqueBinCamera(f.scenario.bin);
  const Image a = renderer.Render(*f.pile.data, camera);
  const Image b = renderer.Render(*f.pile.data, camera);
  EXPECT_EQ(a.rgb, b.rgb);
  const std::string png = EncodePng(a);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  int w = 0, h = 0, channels = 0;
  stbi_uc* pixels = stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(png.data()),
                                          static_cast<int>(png.size()), &w, &h, &channels, 3);
  ASSERT_NE(pixels, nullptr);
  EXPECT_EQ(w, 96);
  EXPECT_EQ(h, 64);
  EXPECT_TRUE(std::equal(a.rgb.begin(), a.rgb.end(), pixels));
  stbi_image_free(pixels);
}

TEST(RendererTest, BadSizesAndCamerasAreErrors) {
  PileFixture& f = Fixture();
  GlContext gl;
  EXPECT_THROW(Renderer(f.model(), 0, 10), core::InputError);
  EXPECT_THROW(Renderer(f.model(), 10, kMaxRenderSize + 1), core::InputError);
  Renderer renderer(f.model(), 32, 32);
  RenderCamera same;
  same.target_W = same.eye_W;
  EXPECT_THROW(renderer.Render(*f.pile.data, same), core::InputError);
  RenderCamera wide;
  wide.fovy_deg = 180.0;
  EXPECT_THROW(renderer.Render(*f.pile.data, wide), core::InputError);
  Image empty;
  EXPECT_THROW(EncodePng(empty), RenderError);
}

}  // namespace
}  // namespace binpick::sim
