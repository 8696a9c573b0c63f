// Off-screen pictures of a scene state: MuJoCo's renderer (mjv_updateScene, mjr_render)
// into its off-screen framebuffer, read back as RGB, with extra geoms ("overlays": the
// laser's path, the silhouette, translucent fingers) added to the abstract scene.
//
// Needs a current GlContext (sim/gl_context.h) on the calling thread, for the whole life
// of the Renderer. The pinhole camera is set directly (MuJoCo's mjCAMERA_USER), so
// Project() is exactly where a world point lands in the picture.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/scene/scenario.h"

namespace binpick::sim {

/// A pinhole camera in the world frame: at eye_W, looking at target_W, image up as close
/// to up_W as the view direction allows, vertical field of view fovy_deg.
struct RenderCamera {
  Eigen::Vector3d eye_W = Eigen::Vector3d(0.0, -2.0, 2.0);
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d up_W = Eigen::Vector3d::UnitZ();
  double fovy_deg = 45.0;
};

/// Straight down over the bin's centre, image x = world +x, image up = world +y (the
/// silhouette's "seen from above"), far enough up that the bin with its walls fills the
/// picture's shorter side (aspect = width / height).
RenderCamera TopBinCamera(const BinDef& bin, double aspect);
/// The bin from the front (-y side), 55 degrees above the horizon, the pile in view.
RenderCamera ObliqueBinCamera(const BinDef& bin);
/// The table beside the bin (table_center, table_height of the gripper), seen from its
/// front at 45 degrees, the table and what lies on it in view.
RenderCamera TableCamera(const GripperDef& gripper);

/// Colour, components in [0, 1]; a < 1 is translucent.
struct Rgba {
  float r = 1.0f, g = 1.0f, b = 1.0f, a = 1.0f;
};

/// Extra shapes drawn into a picture, in the world frame (metres). They are unlit (flat
/// colour: what a test or a reader compares against), cast no shadow, and are drawn
/// over the scene's geoms where they are in front of them.
class Overlay {
 public:
  enum class Kind { kSphere, kCapsule, kBox };
  struct Shape {
    Kind kind = Kind::kSphere;
    Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R_WS = Eigen::Matrix3d::Identity();  ///< columns: shape axes in W.
    Eigen::Vector3d size = Eigen::Vector3d::Zero();      ///< MuJoCo geom size.
    Rgba colour;
  };

  void Sphere(const Eigen::Vector3d& center_W, double radius, const Rgba& colour);
  /// A capsule of `radius` from a_W to b_W (a sphere when they coincide).
  void Segment(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius,
               const Rgba& colour);
  void Box(const Eigen::Vector3d& center_W, const Eigen::Matrix3d& R_WB,
           const Eigen::Vector3d& half_size, const Rgba& colour);
  /// Appends another overlay's shapes.
  void Append(const Overlay& other);

  const std::vector<Shape>& shapes() const { return shapes_; }
  bool empty() const { return shapes_.empty(); }

 private:
  std::vector<Shape> shapes_;
};

/// An RGB picture, rows top to bottom, 3 bytes per pixel.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
  std::array<std::uint8_t, 3> At(int x, int y) const {
    const size_t i =
        3 * (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x));
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

struct RenderOptions {
  /// Draw the gripper (geom group kGripperGeomGroup, hidden by MuJoCo's default options).
  bool show_gripper = true;
  /// Shadows of the scene's directional light: clearer depth, about 3 times the
  /// rendering time on llvmpipe.
  bool shadows = false;
};

/// Largest picture side, pixels.
inline constexpr int kMaxRenderSize = 4096;

class Renderer {
 public:
  /// Sets up MuJoCo's GL resources for `model` (meshes, textures) with an off-screen
  /// buffer of width x height pixels (1 .. kMaxRenderSize; else core::InputError). Needs
  /// a current GlContext; throws RenderError if MuJoCo's renderer cannot use it. `model`
  /// must outlive the Renderer; the states rendered must belong to it (or to a copy with
  /// the same geoms, such as the pick-phase model).
  Renderer(const mjModel& model, int width, int height);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// The state `data` (positions as computed by mj_forward / mj_kinematics) seen by
  /// `camera`, with `overlay` drawn in. Deterministic for the same inputs.
  Image Render(const mjData& data, const RenderCamera& camera, const Overlay& overlay = {},
               const RenderOptions& options = {});

  /// Where p_W appears: (column, row) in pixels from the top-left corner of the picture
  /// (pixel (i, j) covers [i, i + 1) x [j, j + 1)); nullopt if p_W is not in front of
  /// the camera.
  std::optional<Eigen::Vector2d> Project(const RenderCamera& camera,
                                         const Eigen::Vector3d& p_W) const;

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  const mjModel& model_;
  int width_, height_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// PNG bytes of an image (8-bit RGB). Throws RenderError if encoding fails.
std::string EncodePng(const Image& image);

}  // namespace binpick::sim
