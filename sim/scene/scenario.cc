// Over 500 lines: one file format; each field's parser, default and writer stay side by side.
#include "sim/scene/scenario.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/checks.h"
#include "core/errors.h"
#include "io/json_checks.h"
#include "sim/scene/workpiece.h"

namespace binpick::sim {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// One object of the scenario being parsed: checks its keys once, then reads members.
class Section {
 public:
  Section(const json& j, const std::string& file, std::string path,
          std::initializer_list<const char*> keys)
      : j_(j), file_(file), path_(std::move(path)) {
    io::RequireObjectWithKeys(j, keys, file, path_);
  }

  bool Has(const char* key) const { return j_.contains(key); }
  const json& At(const char* key) const { return j_.at(key); }
  std::string PathOf(const char* key) const { return io::JsonPath(path_, key); }

  // A number in [lo, hi] (or (lo, hi] when lo_open); `value` keeps its default if absent.
  void Number(const char* key, double* value, double lo, double hi, bool lo_open = false) const {
    if (!Has(key)) return;
    *value = CheckNumber(At(key), PathOf(key), lo, hi, lo_open);
  }
  void Integer(const char* key, int* value, long long lo, long long hi) const {
    if (!Has(key)) return;
    *value = static_cast<int>(CheckInteger(At(key), PathOf(key), lo, hi));
  }
  void String(const char* key, std::string* value) const {
    if (!Has(key)) return;
    const json& v = At(key);
    if (!v.is_string()) io::ThrowJsonError(file_, PathOf(key), "expected a string", v);
    *value = v.get<std::string>();
  }
  void Choice(const char* key, std::string* value,
              std::initializer_list<const char*> options) const {
    if (!Has(key)) return;
    std::string s;
    String(key, &s);
    std::string list;
    for (const char* o : options) {
      if (s == o) {
        *value = s;
        return;
      }
      list += std::string(list.empty() ? "" : ", ") + o;
    }
    io::ThrowJsonError(file_, PathOf(key), "expected one of " + list, At(key));
  }
  void Pair(const char* key, std::array<double, 2>* value, double lo, double hi,
            bool lo_open) const {
    if (!Has(key)) return;
    const json& v = At(key);
    if (!v.is_array() || v.size() != 2) {
      io::ThrowJsonError(file_, PathOf(key), "expected an array of two numbers", v);
    }
    for (size_t i = 0; i < 2; ++i) {
      (*value)[i] = CheckNumber(v[i], io::JsonPath(PathOf(key), i), lo, hi, lo_open);
    }
  }

  void Triple(const char* key, std::array<double, 3>* value, double lo, double hi) const {
    if (!Has(key)) return;
    const json& v = At(key);
    if (!v.is_array() || v.size() != 3) {
      io::ThrowJsonError(file_, PathOf(key), "expected an array of three numbers", v);
    }
    for (size_t i = 0; i < 3; ++i) {
      (*value)[i] = CheckNumber(v[i], io::JsonPath(PathOf(key), i), lo, hi, false);
    }
  }

