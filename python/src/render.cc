// Off-screen snapshots of a pile (OSMesa) as H x W x 3 uint8 arrays.
#include <cstring>

#include "bindings.h"
#include "core/errors.h"
#include "sim/render/gl_context.h"
#include "sim/render/renderer.h"

namespace binpick::python {
namespace {

sim::RenderCamera ViewCamera(const sim::Scenario& s, const std::string& view, double aspect) {
  if (view == "top") return sim::TopBinCamera(s.bin, aspect);
  if (view == "oblique") return sim::ObliqueBinCamera(s.bin);
  if (view == "table") return sim::TableCamera(s.gripper);
  throw core::InputError("view: expected 'top', 'oblique' or 'table', got '" + view + "'");
}

py::array_t<std::uint8_t> Render(const Pile& p, int width, int height, const std::string& view,
                                 bool shadows) {
  core::ThrowUnless(width >= 1 && height >= 1 && width <= sim::kMaxRenderSize &&
                        height <= sim::kMaxRenderSize,
                    "render: expected 1 <= width, height <= " + std::to_string(sim::kMaxRenderSize) +
                        ", got " + std::to_string(width) + " x " + std::to_string(height));
  const sim::RenderCamera camera =
      ViewCamera(p.cell->scenario.scenario, view, static_cast<double>(width) / height);
  sim::Image image;
  {
    py::gil_scoped_release release;
    // One context per thread, made once (creating one costs more than a small picture).
    thread_local std::unique_ptr<sim::GlContext> context;
    if (!context) context = std::make_unique<sim::GlContext>();
    context->MakeCurrent();
    sim::Renderer renderer(p.model(), width, height);
    sim::RenderOptions options;
    options.shadows = shadows;
    image = renderer.Render(*p.result.data, camera, {}, options);
  }
  py::array_t<std::uint8_t> out({static_cast<py::ssize_t>(image.height),
                                 static_cast<py::ssize_t>(image.width), py::ssize_t{3}});
  std::memcpy(out.mutable_data(), image.rgb.data(), image.rgb.size());
  return out;
}

}  // namespace

void BindRender(py::module_& m) {
  py::class_<Pile, std::shared_ptr<Pile>> pile =
      py::reinterpret_borrow<py::class_<Pile, std::shared_ptr<Pile>>>(m.attr("Pile"));
  pile.def("render", &Render, py::arg("width") = 640, py::arg("height") = 480,
           py::arg("view") = "oblique", py::arg("shadows") = false,
           "A snapshot of the pile's current state (OSMesa, off-screen): an H x W x 3 uint8\n"
           "RGB array, rows top to bottom. view: 'top', 'oblique' or 'table'.");
}

}  // namespace binpick::python
