#include "host/render/headless_gl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <cstdio>
#include <string>

#include "host/common/input_error.h"

namespace ep::render {
namespace {

[[noreturn]] void fail(const std::string& step) {
  throw InputError("no headless OpenGL (" + step + ", EGL error 0x" + [] {
    char buffer[16];
    std::snprintf(buffer, sizeof buffer, "%04x", eglGetError());
    return std::string(buffer);
  }() + "); install libegl-mesa0 and libgl1-mesa-dri (toolchains/install-dependencies.sh)");
}

}  // namespace

HeadlessGlContext::HeadlessGlContext() {
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  EGLDisplay display = EGL_NO_DISPLAY;
  if (get_platform_display) {
    display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  }
  if (display == EGL_NO_DISPLAY) fail("no surfaceless EGL display");
  EGLint major = 0;
  EGLint minor = 0;
  if (eglInitialize(display, &major, &minor) != EGL_TRUE) fail("eglInitialize failed");
  display_ = display;
  // The default surface type is EGL_WINDOW_BIT, which a surfaceless display never offers.
  const EGLint attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RED_SIZE, 8, EGL_GREEN_SIZE,
                               8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8, EGL_DEPTH_SIZE, 24,
                               EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (eglChooseConfig(display, attributes, &config, 1, &count) != EGL_TRUE || count < 1) {
    eglTerminate(display);
    fail("no RGBA8 + depth24 OpenGL config");
  }
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    eglTerminate(display);
    fail("desktop OpenGL not supported");
  }
  // No version requested: a compatibility context, which MuJoCo's fixed-function renderer needs.
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (context == EGL_NO_CONTEXT) {
    eglTerminate(display);
    fail("eglCreateContext failed");
  }
  if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE) {
    eglDestroyContext(display, context);
    eglTerminate(display);
    fail("eglMakeCurrent without a surface failed");
  }
  context_ = context;
}

HeadlessGlContext::~HeadlessGlContext() {
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  eglTerminate(display_);
}

}  // namespace ep::render
