// The simulated depth camera: a frame of a pile as H x W float32 metres, its intrinsics,
// pose and point cloud.
#include "bindings.h"
#include "core/depth/depth_image.h"
#include "sim/pick/silhouette_trial.h"
#include "sim/sensor/capture_io.h"
#include "sim/sensor/depth_camera.h"

namespace binpick::python {

sim::DepthFrame CaptureFrame(const sim::Scene& scene, const mjData& state, std::uint64_t seed) {
  const sim::DepthCamera camera(scene.model(), scene.scenario().depth_camera);
  return camera.Capture(state, seed);
}

py::dict FrameToPython(const core::DepthImage& image) {
  const py::ssize_t h = image.height(), w = image.width();
  py::array_t<float> depth({h, w});
  auto d = depth.mutable_unchecked<2>();
  for (py::ssize_t v = 0; v < h; ++v) {
    for (py::ssize_t u = 0; u < w; ++u) {
      d(v, u) = static_cast<float>(image.At(static_cast<int>(u), static_cast<int>(v)));
    }
  }
  py::array_t<double> pose({py::ssize_t{4}, py::ssize_t{4}});
  auto p = pose.mutable_unchecked<2>();
  const Eigen::Matrix4d X = image.X_WC.matrix();
  for (py::ssize_t r = 0; r < 4; ++r) {
    for (py::ssize_t c = 0; c < 4; ++c) p(r, c) = X(r, c);
  }
  py::dict out;
  out["depth"] = depth;
  out["intrinsics"] = ToPython(sim::IntrinsicsJson(image.intrinsics));
  out["camera_pose"] = pose;
  out["points"] = Rows3(core::DepthImagePointsW(image));
  return out;
}

void BindDepth(py::module_& m) {
  py::class_<Pile, std::shared_ptr<Pile>> pile =
      py::reinterpret_borrow<py::class_<Pile, std::shared_ptr<Pile>>>(m.attr("Pile"));
  pile.def(
      "capture",
      [](const Pile& p, py::object seed, bool ideal) {
        const std::uint64_t s = seed.is_none()
                                    ? sim::TrialStreamSeed(p.seed, p.index, sim::kDepthCameraStream)
                                    : seed.cast<std::uint64_t>();
        core::DepthImage image;
        double frame_time = 0.0;
        {
          py::gil_scoped_release release;
          const sim::Scene& scene = p.cell->trial->scene();
          if (ideal) {
            image = sim::DepthCamera(scene.model(), scene.scenario().depth_camera)
                        .CaptureIdeal(*p.result.data);
          } else {
            sim::DepthFrame frame = CaptureFrame(scene, *p.result.data, s);
            image = std::move(frame.image);
            frame_time = frame.sensing_time_s;
          }
        }
        py::dict out = FrameToPython(image);
        out["frame_time_s"] = frame_time;
        return out;
      },
      py::arg("seed") = py::none(), py::arg("ideal") = false,
      "A frame of the scenario's depth camera (default seed: the trial's depth stream, so\n"
      "it is the frame `binpick capture --seed S --index I` writes and grasp sources see).\n"
      "Returns depth (H x W float32, metres along the optical axis, 0 = no return),\n"
      "intrinsics (width, height, fx, fy, cx, cy), camera_pose (4 x 4 X_WC, OpenCV axes),\n"
      "points (N x 3 world frame) and frame_time_s. ideal=True: without noise.");
}

}  // namespace binpick::python
