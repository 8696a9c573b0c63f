#include "sim/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <string>

#include "core/checks.h"
#include "core/errors.h"
#include "sim/render/gl_context.h"
#include "sim/pick/gripper_model.h"
#include "sim/scene/mujoco_handles.h"

// stb_image_write, with internal linkage so no other translation unit can clash.
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb/stb_image_write.h>

namespace binpick::sim {
namespace {

// Overlays: mostly emissive, no specular highlight, so their colours stay what they are
// (pure colours stay pure under white lights: a zero channel stays zero).
constexpr float kOverlayEmission = 0.6f;
constexpr float kLightScale = 0.7f;
// Opacity of the bin walls in pictures.
constexpr float kWallAlpha = 0.2f;

// MuJoCo's GL function loading and context creation are process-wide.
std::mutex& MujocoGlMutex() {
  static std::mutex mutex;
  return mutex;
}

struct CameraFrame {
  Eigen::Vector3d forward, up, right;
};

CameraFrame Frame(const RenderCamera& camera) {
  CameraFrame f;
  f.forward = (camera.target_W - camera.eye_W).normalized();
  Eigen::Vector3d up = camera.up_W;
  if (f.forward.cross(up).norm() < 1e-9) {
    up = std::abs(f.forward.y()) < 0.9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
  }
  f.right = f.forward.cross(up).normalized();
  f.up = f.right.cross(f.forward);
  return f;
}

void CheckCamera(const RenderCamera& camera) {
  const bool finite = camera.eye_W.allFinite() && camera.target_W.allFinite() &&
                      camera.up_W.allFinite() && std::isfinite(camera.fovy_deg);
  if (!finite || (camera.target_W - camera.eye_W).norm() < 1e-9 || camera.fovy_deg <= 0.0 ||
      camera.fovy_deg >= 180.0 || camera.up_W.norm() < 1e-12) {
    throw core::InputError(
        "camera: needs finite eye, target and up, eye != target, fovy in (0, 180) degrees");
  }
}

void SetMat(const Eigen::Matrix3d& R, float mat[9]) {
  // mjvGeom::mat is row-major: mat[3 * i + j] = R(i, j).
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) mat[3 * i + j] = static_cast<float>(R(i, j));
  }
}

}  // namespace

RenderCamera TopBinCamera(const BinDef& bin, double aspect) {
  RenderCamera c;
  c.fovy_deg = 15.0;
  const double half_x = 0.5 * bin.inner_size[0] + bin.wall_thickness;
  const double half_y = 0.5 * bin.inner_size[1] + bin.wall_thickness;
  const double half_fov = 0.5 * c.fovy_deg * core::kPi / 180.0;
  // The rim is the nearest plane: fit it, with a 5% margin.
  const double need = std::max(half_y, half_x / std::max(aspect, 1e-6));
  const double above_rim = 1.05 * need / std::tan(half_fov);
  c.target_W = Eigen::Vector3d(0.0, 0.0, 0.0);
  c.eye_W = Eigen::Vector3d(0.0, 0.0, bin.height + above_rim);
  c.up_W = Eigen::Vector3d::UnitY();
  return c;
}

RenderCamera ObliqueBinCamera(const BinDef& bin) {
  RenderCamera c;
  c.fovy_deg = 45.0;
  const double radius = std::hypot(0.5 * bin.inner_size[0] + bin.wall_thickness,
                                   0.5 * bin.inner_size[1] + bin.wall_thickness, bin.height);
  const double elevation = 55.0 * core::kPi / 180.0;
  const double distance = 0.8 * radius / std::sin(0.5 * c.fovy_deg * core::kPi / 180.0);
  c.target_W = Eigen::Vector3d(0.0, 0.0, 0.2 * bin.height);
  c.eye_W = c.target_W + distance * Eigen::Vector3d(0.0, -std::cos(elevation), std::sin(elevation));
  return c;
}

