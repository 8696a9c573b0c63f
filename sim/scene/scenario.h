// Scenarios: the bin, the workpieces, how they are dropped, the physics settings, and the
// sections later stages read (sensor, gripper, planner, trials). A scenario file is JSON,
// loaded and validated ONCE; afterwards the structs below are passed by value.
//
// Units: metres, kilograms, seconds, radians. World frame: right-handed, z up, the bin's
// inner floor at z = 0, the bin axis the vertical line x = y = 0.
//
// Every key is optional and defaults to the values below (the paper's cell); an unknown
// key, a wrong type or an out-of-range value throws core::InputError naming the file,
// the JSON path (e.g. `workpieces[2].density`) and the value.
// Sections: description, bin, workpieces, drop, physics, sensor, gripper, planner,
// depth_camera, trials.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/silhouette/breakpoint_follower.h"
#include "sim/pick/gripper_def.h"
#include "sim/sensor/sensor_def.h"

namespace binpick::sim {

/// `bin`: an open box standing on the ground.
struct BinDef {
  std::array<double, 2> inner_size = {0.75, 0.75};  ///< inner x and y extent, m.
  double height = 0.75;                             ///< inner wall height above the floor, m.
  double wall_thickness = 0.02;                     ///< walls and floor, m.
  double friction = 0.4;                            ///< sliding friction of the bin's surfaces.
};

/// `workpieces[i]`: `count` copies of one part.
struct WorkpieceDef {
  std::string model;        ///< built-in model name (models/<model>.obj); or empty.
  std::string mesh;         ///< mesh file path, absolute after loading (relative paths
                            ///< are resolved against the scenario's folder); or empty.
  double unit_scale = 1.0;  ///< mesh units -> metres (0.001 for a file in mm).
  int count = 1;            ///< copies, >= 0.
  double density = 7850.0;  ///< kg/m^3 (steel).
  double friction = 0.4;    ///< sliding friction; MuJoCo uses the larger of two geoms'.
};

/// `drop.settle`: when a pile counts as settled. Still means: for still_time, no point of
/// any part moved farther than velocity_threshold * still_time from where it was at the
/// start of that window (a mean speed, robust to contact jitter).
struct SettleDef {
  double velocity_threshold = 0.01;  ///< m/s, mean speed of every point of every part.
  double still_time = 0.2;           ///< s, length of the still window.
  double timeout = 5.0;              ///< simulated time limit, s; then status not_settled.
  /// Creep damping, 1/s: a part whose point speed is below 10 x velocity_threshold is
  /// slowed by a force -rate * M * qvel (mass-weighted, per dof), so parts that would
  /// roll or wobble for seconds on frictional contacts come to rest; falls and impacts
  /// are unaffected. 0 disables it. Only used while a pile settles.
  double creep_damping = 5.0;
};

/// `drop`: parts start at seeded random poses without overlap and fall together.
struct DropDef {
  std::array<double, 2> height = {0.05, 0.6};  ///< [lo, hi] height of the lowest point
                                               ///< of each part above the floor, m.
  std::array<double, 2> region = {0.6, 0.6};   ///< x, y extent of the area the parts'
                                               ///< centres start in, centred on the axis.
  double max_speed = 0.0;                      ///< initial speed, uniform in [0, max_speed] (m/s).
  SettleDef settle;
};

/// `physics`: MuJoCo options (see the README's solver comparison).
/// `physics.pick`: the solver settings while the gripper acts (descent to placing).
/// A pile settles fastest with a pyramidal cone, but a part held by friction alone slips
/// out of the fingers unless the cone is elliptic with a high impratio (README, "Gripper").
struct PickPhysicsDef {
  double timestep = 0.002;
  std::string solver = "Newton";
  int iterations = 50;
  double tolerance = 1e-8;
  std::string cone = "elliptic";
  double impratio = 10.0;
  int noslip_iterations = 0;
  /// A part at rest this long, untouched by anything moving, sleeps until touched
  /// (sim/part_sleep.h), s; 0: parts never sleep.
  double sleep_time = 0.5;
};

struct PhysicsDef {
  double timestep = 0.004;
  std::string integrator = "Euler";  ///< "Euler", "RK4" or "implicit".
  std::string solver = "Newton";     ///< "PGS", "CG" or "Newton".
  int iterations = 20;
  double tolerance = 1e-8;
  std::string cone = "pyramidal";  ///< "pyramidal" or "elliptic".
  double impratio = 1.0;
  int condim = 3;  ///< 1, 3, 4 or 6 (parts and bin).
  int noslip_iterations = 0;
  int nconmax = 0;  ///< contact buffer; 0 = sized from the parts (see scene.h).
  int njmax = 0;    ///< constraint rows; 0 = sized from the parts.
  int nstack = 0;   ///< arena, mjtNums; 0 = sized from the parts.
  PickPhysicsDef pick;  ///< replaces the solver settings above during a pick.
};

/// A scenario's break-point following unless it says otherwise: core's defaults with a
/// 1 cm follow step (core's 2 cm loses the contour of parts narrower than it from above,
/// such as a T-bar on its side, whose flange shows an 8 mm strip; see the README's
/// "200 trials on scenarios/paper.json").
core::BreakpointParams DefaultSilhouetteParams();

/// `planner`: grasp ranking and the silhouette search.
struct PlannerDef {
  std::string criterion = "paper";  ///< ranking criterion name.
  /// `planner.min_jaw_overlap` (m, >= 0): the overhanging finger model, a jaw resting on a
  /// straight edge by at least this much (core::Grasper::min_jaw_overlap). Absent or null:
  /// core::kPaperJawRule, the paper's rule (the whole jaw on the edge, or the whole edge
  /// under the jaw).
  double min_jaw_overlap = core::kPaperJawRule;
  /// `planner.verify`: the laser checks before a grasp is executed. "full" (default): the
  /// landing zones, the palm's footprint and the walks from the search's origin to the
  /// contacts (sim/pick/grasp_verification.h); "landing": the landing zones only.
  std::string verify = "full";
  /// `planner.palm_check_spacing` (m): the grid of the palm check (sim/pick/
  /// grasp_verification.h), at most this far between readings.
  double palm_check_spacing = 0.01;
  /// `planner.max_grasps_tried`: grasps measured per part, best first, before the next part
  /// is traced (grasps ruled out by known geometry, e.g. the bin wall, do not count).
  int max_grasps_tried = 5;
  /// `planner.slide_step` (m, 0 = off): when no grasp of a part is admitted at its
  /// representative position, the trapezoids and triangles ruled out by the bin wall or a
  /// measured check are tried again with their jaws moved along the edge, this far apart,
  /// within their Delta delta (core::SlideOffsets; docs/pick.md, "Sliding along the jaws").
  double slide_step = 0.0;
  /// `planner.max_parts_tried`: parts traced per pick. When a part has no admissible grasp,
  /// or a check released or put back its grip, the search runs again with the parts tried
  /// so far excluded, up to this many parts (the last one gets no grip, hold or lift
  /// check: a put-back would leave nothing to try).
  int max_parts_tried = 10;
  /// `planner.silhouette`: same field names.
  core::BreakpointParams silhouette = DefaultSilhouetteParams();
};

/// `depth_camera.noise`: the depth camera's noise, of the kind dense grasp planners are
/// trained and tested with (Dex-Net 2.0 / GQ-CNN: a multiplicative gamma factor and
/// spatially correlated Gaussian noise; missing returns where real sensors lose them).
/// Applied in this order to the ray-cast depth z of each pixel:
///   z' = z * g + e_corr(u, v) + e_pixel(u, v)
/// g ~ Gamma(shape, 1/shape) once per frame (mean 1, std 1/sqrt(shape)); e_corr is
/// Gaussian noise of std correlated_sigma drawn on a grid of correlated_cell pixels and
/// interpolated bilinearly; e_pixel is independent Gaussian noise of std gaussian_sigma.
/// Then a pixel has no return if the surface is seen at an incidence angle (ray to
/// surface normal) above max_incidence, or, with probability edge_dropout, if it lies on
/// a depth edge (a 4-neighbour differs by more than edge_threshold, or has no return).
struct DepthNoiseDef {
  double gamma_shape = 1e6;         ///< 0 disables the factor; Dex-Net 2.0 trains with 1000.
  double gaussian_sigma = 0.0005;   ///< m, per pixel.
  double correlated_sigma = 0.001;  ///< m; Dex-Net's Gaussian-process sigma is 0.005.
  int correlated_cell = 8;          ///< pixels between correlated-noise grid nodes.
  double max_incidence = 1.3089969389957472;  ///< rad (75 degrees); pi/2 disables.
  double edge_threshold = 0.01;     ///< m, depth jump that makes a depth edge.
  double edge_dropout = 0.5;        ///< probability that an edge pixel has no return.
};

/// `depth_camera`: a dense depth camera over the bin (sim/depth_camera.h), OpenCV
/// pinhole model (core/depth_image.h). Defaults: 640 x 480 pixels, fx = fy = 1000 pixels
/// (a 35.5 x 27 degree field, like an industrial structured-light camera), looking
/// straight down from 1.25 m above the rim (the paper's bin: 2 m above the floor, which
/// fills 375 x 375 pixels at 2 mm a pixel), image columns along +x (rows along -y).
struct DepthCameraDef {
  int width = 640;
  int height = 480;
  double fx = 1000.0;  ///< pixels; default 1000 * width / 640.
  double fy = 1000.0;  ///< pixels; default fx.
  double cx = 319.5;  ///< principal point, pixels; default (width - 1) / 2.
  double cy = 239.5;  ///< default (height - 1) / 2.
  std::array<double, 3> position = {0.0, 0.0, 2.0};  ///< optical centre, world; default
                                                     ///< (0, 0, bin.height + 1.25).
  std::array<double, 3> look_at = {0.0, 0.0, 0.0};  ///< a point on the optical axis.
  /// World direction of the image's +u (columns); projected orthogonal to the optical
  /// axis. Must not be parallel to it.
  std::array<double, 3> right = {1.0, 0.0, 0.0};
  double min_range = 0.1;   ///< m along the optical axis; nearer: no return.
  double max_range = 4.0;   ///< m; farther: no return. At most 6.5 (the PNG's range).
  double frame_time = 0.3;  ///< s of sensor time per frame (a structured-light capture).
  DepthNoiseDef noise;
};

/// `trials`: Monte-Carlo runs.
struct TrialsDef {
  int count = 200;
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0 = one per hardware thread.
};

struct Scenario {
  std::string file;         ///< the file it was loaded from ("" when built in code).
  std::string description;  ///< free text.
  BinDef bin;
  std::vector<WorkpieceDef> workpieces;  ///< default: scenarios/paper.json's mix.
  DropDef drop;
  PhysicsDef physics;
  SensorDef sensor;
  GripperDef gripper;
  PlannerDef planner;
  DepthCameraDef depth_camera;
  TrialsDef trials;
  /// Total part count.
  int PartCount() const;
};

/// Reads, parses and validates a scenario file. Mesh paths become absolute (relative to
/// the file's folder); built-in model names are checked against models/.
Scenario LoadScenario(const std::string& path);

/// Parses an already-read JSON document; `file` names it in messages and is the base
/// for relative mesh paths (its folder). Same validation as LoadScenario.
Scenario ParseScenario(const nlohmann::json& j, const std::string& file);

/// Every field as JSON (what a run records; ParseScenario(ScenarioToJson(s)) == s).
/// planner.min_jaw_overlap is written only when it is not the paper's rule.
nlohmann::json ScenarioToJson(const Scenario& scenario);

/// The planner's grasper of a scenario: its gripper's fingers (ToGrasper) with the
/// planner's finger-position rule (planner.min_jaw_overlap).
core::Grasper PlannerGrasper(const Scenario& scenario);

/// scenarios/paper.json, found with FindDataDir("scenarios") (see workpiece.h).
std::string DefaultScenarioPath();

}  // namespace binpick::sim
