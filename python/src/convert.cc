// JSON <-> Python, numpy arrays of points, polygons and grasps from Python.
#include <cmath>

#include "bindings.h"
#include "core/errors.h"
#include "sim/pick/external_planner.h"

namespace binpick::python {
namespace {

template <typename Json>
py::object ToPythonT(const Json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.template get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.template get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.template get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.template get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.template get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list list;
      for (const auto& v : j) list.append(ToPythonT(v));
      return list;
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (const auto& item : j.items()) dict[py::str(item.key())] = ToPythonT(item.value());
      return dict;
    }
    default:
      return py::none();
  }
}

}  // namespace

py::object ToPython(const nlohmann::json& j) { return ToPythonT(j); }
py::object ToPython(const nlohmann::ordered_json& j) { return ToPythonT(j); }

nlohmann::json FromPython(py::handle h, const std::string& where) {
  if (h.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(h)) return h.cast<bool>();
  if (py::isinstance<py::int_>(h)) return h.cast<std::int64_t>();
  if (py::isinstance<py::float_>(h)) return h.cast<double>();
  if (py::isinstance<py::str>(h)) return h.cast<std::string>();
  if (py::isinstance<py::dict>(h)) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& item : h.cast<py::dict>()) {
      const std::string key = py::str(item.first);
      out[key] = FromPython(item.second, where + "." + key);
    }
    return out;
  }
  if (py::isinstance<py::array>(h) || py::hasattr(h, "tolist")) {
    return FromPython(h.attr("tolist")(), where);  // numpy arrays and scalars
  }
  if (py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h)) {
    nlohmann::json out = nlohmann::json::array();
    std::size_t i = 0;
    for (const auto& v : h) out.push_back(FromPython(v, where + "[" + std::to_string(i++) + "]"));
    return out;
  }
  throw core::InputError(where + ": expected a JSON value, got a " +
                         std::string(py::str(h.get_type().attr("__name__"))));
}

py::array_t<double> Rows3(const std::vector<Eigen::Vector3d>& points) {
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto a = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    for (py::ssize_t k = 0; k < 3; ++k) a(i, k) = points[static_cast<size_t>(i)][k];
  }
  return out;
}

py::list ContoursToPython(const core::Silhouette& silhouette) {
  py::list contours;
  for (const core::Contour& c : silhouette.contours) {
    py::array_t<double> points({static_cast<py::ssize_t>(c.points.size()), py::ssize_t{2}});
    auto a = points.mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < a.shape(0); ++i) {
      a(i, 0) = c.points[static_cast<size_t>(i)].x();
      a(i, 1) = c.points[static_cast<size_t>(i)].y();
    }
    py::dict d;
    d["points"] = points;
    d["closed"] = c.closed;
    contours.append(d);
  }
  return contours;
}

core::Silhouette SilhouetteFromPython(py::handle polygons) {
  py::handle list = polygons;
  py::object inner;
  if (py::isinstance<py::dict>(polygons)) {
    py::dict d = polygons.cast<py::dict>();
    core::ThrowUnless(d.contains("contours"), "polygons: expected a dict with \"contours\"");
    inner = d["contours"];
    list = inner;
  }
  core::Silhouette s;
  std::size_t k = 0;
  for (const auto& item : list) {
    const std::string at = "polygons[" + std::to_string(k++) + "]";
    core::Contour c;
    py::object pts = py::reinterpret_borrow<py::object>(item);
    if (py::isinstance<py::dict>(item)) {
      py::dict d = item.cast<py::dict>();
      core::ThrowUnless(d.contains("points"), at + ": expected \"points\"");
      pts = d["points"];
      if (d.contains("closed")) c.closed = d["closed"].cast<bool>();
    }
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(pts);
    core::ThrowUnless(a && a.ndim() == 2 && a.shape(1) == 2,
                      at + ": expected an N x 2 array of points, got " +
                          std::string(py::str(py::repr(pts))).substr(0, 80));
    const auto r = a.unchecked<2>();
    for (py::ssize_t i = 0; i < r.shape(0); ++i) {
      core::ThrowUnless(std::isfinite(r(i, 0)) && std::isfinite(r(i, 1)),
                        at + "[" + std::to_string(i) + "]: expected finite coordinates");
      c.points.emplace_back(r(i, 0), r(i, 1));
    }
    s.contours.push_back(std::move(c));
  }
  return s;
}

sim::PlannedGrasp GraspFromPython(py::handle grasp) {
  sim::PlannedGrasp g;
  if (py::isinstance<py::dict>(grasp)) {
    std::string error;
    const nlohmann::json reply = {{"grasps", {FromPython(grasp, "grasp")}}};
    std::vector<sim::PlannedGrasp> parsed = sim::ParsePlannerReply(reply.dump(), &error);
    core::ThrowUnless(error.empty() && parsed.size() == 1, "grasp: " + error);
    return parsed[0];
  }
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(grasp);
  core::ThrowUnless(a && a.ndim() == 1 && a.shape(0) == 5,
                    "grasp: expected (x, y, z, theta, opening) or a dict, got " +
                        std::string(py::str(py::repr(grasp))).substr(0, 80));
  const auto r = a.unchecked<1>();
  for (py::ssize_t i = 0; i < 5; ++i) {
    core::ThrowUnless(std::isfinite(r(i)), "grasp: expected finite numbers, got " +
                                               std::string(py::str(py::repr(grasp))));
  }
  core::ThrowUnless(r(4) > 0.0, "grasp: expected an opening > 0 (m), got " + std::to_string(r(4)));
  g.position_W = Eigen::Vector3d(r(0), r(1), r(2));
  g.approach_W = Eigen::Vector3d(0.0, 0.0, -1.0);
  g.closing_W = Eigen::Vector3d(-std::sin(r(3)), std::cos(r(3)), 0.0);
  g.opening = r(4);
  return g;
}

}  // namespace binpick::python
