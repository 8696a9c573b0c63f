#include "sim/pick/gripper_def.h"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/json_checks.h"

namespace binpick::sim {
namespace {

using nlohmann::json;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Reads optional keys of one JSON object into fields, checking types and ranges.
class SectionReader {
 public:
  SectionReader(const json& j, const std::string& file, const std::string& path)
      : j_(j), file_(file), path_(path) {}

  // A number in [lo, hi] (or (lo, hi] when lo_open) into `out` if `key` is present.
  void Number(const char* key, double* out, double lo, double hi, bool lo_open = false) {
    const auto it = j_.find(key);
    if (it == j_.end()) return;
    *out = io::RequireNumberIn(*it, file_, io::JsonPath(path_, key), lo, hi, lo_open);
  }

  // An integer in [lo, hi].
  void Integer(const char* key, int* out, int lo, int hi) {
    const auto it = j_.find(key);
    if (it == j_.end()) return;
    const std::string path = io::JsonPath(path_, key);
    const std::string what =
        "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!it->is_number_integer()) {
      // Accept 4.0 but not 4.5 or "4".
      if (!it->is_number_float()) io::ThrowJsonError(file_, path, what, *it);
      const double v = it->get<double>();
      if (!std::isfinite(v) || std::floor(v) != v) io::ThrowJsonError(file_, path, what, *it);
    }
    const double value = it->get<double>();
    if (value < lo || value > hi) io::ThrowJsonError(file_, path, what, *it);
    *out = static_cast<int>(value);
  }

  // A fixed-size array of finite numbers, each in [lo, hi] (or (lo, hi]).
  template <int N>
  void Vector(const char* key, Eigen::Matrix<double, N, 1>* out, double lo, double hi,
              bool lo_open = false) {
    const auto it = j_.find(key);
    if (it == j_.end()) return;
    const std::string path = io::JsonPath(path_, key);
    if (!it->is_array() || it->size() != static_cast<size_t>(N)) {
      io::ThrowJsonError(file_, path, "expected an array of " + std::to_string(N) + " numbers", *it);
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) {
      const json& e = (*it)[static_cast<size_t>(i)];
      const std::string ep = io::JsonPath(path, static_cast<size_t>(i));
      v[i] = io::RequireNumberIn(e, file_, ep, lo, hi, lo_open);
    }
    *out = v;
  }

  // true or false into `out` if `key` is present.
  void Bool(const char* key, bool* out) {
    const auto it = j_.find(key);
    if (it == j_.end()) return;
    if (!it->is_boolean()) {
      io::ThrowJsonError(file_, io::JsonPath(path_, key), "expected true or false", *it);
    }
    *out = it->get<bool>();
  }

