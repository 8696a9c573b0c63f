#include "sim/render/gl_context.h"

#include <GL/osmesa.h>

#include <mutex>

namespace binpick::sim {
namespace {

// The dummy default framebuffer: MuJoCo renders into its own off-screen buffer.
constexpr int kDummySize = 16;

// OSMesa's context creation and MuJoCo's GL function loading touch process-wide state.
std::mutex& GlMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

struct GlContext::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;
};

GlContext::GlContext() : impl_(std::make_unique<Impl>()) {
  {
    std::lock_guard<std::mutex> lock(GlMutex());
    impl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  }
  if (impl_->context == nullptr) throw RenderError("OSMesaCreateContextExt failed");
  impl_->buffer.assign(4 * kDummySize * kDummySize, 0);
  MakeCurrent();
}

GlContext::~GlContext() {
  if (impl_ && impl_->context != nullptr) {
    std::lock_guard<std::mutex> lock(GlMutex());
    OSMesaDestroyContext(impl_->context);
  }
}

void GlContext::MakeCurrent() {
  if (!OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, kDummySize,
                         kDummySize)) {
    throw RenderError("OSMesaMakeCurrent failed");
  }
}

}  // namespace binpick::sim