  double CheckNumber(const json& v, const std::string& path, double lo, double hi,
                     bool lo_open) const {
    return io::RequireNumberIn(v, file_, path, lo, hi, lo_open);
  }
  long long CheckInteger(const json& v, const std::string& path, long long lo, long long hi) const {
    if (!v.is_number_integer()) io::ThrowJsonError(file_, path, "expected an integer", v);
    if (v.is_number_unsigned() &&
        v.get<unsigned long long>() > static_cast<unsigned long long>(hi)) {
      io::ThrowJsonError(file_, path,
                         "expected an integer in [" + Format(lo) + ", " + Format(hi) + "]", v);
    }
    const long long x = v.get<long long>();
    if (x < lo || x > hi) {
      io::ThrowJsonError(file_, path,
                         "expected an integer in [" + Format(lo) + ", " + Format(hi) + "]", v);
    }
    return x;
  }
  [[noreturn]] void Fail(const char* key, const std::string& what) const {
    io::ThrowJsonError(file_, PathOf(key), what, At(key));
  }

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  template <typename T>
  static std::string Format(T x) {
    std::ostringstream s;
    s << x;
    return s.str();
  }
  const json& j_;
  const std::string& file_;
  std::string path_;
};

BinDef ParseBin(const json& j, const std::string& file) {
  BinDef bin;
  Section s(j, file, "bin", {"inner_size", "height", "wall_thickness", "friction"});
  s.Pair("inner_size", &bin.inner_size, 0.0, 20.0, true);
  s.Number("height", &bin.height, 0.0, 20.0, true);
  s.Number("wall_thickness", &bin.wall_thickness, 0.0, 1.0, true);
  s.Number("friction", &bin.friction, 0.0, 10.0);
  return bin;
}

std::vector<WorkpieceDef> DefaultWorkpieces() {
  // The paper's cell: about twenty steel parts of up to 20 cm, a mix of the library.
  std::vector<WorkpieceDef> defs;
  const std::pair<const char*, int> mix[] = {
      {"l_bracket", 3}, {"t_bar", 2},          {"u_channel", 2},  {"flange", 2},
      {"hex_nut", 2},   {"connecting_rod", 2}, {"gear_blank", 2}, {"angle_plate", 2},
      {"dowel_pin", 2}, {"clevis_pin", 1}};
  for (const auto& [name, count] : mix) {
    WorkpieceDef d;
    d.model = name;
    d.count = count;
    defs.push_back(d);
  }
  return defs;
}

std::vector<WorkpieceDef> ParseWorkpieces(const json& j, const std::string& file) {
  if (!j.is_array()) io::ThrowJsonError(file, "workpieces", "expected an array of workpieces", j);
  std::vector<WorkpieceDef> defs;
  const fs::path base = fs::path(file).parent_path();
  for (size_t i = 0; i < j.size(); ++i) {
    WorkpieceDef d;
    Section s(j[i], file, io::JsonPath("workpieces", i),
              {"model", "mesh", "unit_scale", "count", "density", "friction"});
    s.String("model", &d.model);
    s.String("mesh", &d.mesh);
    if (s.Has("model") == s.Has("mesh")) {
      io::ThrowJsonError(file, io::JsonPath("workpieces", i),
                         "expected exactly one of \"model\" or \"mesh\"", j[i]);
    }
    if (s.Has("model")) {
      try {
        BuiltinModelPath(d.model);
      } catch (const core::InputError& e) {
        s.Fail("model", e.what());
      }
    } else {
      if (d.mesh.empty()) s.Fail("mesh", "expected a mesh file path");
      fs::path mesh(d.mesh);
      if (mesh.is_relative()) mesh = base / mesh;
      std::error_code ec;
      if (!fs::is_regular_file(mesh, ec))
        s.Fail("mesh", "mesh file not found (" + mesh.string() + ")");
      d.mesh = fs::absolute(mesh, ec).lexically_normal().string();
    }
    s.Number("unit_scale", &d.unit_scale, 0.0, 1e6, true);
    s.Integer("count", &d.count, 0, 1000);
    s.Number("density", &d.density, 0.0, 1e5, true);
    s.Number("friction", &d.friction, 0.0, 10.0);
    defs.push_back(d);
  }
  return defs;
}

DropDef ParseDrop(const json& j, const std::string& file, const BinDef& bin) {
  DropDef drop;
  Section s(j, file, "drop", {"height", "region", "max_speed", "settle"});
  s.Pair("height", &drop.height, 0.0, 50.0, false);
  if (drop.height[0] > drop.height[1]) {
    s.Fail("height", "expected [lo, hi] with lo <= hi");
  }
  s.Pair("region", &drop.region, 0.0, 20.0, true);
  if (drop.region[0] > bin.inner_size[0] || drop.region[1] > bin.inner_size[1]) {
    if (s.Has("region")) s.Fail("region", "the drop region must fit inside bin.inner_size");
    drop.region = {std::min(drop.region[0], bin.inner_size[0]),
                   std::min(drop.region[1], bin.inner_size[1])};
  }
  s.Number("max_speed", &drop.max_speed, 0.0, 20.0);
  if (s.Has("settle")) {
    Section t(s.At("settle"), file, "drop.settle",
              {"velocity_threshold", "still_time", "timeout", "creep_damping"});
    t.Number("velocity_threshold", &drop.settle.velocity_threshold, 0.0, 10.0, true);
    t.Number("still_time", &drop.settle.still_time, 0.0, 100.0);
    t.Number("timeout", &drop.settle.timeout, 0.0, 1000.0, true);
    t.Number("creep_damping", &drop.settle.creep_damping, 0.0, 1000.0);
  }
  return drop;
}

PhysicsDef ParsePhysics(const json& j, const std::string& file) {
  PhysicsDef p;
  Section s(j, file, "physics",
            {"timestep", "integrator", "solver", "iterations", "tolerance", "cone", "impratio",
             "condim", "noslip_iterations", "nconmax", "njmax", "nstack", "pick"});
  s.Number("timestep", &p.timestep, 0.0, 0.1, true);
  s.Choice("integrator", &p.integrator, {"Euler", "RK4", "implicit"});
  s.Choice("solver", &p.solver, {"PGS", "CG", "Newton"});
  s.Integer("iterations", &p.iterations, 1, 100000);
  s.Number("tolerance", &p.tolerance, 0.0, 1.0);
  s.Choice("cone", &p.cone, {"pyramidal", "elliptic"});
  s.Number("impratio", &p.impratio, 0.0, 1e4, true);
  s.Integer("condim", &p.condim, 1, 6);
  if (p.condim != 1 && p.condim != 3 && p.condim != 4 && p.condim != 6) {
    s.Fail("condim", "expected 1, 3, 4 or 6");
  }
  s.Integer("noslip_iterations", &p.noslip_iterations, 0, 100000);
  s.Integer("nconmax", &p.nconmax, 0, 10000000);
  s.Integer("njmax", &p.njmax, 0, 10000000);
  s.Integer("nstack", &p.nstack, 0, 1000000000);
  if (s.Has("pick")) {
    PickPhysicsDef& k = p.pick;
    Section t(s.At("pick"), file, s.PathOf("pick"),
              {"timestep", "solver", "iterations", "tolerance", "cone", "impratio",
               "noslip_iterations", "sleep_time"});
    t.Number("timestep", &k.timestep, 0.0, 0.1, true);
    t.Choice("solver", &k.solver, {"PGS", "CG", "Newton"});
    t.Integer("iterations", &k.iterations, 1, 100000);
    t.Number("tolerance", &k.tolerance, 0.0, 1.0);
    t.Choice("cone", &k.cone, {"pyramidal", "elliptic"});
    t.Number("impratio", &k.impratio, 0.0, 1e4, true);
    t.Integer("noslip_iterations", &k.noslip_iterations, 0, 100000);
    t.Number("sleep_time", &k.sleep_time, 0.0, 60.0);
  }
  return p;
}

core::BreakpointParams ParseSilhouette(const json& j, const std::string& file) {
  core::BreakpointParams b = DefaultSilhouetteParams();
  Section s(j, file, "planner.silhouette",
            {"num_random_points", "max_random_points", "dz", "march_step", "follow_step",
             "max_distance", "bisection_accuracy", "max_unobserved_sector", "min_directions",
             "max_directions", "max_turn", "turn_step", "polyline_tolerance", "max_restarts",
             "max_measurements", "max_follow_step_ratio", "bracket_probe"});
  s.Integer("num_random_points", &b.num_random_points, 1, 1000000);
  s.Integer("max_random_points", &b.max_random_points, 1, 1000000);
  s.Number("dz", &b.dz, 0.0, 10.0, true);
  s.Number("march_step", &b.march_step, 0.0, 10.0, true);
  s.Number("follow_step", &b.follow_step, 0.0, 10.0, true);
  s.Number("max_follow_step_ratio", &b.max_follow_step_ratio, 1.0, 100.0);
  s.Number("bracket_probe", &b.bracket_probe, 0.0, 10.0);
  s.Number("max_distance", &b.max_distance, 0.0, 100.0, true);
  s.Number("bisection_accuracy", &b.bisection_accuracy, 0.0, 10.0, true);
  s.Number("max_unobserved_sector", &b.max_unobserved_sector, 0.0, 2 * core::kPi, true);
  s.Integer("min_directions", &b.min_directions, 1, 100000);
  s.Integer("max_directions", &b.max_directions, 1, 100000);
  s.Number("max_turn", &b.max_turn, 0.0, core::kPi, true);
  s.Number("turn_step", &b.turn_step, 0.0, core::kPi, true);
  s.Number("polyline_tolerance", &b.polyline_tolerance, 0.0, 10.0, true);
  s.Integer("max_restarts", &b.max_restarts, 0, 100000);
  s.Integer("max_measurements", &b.max_measurements, 1, 100000000);
  try {
    core::ValidateBreakpointParams(b);
  } catch (const core::InputError& e) {
    throw core::InputError(file + ": planner.silhouette: " + e.what());
  }
  return b;
}

PlannerDef ParsePlanner(const json& j, const std::string& file) {
  PlannerDef p;
  Section s(j, file, "planner",
            {"criterion", "min_jaw_overlap", "verify", "palm_check_spacing", "max_grasps_tried",
             "slide_step", "max_parts_tried", "silhouette"});
  s.String("criterion", &p.criterion);
  if (p.criterion.empty()) s.Fail("criterion", "expected a criterion name");
  s.String("verify", &p.verify);
  if (p.verify != "full" && p.verify != "landing") {
    s.Fail("verify", "expected \"full\" or \"landing\", got \"" + p.verify + "\"");
  }
  s.Number("palm_check_spacing", &p.palm_check_spacing, 0.002, 0.1);
  s.Integer("max_grasps_tried", &p.max_grasps_tried, 1, 1000);
  s.Number("slide_step", &p.slide_step, 0.0, 0.1);
  s.Integer("max_parts_tried", &p.max_parts_tried, 1, 100);
  // null = absent (the paper's rule), so that a sweep can compare it with overlaps.
  if (s.Has("min_jaw_overlap") && !s.At("min_jaw_overlap").is_null()) {
    s.Number("min_jaw_overlap", &p.min_jaw_overlap, 0.0, 1.0);
  }
  if (s.Has("silhouette")) p.silhouette = ParseSilhouette(s.At("silhouette"), file);
  return p;
}

DepthCameraDef ParseDepthCamera(const json& j, const std::string& file, const BinDef& bin) {
  DepthCameraDef c;
  c.position = {0.0, 0.0, bin.height + 1.25};
  Section s(j, file, "depth_camera",
            {"width", "height", "fx", "fy", "cx", "cy", "position", "look_at", "right", "min_range",
             "max_range", "frame_time", "noise"});
  s.Integer("width", &c.width, 1, 8192);
  s.Integer("height", &c.height, 1, 8192);
  // Intrinsics that are not given follow the resolution (1000 pixels at 640 wide).
  c.fx = 1000.0 * c.width / 640.0;
  s.Number("fx", &c.fx, 0.0, 1e6, true);
  c.fy = c.fx;
  s.Number("fy", &c.fy, 0.0, 1e6, true);
  c.cx = 0.5 * (c.width - 1);
  c.cy = 0.5 * (c.height - 1);
  s.Number("cx", &c.cx, -0.5, c.width - 0.5);
  s.Number("cy", &c.cy, -0.5, c.height - 0.5);
  s.Triple("position", &c.position, -100.0, 100.0);
  s.Triple("look_at", &c.look_at, -100.0, 100.0);
  s.Triple("right", &c.right, -1e3, 1e3);
  const Eigen::Vector3d position(c.position[0], c.position[1], c.position[2]);
  const Eigen::Vector3d axis = Eigen::Vector3d(c.look_at[0], c.look_at[1], c.look_at[2]) - position;
  if (axis.norm() < 1e-6) {
    if (s.Has("look_at")) s.Fail("look_at", "expected a point away from depth_camera.position");
    s.Fail("position", "expected a position away from depth_camera.look_at");
  }
  const Eigen::Vector3d right(c.right[0], c.right[1], c.right[2]);
  if (right.norm() < 1e-9 || right.normalized().cross(axis.normalized()).norm() < 1e-3) {
    if (s.Has("right")) s.Fail("right", "expected a direction not parallel to the optical axis");
    io::ThrowJsonError(file, "depth_camera",
                       "the default image direction \"right\" [1, 0, 0] is parallel to the "
                       "optical axis: give \"right\"",
                       j);
  }
  s.Number("min_range", &c.min_range, 0.0, 6.5, true);
  s.Number("max_range", &c.max_range, 0.0, 6.5, true);
  if (c.min_range >= c.max_range) {
    s.Fail(s.Has("max_range") ? "max_range" : "min_range",
           "expected min_range < max_range (" + std::to_string(c.min_range) + " and " +
               std::to_string(c.max_range) + ")");
  }
  s.Number("frame_time", &c.frame_time, 0.0, 1000.0);
  if (s.Has("noise")) {
    DepthNoiseDef& n = c.noise;
    Section t(s.At("noise"), file, s.PathOf("noise"),
              {"gamma_shape", "gaussian_sigma", "correlated_sigma", "correlated_cell",
               "max_incidence", "edge_threshold", "edge_dropout"});
    t.Number("gamma_shape", &n.gamma_shape, 0.0, 1e12);
    if (n.gamma_shape > 0.0 && n.gamma_shape < 1.0) {
      t.Fail("gamma_shape", "expected 0 (off) or a shape >= 1");
    }
    t.Number("gaussian_sigma", &n.gaussian_sigma, 0.0, 0.1);
    t.Number("correlated_sigma", &n.correlated_sigma, 0.0, 0.1);
    t.Integer("correlated_cell", &n.correlated_cell, 1, 4096);
    t.Number("max_incidence", &n.max_incidence, 0.0, 1.5707963267948966, true);
    t.Number("edge_threshold", &n.edge_threshold, 0.0, 10.0, true);
    t.Number("edge_dropout", &n.edge_dropout, 0.0, 1.0);
  }
  return c;
}

TrialsDef ParseTrials(const json& j, const std::string& file) {
  TrialsDef t;
  Section s(j, file, "trials", {"count", "seed", "threads"});
  s.Integer("count", &t.count, 1, 1000000000);
  if (s.Has("seed")) {
    const json& v = s.At("seed");
    if (!v.is_number_integer() ||
        (v.is_number_integer() && !v.is_number_unsigned() && v.get<long long>() < 0)) {
      s.Fail("seed", "expected a non-negative integer");
    }
    t.seed = v.get<std::uint64_t>();
  }
  s.Integer("threads", &t.threads, 0, 4096);
  return t;
}

// A short decimal for messages (6 significant digits).
std::string Num(double x) { return core::FormatNumber(x, 6); }

// A lower bound on a part's smallest width: the least distance between two parallel
// planes enclosing it, over all orientations. However the part lies, its extents along x
// and along y are both at least this. Sampled on a 1-degree grid of directions d (a
// hemisphere: width(d) = width(-d)); width(d) changes by at most 2 R |d - d'| (R: the
// bounding radius about the centroid) and every direction is within 1 degree of the grid,
// so the sampled minimum less 2 R x 1 degree is a bound. When the part's bounding box is
// at most `limit` thick it returns that thickness (an upper bound) without searching.
double SmallestWidthLowerBound(const Workpiece& part, double limit) {
  const double upper = (part.aabb_max - part.aabb_min).minCoeff();
  if (upper <= limit) return upper;  // it lies flat along a box axis: no need to search.
  std::vector<Eigen::Vector3d> points;
  for (const ConvexPiece& piece : part.pieces) {
    for (const core::Vec3& v : piece.vertices) points.push_back(v - part.centroid);
  }
  constexpr double kStep = 3.14159265358979323846 / 180.0;
  double sampled = upper;
  for (int i = 0; i <= 90; ++i) {
    const double theta = i * kStep;
    for (int k = 0; k < (i == 0 ? 1 : 360); ++k) {
      const double phi = k * kStep;
      const Eigen::Vector3d d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              std::cos(theta));
      double lo = 0.0, hi = 0.0;
      for (const Eigen::Vector3d& p : points) {
        const double x = p.dot(d);
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
      sampled = std::min(sampled, hi - lo);
    }
  }
  return sampled - 2.0 * part.bounding_radius * kStep;
}

// The place table beside the bin: its top must not reach over the bin's walls, where the
// transport would put parts down inside the bin or the table would cut into the wall.
void CheckTableClearsBin(const Scenario& sc, const std::string& file) {
  const Eigen::Vector2d half_bin(0.5 * sc.bin.inner_size[0] + sc.bin.wall_thickness,
                                 0.5 * sc.bin.inner_size[1] + sc.bin.wall_thickness);
  const Eigen::Vector2d lo = sc.gripper.table_center - 0.5 * sc.gripper.table_size;
  const Eigen::Vector2d hi = sc.gripper.table_center + 0.5 * sc.gripper.table_size;
  const bool apart = lo.x() >= half_bin.x() || hi.x() <= -half_bin.x() ||
                     lo.y() >= half_bin.y() || hi.y() <= -half_bin.y();
  if (apart) return;
  const std::string what =
      "the table top [" + core::FormatNumber(lo.x(), 4) + ", " + core::FormatNumber(hi.x(), 4) +
      "] x [" + core::FormatNumber(lo.y(), 4) + ", " + core::FormatNumber(hi.y(), 4) +
      "] overlaps the bin, whose walls reach +-" + core::FormatNumber(half_bin.x(), 4) +
      " x +-" + core::FormatNumber(half_bin.y(), 4) + "; move gripper.table_center";
  io::ThrowJsonError(file, "gripper.table_center", what,
                     json::array({sc.gripper.table_center.x(), sc.gripper.table_center.y()}));
}

// Parts that cannot fit the bin are a scenario mistake (every trial would report
// no_workpiece): a part wider, in its narrowest orientation, than the bin's inner width
// or length; or parts whose volume exceeds the bin's inner volume up to its walls or the
// drop height, whichever is higher (a random pile fills well under half of it).
void CheckPartsFitBin(const Scenario& sc, const std::string& file) {
  const BinDef& bin = sc.bin;
  const double narrowest = std::min(bin.inner_size[0], bin.inner_size[1]);
  const std::string bin_size =
      "bin.inner_size [" + Num(bin.inner_size[0]) + ", " + Num(bin.inner_size[1]) + "] m";
  double total_volume = 0.0;
  for (size_t i = 0; i < sc.workpieces.size(); ++i) {
    const WorkpieceDef& def = sc.workpieces[i];
    if (def.count == 0) continue;
    const Workpiece part =
        def.model.empty() ? LoadWorkpiece(def.mesh, def.unit_scale)
                          : LoadWorkpiece(BuiltinModelPath(def.model), def.unit_scale, def.model);
    const double width = SmallestWidthLowerBound(part, narrowest);
    if (width > narrowest) {
      throw core::InputError(file + ": " + io::JsonPath("workpieces", i) + ": part '" + part.name +
                             "' cannot fit " + bin_size + ": its smallest width, in any " +
                             "orientation, is at least " + Num(width) + " m");
    }
    total_volume += def.count * part.volume;
  }
  const double height = std::max(bin.height, sc.drop.height[1]);
  const double capacity = bin.inner_size[0] * bin.inner_size[1] * height;
  if (total_volume > capacity) {
    throw core::InputError(file + ": workpieces: the " + std::to_string(sc.PartCount()) +
                           " parts cannot fit the bin: their volume, " + Num(total_volume) +
                           " m^3, exceeds " + bin_size + " x max(bin.height " + Num(bin.height) +
                           ", drop.height[1] " + Num(sc.drop.height[1]) + ") m = " + Num(capacity) +
                           " m^3");
  }
}

}  // namespace