RenderCamera TableCamera(const GripperDef& gripper) {
  RenderCamera c;
  c.fovy_deg = 45.0;
  const double radius = 0.5 * gripper.table_size.norm() + 0.1;
  const double elevation = 45.0 * core::kPi / 180.0;
  const double distance = 1.2 * radius / std::sin(0.5 * c.fovy_deg * core::kPi / 180.0);
  c.target_W = Eigen::Vector3d(gripper.table_center.x(), gripper.table_center.y(),
                               gripper.table_height + 0.03);
  c.eye_W = c.target_W + distance * Eigen::Vector3d(0.0, -std::cos(elevation), std::sin(elevation));
  return c;
}

void Overlay::Sphere(const Eigen::Vector3d& center_W, double radius, const Rgba& colour) {
  Shape s;
  s.kind = Kind::kSphere;
  s.center_W = center_W;
  s.size = Eigen::Vector3d::Constant(radius);
  s.colour = colour;
  shapes_.push_back(s);
}

void Overlay::Segment(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius,
                      const Rgba& colour) {
  const Eigen::Vector3d d = b_W - a_W;
  const double length = d.norm();
  if (length < 1e-9) {
    Sphere(a_W, radius, colour);
    return;
  }
  // Capsule axis = the shape's z column.
  const Eigen::Vector3d z = d / length;
  const Eigen::Vector3d helper =
      std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = helper.cross(z).normalized();
  Shape s;
  s.kind = Kind::kCapsule;
  s.center_W = 0.5 * (a_W + b_W);
  s.R_WS.col(0) = x;
  s.R_WS.col(1) = z.cross(x);
  s.R_WS.col(2) = z;
  s.size = Eigen::Vector3d(radius, radius, 0.5 * length);
  s.colour = colour;
  shapes_.push_back(s);
}

void Overlay::Box(const Eigen::Vector3d& center_W, const Eigen::Matrix3d& R_WB,
                  const Eigen::Vector3d& half_size, const Rgba& colour) {
  Shape s;
  s.kind = Kind::kBox;
  s.center_W = center_W;
  s.R_WS = R_WB;
  s.size = half_size;
  s.colour = colour;
  shapes_.push_back(s);
}

void Overlay::Append(const Overlay& other) {
  shapes_.insert(shapes_.end(), other.shapes_.begin(), other.shapes_.end());
}

struct Renderer::Impl {
  mjvScene scene;
  mjrContext context;
  mjvOption option;
  DataPtr scratch;
  std::vector<std::uint8_t> bottom_up;
  std::vector<bool> is_wall;  ///< per geom id: a bin wall (name "bin_wall_...").
};

Renderer::Renderer(const mjModel& model, int width, int height)
    : model_(model), width_(width), height_(height), impl_(std::make_unique<Impl>()) {
  if (width < 1 || height < 1 || width > kMaxRenderSize || height > kMaxRenderSize) {
    throw core::InputError("render size: expected 1 to " + std::to_string(kMaxRenderSize) +
                           " pixels a side, got " + std::to_string(width) + " x " +
                           std::to_string(height));
  }
  InstallMujocoHandlers();
  // The off-screen buffer's size is the model's <visual><global offwidth offheight>, read
  // by mjr_makeContext: a copy of the model carries the size asked for.
  ModelPtr sized(mj_copyModel(nullptr, &model));
  if (!sized) throw RenderError("mj_copyModel failed");
  sized->vis.global.offwidth = width;
  sized->vis.global.offheight = height;
  // No multisampling: llvmpipe renders a multisampled buffer about 1.5 times slower.
  sized->vis.quality.offsamples = 0;
  mjv_defaultScene(&impl_->scene);
  mjr_defaultContext(&impl_->context);
  mjv_defaultOption(&impl_->option);
  {
    std::lock_guard<std::mutex> lock(MujocoGlMutex());
    mjv_makeScene(&model, &impl_->scene, 4 * model.ngeom + 20000);
    mjr_makeContext(sized.get(), &impl_->context, mjFONTSCALE_100);
  }
  mjr_setBuffer(mjFB_OFFSCREEN, &impl_->context);
  if (impl_->context.currentBuffer != mjFB_OFFSCREEN || impl_->context.offWidth != width ||
      impl_->context.offHeight != height) {
    mjr_freeContext(&impl_->context);
    mjv_freeScene(&impl_->scene);
    throw RenderError("MuJoCo's off-screen framebuffer is not available (" +
                      std::to_string(impl_->context.offWidth) + " x " +
                      std::to_string(impl_->context.offHeight) + ")");
  }
  impl_->scratch = MakeData(model);
  impl_->is_wall.assign(static_cast<size_t>(model.ngeom), false);
  for (int i = 0; i < model.ngeom; ++i) {
    const char* name = mj_id2name(&model, mjOBJ_GEOM, i);
    impl_->is_wall[static_cast<size_t>(i)] =
        name != nullptr && std::string(name).rfind("bin_wall", 0) == 0;
  }
  impl_->bottom_up.resize(3 * static_cast<size_t>(width) * static_cast<size_t>(height));
}

