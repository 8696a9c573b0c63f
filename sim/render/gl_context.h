// The one place that creates OpenGL contexts: off-screen, software-rendered (OSMesa with
// llvmpipe), so rendering needs no display and no GPU. Mesa 25.1 removed OSMesa; a port
// to EGL (surfaceless) would replace this file alone.
//
// MuJoCo's GL loader picks the first GL provider it finds in the process: binpick links
// libOSMesa and must not link libEGL (README, "Rendering").
#pragma once

#include <memory>
#include <stdexcept>
#include <vector>

namespace binpick::sim {

/// OpenGL could not be set up (no OSMesa, context creation failed, MuJoCo's renderer
/// rejected the context).
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An OSMesa context (RGBA, 24-bit depth, 8-bit stencil), current on the thread that
/// created it until another context is made current there. Rendering itself goes to
/// MuJoCo's off-screen framebuffer (sim/renderer.h); the context's own buffer is a small
/// dummy. One per thread: a context is current on one thread at a time.
class GlContext {
 public:
  /// Creates the context and makes it current. Throws RenderError.
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Makes the context current on the calling thread. Throws RenderError.
  void MakeCurrent();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace binpick::sim
