// The laser range sensor on a live pile, one point or many per call, and break-point
// following on it.
#include <limits>

#include "bindings.h"
#include "core/errors.h"
#include "sim/pick/silhouette_trial.h"
#include "sim/sensor/laser_sensor.h"

namespace binpick::python {
namespace {

struct Laser {
  Laser(std::shared_ptr<Pile> p, std::uint64_t seed)
      : pile(std::move(p)),
        sensor(pile->model(), *pile->result.data, pile->cell->scenario.scenario.sensor, seed,
               pile->cell->gripper_bodies) {}
  std::shared_ptr<Pile> pile;  // keeps the state the sensor reads alive
  sim::LaserSensor sensor;
};

py::dict StatsToPython(const sim::LaserStats& s) {
  py::dict d;
  d["points"] = s.points;
  d["returns"] = s.returns;
  d["sensor_time_s"] = s.sensor_time;
  d["slew_time_s"] = s.slew_time;
  return d;
}

// (points N x 3 with NaN where there is no return, valid N, time_s N).
py::tuple MeasureMany(Laser& laser, py::handle targets) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(targets);
  core::ThrowUnless(a && a.ndim() == 2 && (a.shape(1) == 2 || a.shape(1) == 3),
                    "targets: expected an N x 2 or N x 3 array of (x, y[, z]), got " +
                        std::string(py::str(py::repr(targets))).substr(0, 80));
  const auto in = a.unchecked<2>();
  const py::ssize_t n = in.shape(0);
  py::array_t<double> points({n, py::ssize_t{3}}), times(n);
  py::array_t<bool> valid(n);
  auto p = points.mutable_unchecked<2>();
  auto v = valid.mutable_unchecked<1>();
  auto t = times.mutable_unchecked<1>();
  std::vector<core::Vec2> xy(static_cast<size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i) xy[static_cast<size_t>(i)] = core::Vec2(in(i, 0), in(i, 1));
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) {
      const sim::LaserMeasurement r = laser.sensor.MeasureDetailed(xy[static_cast<size_t>(i)]);
      const bool ok = r.status == sim::LaserStatus::kOk;
      for (py::ssize_t k = 0; k < 3; ++k) {
        p(i, k) = ok ? r.p_WS[k] : std::numeric_limits<double>::quiet_NaN();
      }
      v(i) = ok;
      t(i) = r.time;
    }
  }
  return py::make_tuple(points, valid, times);
}

py::dict SilhouetteOf(const Pile& pile, std::uint64_t seed, std::int64_t index) {
  const sim::Scenario& scenario = pile.cell->scenario.scenario;
  sim::TrialSilhouette t;
  {
    py::gil_scoped_release release;
    t = sim::ExtractTrialSilhouette(pile.model(), *pile.result.data, scenario,
                                    scenario.planner.silhouette, pile.cell->gripper_bodies, seed,
                                    index);
  }
  const core::BreakpointResult& r = t.result;
  py::dict d;
  d["status"] = core::BreakpointStatusName(r.status);
  d["reason"] = r.reason;
  d["origin"] = py::make_tuple(r.origin_W.x(), r.origin_W.y(), r.origin_W.z());
  d["contours"] = ContoursToPython(r.silhouette);
  d["measurements"] = r.measurements;
  d["restarts"] = r.restarts;
  d["points"] = t.stats.points;
  d["returns"] = t.stats.returns;
  d["sensor_time_s"] = t.stats.sensor_time;
  return d;
}

}  // namespace

void BindSensor(py::module_& m) {
  py::class_<Laser, std::shared_ptr<Laser>>(
      m, "Laser",
      "The paper's laser range sensor over a pile (the gripper is not seen). Measurement k's\n"
      "noise comes from (seed, k): the same seed and requests give the same points.")
      .def("measure", &MeasureMany, py::arg("targets"),
           "Measures at every (x, y) of an N x 2 or N x 3 array (z is ignored: the sensor\n"
           "aims at x, y). Returns (points N x 3, NaN without a return; valid N bool;\n"
           "time_s N: each point's sensor time, slew included).")
      .def(
          "measure_one",
          [](Laser& l, double x, double y) -> py::object {
            const std::optional<core::Vec3> p = l.sensor.Measure(core::Vec2(x, y));
            if (!p) return py::none();
            return py::make_tuple(p->x(), p->y(), p->z());
          },
          py::arg("x"), py::arg("y"), "One measurement: (x, y, z) or None (no return).")
      .def_property_readonly(
          "stats", [](const Laser& l) { return StatsToPython(l.sensor.stats()); },
          "points requested, returns, sensor_time_s and slew_time_s so far.")
      .def("reset_stats", [](Laser& l) { l.sensor.ResetStats(); });

  py::class_<Pile, std::shared_ptr<Pile>> pile =
      py::reinterpret_borrow<py::class_<Pile, std::shared_ptr<Pile>>>(m.attr("Pile"));
  pile.def(
      "laser",
      [](const std::shared_ptr<Pile>& p, py::object seed) {
        const std::uint64_t s = seed.is_none()
                                    ? sim::TrialStreamSeed(p->seed, p->index, sim::kSilhouetteSensorStream)
                                    : seed.cast<std::uint64_t>();
        return std::make_shared<Laser>(p, s);
      },
      py::arg("seed") = py::none(),
      "A laser sensor over this pile (default seed: the trial's silhouette stream).\n"
      "Call it again after the pile moved (after execute()).");
  pile.def(
      "silhouette",
      [](const Pile& p, py::object seed, py::object index) {
        return SilhouetteOf(p, seed.is_none() ? p.seed : seed.cast<std::uint64_t>(),
                            index.is_none() ? p.index : index.cast<std::int64_t>());
      },
      py::arg("seed") = py::none(), py::arg("index") = py::none(),
      "Break-point following on this pile with the laser, as `binpick silhouette --scenario`\n"
      "does for trial (seed, index): status, reason, origin, contours (polylines as N x 2\n"
      "arrays, part on the left), measurements, points, returns, sensor_time_s.");
}

}  // namespace binpick::python