Renderer::~Renderer() {
  mjr_freeContext(&impl_->context);
  mjv_freeScene(&impl_->scene);
}

namespace {

// The camera, set directly on both eyes (no stereo).
void SetGlCameras(const mjModel& model, const RenderCamera& camera, mjvScene* scn) {
  const CameraFrame f = Frame(camera);
  const double znear = static_cast<double>(model.vis.map.znear) * model.stat.extent;
  const double zfar = static_cast<double>(model.vis.map.zfar) * model.stat.extent;
  const double top = znear * std::tan(0.5 * camera.fovy_deg * core::kPi / 180.0);
  for (mjvGLCamera& c : scn->camera) {
    for (int k = 0; k < 3; ++k) {
      c.pos[k] = static_cast<float>(camera.eye_W[k]);
      c.forward[k] = static_cast<float>(f.forward[k]);
      c.up[k] = static_cast<float>(f.up[k]);
    }
    c.frustum_center = 0.0f;
    c.frustum_bottom = static_cast<float>(-top);
    c.frustum_top = static_cast<float>(top);
    c.frustum_near = static_cast<float>(znear);
    c.frustum_far = static_cast<float>(zfar);
  }
}

// The scene's lights are set for a viewer: dimmed, steel parts seen face-on from above
// stay below white.
void DimLights(mjvScene* scn) {
  for (int i = 0; i < scn->nlight; ++i) {
    for (int k = 0; k < 3; ++k) {
      scn->lights[i].diffuse[k] *= kLightScale;
      scn->lights[i].specular[k] *= kLightScale;
    }
  }
}

// The bin's walls, fainter: the pile shows through them.
void FadeWalls(const std::vector<bool>& is_wall, mjvScene* scn) {
  for (int i = 0; i < scn->ngeom; ++i) {
    mjvGeom& g = scn->geoms[i];
    if (g.objtype == mjOBJ_GEOM && is_wall[static_cast<size_t>(g.objid)]) {
      g.rgba[3] = std::min(g.rgba[3], kWallAlpha);
      g.transparent = 1;
    }
  }
}

// The overlays, after the model's geoms (as many as the scene has room for).
void AddOverlays(const Overlay& overlay, const RenderCamera& camera, mjvScene* scn) {
  for (const Overlay::Shape& s : overlay.shapes()) {
    if (scn->ngeom >= scn->maxgeom) break;
    mjvGeom* g = scn->geoms + scn->ngeom;
    const int type = s.kind == Overlay::Kind::kSphere    ? mjGEOM_SPHERE
                     : s.kind == Overlay::Kind::kCapsule ? mjGEOM_CAPSULE
                                                         : mjGEOM_BOX;
    const float rgba[4] = {s.colour.r, s.colour.g, s.colour.b, s.colour.a};
    mjv_initGeom(g, type, nullptr, nullptr, nullptr, rgba);
    for (int k = 0; k < 3; ++k) {
      g->size[k] = static_cast<float>(s.size[k]);
      g->pos[k] = static_cast<float>(s.center_W[k]);
    }
    SetMat(s.R_WS, g->mat);
    g->category = mjCAT_DECOR;  // decor casts no shadow
    g->emission = kOverlayEmission;
    g->specular = 0.0f;
    g->shininess = 0.0f;
    g->reflectance = 0.0f;
    g->transparent = s.colour.a < 1.0f ? 1 : 0;
    g->camdist = static_cast<float>((s.center_W - camera.eye_W).norm());
    g->segid = -1;
    ++scn->ngeom;
  }
}

// An image from OpenGL's rows, which come bottom-up.
Image FlipRows(const std::vector<std::uint8_t>& bottom_up, int width, int height) {
  Image image;
  image.width = width;
  image.height = height;
  image.rgb.resize(bottom_up.size());
  const size_t row = 3 * static_cast<size_t>(width);
  for (int y = 0; y < height; ++y) {
    std::memcpy(image.rgb.data() + static_cast<size_t>(y) * row,
                bottom_up.data() + static_cast<size_t>(height - 1 - y) * row, row);
  }
  return image;
}

}  // namespace