core::BreakpointParams DefaultSilhouetteParams() {
  core::BreakpointParams b;
  b.follow_step = 0.01;
  // Break points to within 1 mm (a 2 mm bracket) where the core bisects to 0.5 mm: the
  // paper's 3 mm suffices (docs/sensor.md), the edges are fitted over many break points,
  // and one bisection fewer per break point is a sixth of a pick's points
  // (docs/silhouette.md, "Bisection accuracy in the cell").
  b.bisection_accuracy = 0.002;
  return b;
}

int Scenario::PartCount() const {
  int n = 0;
  for (const WorkpieceDef& w : workpieces) n += w.count;
  return n;
}

Scenario ParseScenario(const json& j, const std::string& file) {
  Scenario sc;
  sc.file = file;
  Section s(j, file, "",
            {"description", "bin", "workpieces", "drop", "physics", "sensor", "gripper", "planner",
             "depth_camera", "trials"});
  s.String("description", &sc.description);
  if (s.Has("bin")) sc.bin = ParseBin(s.At("bin"), file);
  sc.workpieces =
      s.Has("workpieces") ? ParseWorkpieces(s.At("workpieces"), file) : DefaultWorkpieces();
  if (sc.PartCount() < 1 || sc.PartCount() > 1000) {
    io::ThrowJsonError(file, "workpieces",
                       "expected 1 to 1000 parts in total (sum of counts), got " +
                           std::to_string(sc.PartCount()) + " in",
                       s.Has("workpieces") ? s.At("workpieces") : json::array());
  }
  sc.drop = ParseDrop(s.Has("drop") ? s.At("drop") : json::object(), file, sc.bin);
  CheckPartsFitBin(sc, file);
  if (s.Has("physics")) sc.physics = ParsePhysics(s.At("physics"), file);
  sc.sensor = ParseSensorDef(s.Has("sensor") ? s.At("sensor") : json::object(), file, "sensor");
  sc.gripper =
      ParseGripperDef(s.Has("gripper") ? s.At("gripper") : json::object(), file, "gripper");
  CheckTableClearsBin(sc, file);
  if (s.Has("planner")) sc.planner = ParsePlanner(s.At("planner"), file);
  sc.depth_camera =
      ParseDepthCamera(s.Has("depth_camera") ? s.At("depth_camera") : json::object(), file, sc.bin);
  if (s.Has("trials")) sc.trials = ParseTrials(s.At("trials"), file);
  return sc;
}