  const json* Child(const char* key) const {
    const auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  std::string ChildPath(const char* key) const { return io::JsonPath(path_, key); }

 private:

  const json& j_;
  const std::string& file_;
  std::string path_;
};

PadPhysicsDef ParsePad(const json& j, const std::string& file, const std::string& path) {
  io::RequireObjectWithKeys(
      j,
      {"condim", "torsional_friction", "rolling_friction", "solref_timeconst", "solref_dampratio",
       "solimp_dmin", "solimp_dmax", "solimp_width", "margin"},
      file, path);
  PadPhysicsDef pad;
  SectionReader r(j, file, path);
  r.Integer("condim", &pad.condim, 1, 6);
  if (pad.condim != 1 && pad.condim != 3 && pad.condim != 4 && pad.condim != 6) {
    io::ThrowJsonError(file, io::JsonPath(path, "condim"), "expected 1, 3, 4 or 6", j.at("condim"));
  }
  r.Number("torsional_friction", &pad.torsional_friction, 0.0, 1.0);
  r.Number("rolling_friction", &pad.rolling_friction, 0.0, 1.0);
  r.Number("solref_timeconst", &pad.solref_timeconst, 0.0, 1.0, true);
  r.Number("solref_dampratio", &pad.solref_dampratio, 0.0, 100.0, true);
  r.Number("solimp_dmin", &pad.solimp_dmin, 0.0, 0.9999, true);
  r.Number("solimp_dmax", &pad.solimp_dmax, 0.0, 0.9999, true);
  r.Number("solimp_width", &pad.solimp_width, 0.0, 1.0, true);
  r.Number("margin", &pad.margin, 0.0, 0.1);
  if (pad.solimp_dmin > pad.solimp_dmax) {
    io::ThrowJsonError(file, io::JsonPath(path, "solimp_dmin"),
                   "must not exceed solimp_dmax (" + std::to_string(pad.solimp_dmax) + ")",
                   pad.solimp_dmin);
  }
  return pad;
}

ShakeDef ParseShake(const json& j, const std::string& file, const std::string& path) {
  io::RequireObjectWithKeys(j, {"amplitude", "frequency", "cycles"}, file, path);
  ShakeDef shake;
  SectionReader r(j, file, path);
  r.Number("amplitude", &shake.amplitude, 0.0, 0.2);
  r.Number("frequency", &shake.frequency, 0.0, 50.0, true);
  r.Integer("cycles", &shake.cycles, 0, 100);
  return shake;
}

}  // namespace

core::Grasper ToGrasper(const GripperDef& def) {
  core::Grasper g;
  g.finger_length = def.finger_length;
  g.finger_thickness = def.finger_thickness;
  g.max_opening = def.max_opening;
  g.friction = def.pad_friction;
  return g;
}

namespace {

// The fingers, their pads and the hand's masses.
void ReadFingers(SectionReader& r, const std::string& file, GripperDef* out) {
  GripperDef& def = *out;
  r.Number("finger_length", &def.finger_length, 0.0, 1.0, true);
  r.Number("finger_thickness", &def.finger_thickness, 0.0, 0.2, true);
  r.Number("finger_depth", &def.finger_depth, 0.0, 1.0, true);
  r.Number("max_opening", &def.max_opening, 0.0, 1.0, true);
  r.Number("grip_force", &def.grip_force, 0.0, 1.0e4, true);
  r.Number("closing_speed", &def.closing_speed, 0.0, 1.0, true);
  r.Number("pad_friction", &def.pad_friction, 0.0, 10.0);
  r.Number("finger_mass", &def.finger_mass, 0.0, 100.0, true);
  r.Number("hand_mass", &def.hand_mass, 0.0, 1000.0, true);
  r.Number("finger_stiffness", &def.finger_stiffness, 0.0, 1.0e7, true);
  r.Number("finger_armature", &def.finger_armature, 0.0, 1000.0);
  r.Number("finger_damping", &def.finger_damping, 0.0, 1.0e6);
  if (const json* pad = r.Child("pad")) def.pad = ParsePad(*pad, file, r.ChildPath("pad"));
}

// Speeds, heights and times of the pick's motions.
void ReadMotion(SectionReader& r, const std::string& file, GripperDef* out) {
  GripperDef& def = *out;
  r.Number("descent_speed", &def.descent_speed, 0.0, 10.0, true);
  r.Number("lift_speed", &def.lift_speed, 0.0, 10.0, true);
  r.Number("transport_speed", &def.transport_speed, 0.0, 10.0, true);
  r.Number("hand_acceleration", &def.hand_acceleration, 0.0, 100.0, true);
  r.Number("insertion_depth", &def.insertion_depth, 0.0, 1.0);
  r.Number("guarded_height", &def.guarded_height, 0.0, 1.0);
  r.Bool("hold_check", &def.hold_check);
  r.Bool("lift_check", &def.lift_check);
  r.Integer("lift_check_looks", &def.lift_check_looks, 1, 2);
  r.Number("landing_clearance", &def.landing_clearance, 0.0, 0.1);
  r.Number("approach_margin", &def.approach_margin, 0.0, 0.1);
  r.Number("lift_height", &def.lift_height, 0.0, 5.0, true);
  r.Number("hold_time", &def.hold_time, 0.0, 60.0);
  if (const json* shake = r.Child("shake")) {
    def.shake = ParseShake(*shake, file, r.ChildPath("shake"));
  }
  r.Number("close_timeout", &def.close_timeout, 0.0, 60.0, true);
  r.Number("settle_time", &def.settle_time, 0.0, 60.0);
  r.Number("max_extra_settle_time", &def.max_extra_settle_time, 0.0, 60.0);
  r.Vector<3>("park_position", &def.park_position, -100.0, 100.0);
}

// The table the parts are placed on.
void ReadTable(SectionReader& r, GripperDef* out) {
  GripperDef& def = *out;
  r.Vector<2>("table_center", &def.table_center, -100.0, 100.0);
  r.Vector<2>("table_size", &def.table_size, 0.0, 100.0, true);
  r.Number("table_height", &def.table_height, 0.0, 10.0);
  r.Number("place_clearance", &def.place_clearance, 0.0, 0.1);
  r.Number("place_speed", &def.place_speed, 0.0, 10.0, true);
}

}  // namespace

GripperDef ParseGripperDef(const nlohmann::json& j, const std::string& file,
                           const std::string& json_path) {
  io::RequireObjectWithKeys(j,
                        {"finger_length",
                         "finger_thickness",
                         "finger_depth",
                         "max_opening",
                         "grip_force",
                         "closing_speed",
                         "pad_friction",
                         "finger_mass",
                         "hand_mass",
                         "finger_stiffness",
                         "finger_armature",
                         "finger_damping",
                         "pad",
                         "descent_speed",
                         "lift_speed",
                         "transport_speed",
                         "hand_acceleration",
                         "insertion_depth",
                         "guarded_height",
                         "hold_check",
                         "lift_check",
                         "lift_check_looks",
                         "landing_clearance",
                         "approach_margin",
                         "lift_height",
                         "hold_time",
                         "shake",
                         "close_timeout",
                         "settle_time",
                         "max_extra_settle_time",
                         "park_position",
                         "table_center",
                         "table_size",
                         "table_height",
                         "place_clearance",
                         "place_speed"},
                        file, json_path);
  GripperDef def;
  SectionReader r(j, file, json_path);
  ReadFingers(r, file, &def);
  ReadMotion(r, file, &def);
  ReadTable(r, &def);
  // Cross-field checks.
  if (def.park_position.z() <= def.table_height) {
    io::ThrowJsonError(
        file, io::JsonPath(json_path, "park_position"),
        "the park position must be above the table top (table_height " +
            std::to_string(def.table_height) + ")",
        j.contains("park_position") ? j.at("park_position") : json(def.park_position.z()));
  }
  return def;
}

nlohmann::json GripperDefToJson(const GripperDef& def) {
  const PadPhysicsDef& p = def.pad;
  return json{
      {"finger_length", def.finger_length},
      {"finger_thickness", def.finger_thickness},
      {"finger_depth", def.finger_depth},
      {"max_opening", def.max_opening},
      {"grip_force", def.grip_force},
      {"closing_speed", def.closing_speed},
      {"pad_friction", def.pad_friction},
      {"finger_mass", def.finger_mass},
      {"hand_mass", def.hand_mass},
      {"finger_stiffness", def.finger_stiffness},
      {"finger_armature", def.finger_armature},
      {"finger_damping", def.finger_damping},
      {"pad",
       {{"condim", p.condim},
        {"torsional_friction", p.torsional_friction},
        {"rolling_friction", p.rolling_friction},
        {"solref_timeconst", p.solref_timeconst},
        {"solref_dampratio", p.solref_dampratio},
        {"solimp_dmin", p.solimp_dmin},
        {"solimp_dmax", p.solimp_dmax},
        {"solimp_width", p.solimp_width},
        {"margin", p.margin}}},
      {"descent_speed", def.descent_speed},
      {"lift_speed", def.lift_speed},
      {"transport_speed", def.transport_speed},
      {"hand_acceleration", def.hand_acceleration},
      {"insertion_depth", def.insertion_depth},
      {"guarded_height", def.guarded_height},
      {"hold_check", def.hold_check},
      {"lift_check", def.lift_check},
      {"lift_check_looks", def.lift_check_looks},
      {"landing_clearance", def.landing_clearance},
      {"approach_margin", def.approach_margin},
      {"lift_height", def.lift_height},
      {"hold_time", def.hold_time},
      {"shake",
       {{"amplitude", def.shake.amplitude},
        {"frequency", def.shake.frequency},
        {"cycles", def.shake.cycles}}},
      {"close_timeout", def.close_timeout},
      {"settle_time", def.settle_time},
      {"max_extra_settle_time", def.max_extra_settle_time},
      {"park_position", {def.park_position.x(), def.park_position.y(), def.park_position.z()}},
      {"table_center", {def.table_center.x(), def.table_center.y()}},
      {"table_size", {def.table_size.x(), def.table_size.y()}},
      {"table_height", def.table_height},
      {"place_clearance", def.place_clearance},
      {"place_speed", def.place_speed},
  };
}

}  // namespace binpick::sim
