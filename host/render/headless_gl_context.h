// An OpenGL context with no display and no window: EGL on Mesa's surfaceless platform
// (llvmpipe, software rendering), current on the creating thread. MuJoCo's renderer draws into
// its own offscreen framebuffer, so no EGL surface is needed.
#pragma once

namespace ep::render {

class HeadlessGlContext {
 public:
  // Throws InputError with what to install when no headless OpenGL is available.
  HeadlessGlContext();
  ~HeadlessGlContext();
  HeadlessGlContext(const HeadlessGlContext&) = delete;
  HeadlessGlContext& operator=(const HeadlessGlContext&) = delete;

 private:
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
};

}  // namespace ep::render