Scenario LoadScenario(const std::string& path) {
  std::error_code error;
  core::ThrowUnless(!std::filesystem::is_directory(path, error),
                    path + ": cannot read scenario file: it is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  core::ThrowUnless(static_cast<bool>(in), path + ": cannot read scenario file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return ParseScenario(io::ParseJsonOrThrow(buffer.str(), path), path);
}

namespace {

json WorkpiecesToJson(const std::vector<WorkpieceDef>& workpieces) {
  json all = json::array();
  for (const WorkpieceDef& w : workpieces) {
    json e;
    if (!w.model.empty())
      e["model"] = w.model;
    else
      e["mesh"] = w.mesh;
    e["unit_scale"] = w.unit_scale;
    e["count"] = w.count;
    e["density"] = w.density;
    e["friction"] = w.friction;
    all.push_back(e);
  }
  return all;
}

json DropToJson(const DropDef& drop) {
  return {{"height", drop.height},
          {"region", drop.region},
          {"max_speed", drop.max_speed},
          {"settle",
           {{"velocity_threshold", drop.settle.velocity_threshold},
            {"still_time", drop.settle.still_time},
            {"timeout", drop.settle.timeout},
            {"creep_damping", drop.settle.creep_damping}}}};
}

json PhysicsToJson(const PhysicsDef& p) {
  return {{"timestep", p.timestep},
          {"integrator", p.integrator},
          {"solver", p.solver},
          {"iterations", p.iterations},
          {"tolerance", p.tolerance},
          {"cone", p.cone},
          {"impratio", p.impratio},
          {"condim", p.condim},
          {"noslip_iterations", p.noslip_iterations},
          {"nconmax", p.nconmax},
          {"njmax", p.njmax},
          {"nstack", p.nstack},
          {"pick",
           {{"timestep", p.pick.timestep},
            {"solver", p.pick.solver},
            {"iterations", p.pick.iterations},
            {"tolerance", p.pick.tolerance},
            {"cone", p.pick.cone},
            {"impratio", p.pick.impratio},
            {"noslip_iterations", p.pick.noslip_iterations},
            {"sleep_time", p.pick.sleep_time}}}};
}

json PlannerToJson(const PlannerDef& planner) {
  const core::BreakpointParams& b = planner.silhouette;
  json out = {{"criterion", planner.criterion},
              {"silhouette",
               {{"num_random_points", b.num_random_points},
                {"max_random_points", b.max_random_points},
                {"dz", b.dz},
                {"march_step", b.march_step},
                {"follow_step", b.follow_step},
                {"max_follow_step_ratio", b.max_follow_step_ratio},
                {"bracket_probe", b.bracket_probe},
                {"max_distance", b.max_distance},
                {"bisection_accuracy", b.bisection_accuracy},
                {"max_unobserved_sector", b.max_unobserved_sector},
                {"min_directions", b.min_directions},
                {"max_directions", b.max_directions},
                {"max_turn", b.max_turn},
                {"turn_step", b.turn_step},
                {"polyline_tolerance", b.polyline_tolerance},
                {"max_restarts", b.max_restarts},
                {"max_measurements", b.max_measurements}}}};
  if (planner.min_jaw_overlap != core::kPaperJawRule) {
    out["min_jaw_overlap"] = planner.min_jaw_overlap;
  }
  if (planner.verify != "full") out["verify"] = planner.verify;
  const PlannerDef defaults;
  if (planner.palm_check_spacing != defaults.palm_check_spacing) {
    out["palm_check_spacing"] = planner.palm_check_spacing;
  }
  if (planner.max_grasps_tried != defaults.max_grasps_tried) {
    out["max_grasps_tried"] = planner.max_grasps_tried;
  }
  if (planner.slide_step != defaults.slide_step) out["slide_step"] = planner.slide_step;
  if (planner.max_parts_tried != defaults.max_parts_tried) {
    out["max_parts_tried"] = planner.max_parts_tried;
  }
  return out;
}

json DepthCameraToJson(const DepthCameraDef& c) {
  return {{"width", c.width},
          {"height", c.height},
          {"fx", c.fx},
          {"fy", c.fy},
          {"cx", c.cx},
          {"cy", c.cy},
          {"position", c.position},
          {"look_at", c.look_at},
          {"right", c.right},
          {"min_range", c.min_range},
          {"max_range", c.max_range},
          {"frame_time", c.frame_time},
          {"noise",
           {{"gamma_shape", c.noise.gamma_shape},
            {"gaussian_sigma", c.noise.gaussian_sigma},
            {"correlated_sigma", c.noise.correlated_sigma},
            {"correlated_cell", c.noise.correlated_cell},
            {"max_incidence", c.noise.max_incidence},
            {"edge_threshold", c.noise.edge_threshold},
            {"edge_dropout", c.noise.edge_dropout}}}};
}

}  // namespace

json ScenarioToJson(const Scenario& sc) {
  json j;
  j["description"] = sc.description;
  j["bin"] = {{"inner_size", sc.bin.inner_size},
              {"height", sc.bin.height},
              {"wall_thickness", sc.bin.wall_thickness},
              {"friction", sc.bin.friction}};
  j["workpieces"] = WorkpiecesToJson(sc.workpieces);
  j["drop"] = DropToJson(sc.drop);
  j["physics"] = PhysicsToJson(sc.physics);
  j["sensor"] = SensorDefToJson(sc.sensor);
  j["gripper"] = GripperDefToJson(sc.gripper);
  j["planner"] = PlannerToJson(sc.planner);
  j["depth_camera"] = DepthCameraToJson(sc.depth_camera);
  j["trials"] = {
      {"count", sc.trials.count}, {"seed", sc.trials.seed}, {"threads", sc.trials.threads}};
  return j;
}

std::string DefaultScenarioPath() {
  const std::string dir = FindDataDir("scenarios");
  core::ThrowUnless(!dir.empty(),
                    "cannot find scenarios/paper.json: pass --scenario or set BINPICK_SOURCE_DIR "
                    "to the binpick source tree");
  return (fs::path(dir) / "paper.json").string();
}

core::Grasper PlannerGrasper(const Scenario& scenario) {
  core::Grasper g = ToGrasper(scenario.gripper);
  g.min_jaw_overlap = scenario.planner.min_jaw_overlap;
  return g;
}

}  // namespace binpick::sim
