// The _binpick extension module: the C++ library under the `binpick` Python package.
#include "bindings.h"
#include "core/errors.h"

PYBIND11_MODULE(_binpick, m) {
  namespace bp = binpick::python;
  m.doc() = "binpick's C++ library (the `binpick` package wraps it; see docs/python.md)";
  // Bad input (a JSON path and the value in the message) is a ValueError.
  pybind11::register_exception<binpick::core::InputError>(m, "InputError", PyExc_ValueError);
  bp::BindScenario(m);
  bp::BindPile(m);
  bp::BindSensor(m);
  bp::BindPlanner(m);
  bp::BindDepth(m);
  bp::BindPick(m);
  bp::BindTrials(m);
  bp::BindRender(m);
}