Image Renderer::Render(const mjData& data, const RenderCamera& camera, const Overlay& overlay,
                       const RenderOptions& options) {
  CheckCamera(camera);
  // mjv_updateScene takes a mutable mjData: give it a copy.
  mj_copyData(impl_->scratch.get(), &model_, &data);
  mjvOption& opt = impl_->option;
  opt.geomgroup[kGripperGeomGroup] = options.show_gripper ? 1 : 0;
  mjvScene& scn = impl_->scene;
  scn.flags[mjRND_SHADOW] = options.shadows ? 1 : 0;
  scn.flags[mjRND_REFLECTION] = 0;
  scn.flags[mjRND_SKYBOX] = 0;
  // The camera, then the model's geoms and lights.
  SetGlCameras(model_, camera, &scn);
  mjvCamera user;
  mjv_defaultCamera(&user);
  user.type = mjCAMERA_USER;
  mjv_updateScene(&model_, impl_->scratch.get(), &opt, nullptr, &user, mjCAT_ALL, &scn);
  // Our changes to the scene: lights, walls, overlays.
  DimLights(&scn);
  FadeWalls(impl_->is_wall, &scn);
  AddOverlays(overlay, camera, &scn);
  // Render off-screen and read the pixels back.
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_setBuffer(mjFB_OFFSCREEN, &impl_->context);
  mjr_render(viewport, &scn, &impl_->context);
  mjr_readPixels(impl_->bottom_up.data(), nullptr, viewport, &impl_->context);
  return FlipRows(impl_->bottom_up, width_, height_);
}

std::optional<Eigen::Vector2d> Renderer::Project(const RenderCamera& camera,
                                                 const Eigen::Vector3d& p_W) const {
  const CameraFrame f = Frame(camera);
  const Eigen::Vector3d v = p_W - camera.eye_W;
  const double z = v.dot(f.forward);
  if (z <= 0.0) return std::nullopt;
  const double t = std::tan(0.5 * camera.fovy_deg * core::kPi / 180.0);
  const double aspect = static_cast<double>(width_) / static_cast<double>(height_);
  // mjr_render's frustum: half-height t, half-width t * aspect at unit distance.
  const double x_ndc = v.dot(f.right) / z / (t * aspect);
  const double y_ndc = v.dot(f.up) / z / t;
  return Eigen::Vector2d(0.5 * (x_ndc + 1.0) * width_, 0.5 * (1.0 - y_ndc) * height_);
}

std::string EncodePng(const Image& image) {
  std::string out;
  const auto append = [](void* context, void* bytes, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(bytes),
                                               static_cast<size_t>(size));
  };
  if (image.width < 1 || image.height < 1 ||
      image.rgb.size() !=
          3 * static_cast<size_t>(image.width) * static_cast<size_t>(image.height) ||
      stbi_write_png_to_func(append, &out, image.width, image.height, 3, image.rgb.data(),
                             3 * image.width) == 0) {
    throw RenderError("PNG encoding failed (" + std::to_string(image.width) + " x " +
                      std::to_string(image.height) + ")");
  }
  return out;
}

}  // namespace binpick::sim
