// SPDX-License-Identifier: MIT
#include "synth/gl_context.h"

#define GL_GLEXT_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>

#include <atomic>
#include <cstdlib>
#include <map>
#include <mutex>
#include <vector>

#include <fmt/format.h>

namespace gazebank::synth {

void OneRasterThreadPerContext() { setenv("LP_NUM_THREADS", "0", /*overwrite=*/0); }
namespace {

constexpr const char* kNoEglHelp =
    "no EGL display could be opened. On Debian install Mesa's EGL/GL drivers "
    "(libegl1 libegl-mesa0 libgl1-mesa-dri, which give llvmpipe on machines without a GPU) "
    "or the GPU vendor's EGL driver";

std::string EglErrorName(EGLint e) {
  switch (e) {
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    default:
      return fmt::format("0x{:04X}", e);
  }
}

// EGL displays are per device and process-wide: eglGetPlatformDisplay gives every caller the same
// handle, and eglTerminate ends every context on it. So a display is terminated only when the
// last GlContext on it goes (two renderers in one process, e.g. two presets, each keep theirs).
std::atomic<bool> g_egl_used{false};
std::mutex g_displays_mutex;
std::map<EGLDisplay, int> g_contexts_per_display;

void AcquireDisplay(EGLDisplay dpy) {
  std::lock_guard<std::mutex> lock(g_displays_mutex);
  ++g_contexts_per_display[dpy];
}

// Terminates `dpy` unless a live GlContext still uses it.
void ReleaseDisplay(EGLDisplay dpy, bool acquired) {
  std::lock_guard<std::mutex> lock(g_displays_mutex);
  int& n = g_contexts_per_display[dpy];
  if (acquired) --n;
  if (n <= 0) {
    g_contexts_per_display.erase(dpy);
    eglTerminate(dpy);
  }
}

// Tries to make a core context on one display; returns the context or nullptr.
EGLContext TryContext(EGLDisplay dpy, std::string* error) {
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor)) {
    *error = "eglInitialize: " + EglErrorName(eglGetError());
    return EGL_NO_CONTEXT;
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    *error = "eglBindAPI(EGL_OPENGL_API) failed: this EGL has no desktop OpenGL";
    return EGL_NO_CONTEXT;
  }
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                   EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint n = 0;
  eglChooseConfig(dpy, config_attribs, &config, 1, &n);
  for (int minor_version : {5, 3}) {
    const EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                  minor_version == 5 ? 4 : 3,
                                  EGL_CONTEXT_MINOR_VERSION,
                                  minor_version,
                                  EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                  EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                  EGL_NONE};
    EGLContext ctx =
        eglCreateContext(dpy, n > 0 ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, ctx_attribs);
    if (ctx != EGL_NO_CONTEXT) return ctx;
  }
  *error = "eglCreateContext (OpenGL 3.3 core): " + EglErrorName(eglGetError());
  ReleaseDisplay(dpy, /*acquired=*/false);
  return EGL_NO_CONTEXT;
}

}  // namespace

GlContext::~GlContext() {
  if (display_) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_) eglDestroyContext(display_, context_);
    ReleaseDisplay(display_, /*acquired=*/true);
  }
}

bool GlContext::is_software() const {
  return renderer_.find("llvmpipe") != std::string::npos ||
         renderer_.find("softpipe") != std::string::npos ||
         renderer_.find("SwiftShader") != std::string::npos;
}

void GlContext::Release() {
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

void GlContext::MakeCurrent() {
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_);
}

bool GlContext::UsedInProcess() { return g_egl_used.load(); }

StatusOr<std::unique_ptr<GlContext>> GlContext::Create(const GlContextOptions& options) {
  g_egl_used = true;
  const char* client_ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  const std::string ext = client_ext ? client_ext : "";
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  std::vector<std::string> errors;

  struct Candidate {
    EGLDisplay display;
    std::string how;
  };
  std::vector<Candidate> candidates;
  if (options.prefer_gpu && get_platform_display &&
      ext.find("EGL_EXT_platform_device") != std::string::npos) {
    auto query_devices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (query_devices && query_devices(16, devices, &count))
      for (EGLint i = 0; i < count; ++i) {
        EGLDisplay d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
        if (d != EGL_NO_DISPLAY) candidates.push_back({d, fmt::format("EGL device {}", i)});
      }
  }
  if (get_platform_display && ext.find("EGL_MESA_platform_surfaceless") != std::string::npos) {
    EGLDisplay d =
        get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d != EGL_NO_DISPLAY) candidates.push_back({d, "EGL surfaceless"});
  }

  std::unique_ptr<GlContext> software;  // a software context, kept while looking for a GPU one
  for (const Candidate& c : candidates) {
    std::string error;
    EGLContext ctx = TryContext(c.display, &error);
    if (ctx == EGL_NO_CONTEXT) {
      errors.push_back(c.how + ": " + error);
      continue;
    }
    std::unique_ptr<GlContext> gl(new GlContext());
    AcquireDisplay(c.display);
    gl->display_ = c.display;
    gl->context_ = ctx;
    gl->MakeCurrent();
    const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    gl->renderer_ = r ? r : "unknown";
    gl->description_ = fmt::format("{} | OpenGL {} | {}", gl->renderer_, v ? v : "?", c.how);
    if (!gl->is_software()) return gl;
    if (!software) {
      software = std::move(gl);
    } else {
      // Another software device; drop it (the first one found is kept).
      gl.reset();
      software->MakeCurrent();
    }
  }
  if (software) {
    software->MakeCurrent();
    return software;
  }
  std::string detail;
  for (const auto& e : errors) detail += "\n  " + e;
  return Status::Error(std::string(kNoEglHelp) + (detail.empty() ? "" : ":" + detail));
}

}  // namespace gazebank::synth
