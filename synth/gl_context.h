// SPDX-License-Identifier: MIT
// A headless OpenGL 3.3+ core context through EGL, with no window system: the GPU's driver where
// an EGL device exposes one (EGL_EXT_platform_device), else Mesa's surfaceless platform
// (llvmpipe on CPU-only machines). Rendering goes to framebuffer objects.
#pragma once

#include <memory>
#include <string>

#include "core/status.h"

namespace gazebank::synth {

struct GlContextOptions {
  bool prefer_gpu = true;  // try EGL devices that are not software renderers first
};

// Asks llvmpipe to rasterise on the thread that draws (LP_NUM_THREADS=0) instead of its own pool,
// unless the environment already sets LP_NUM_THREADS: for processes that render on one context
// per core. Mesa reads it once, when the process's first display is initialised, so call it
// before the first GlContext::Create. GPU drivers ignore it.
void OneRasterThreadPerContext();

class GlContext {
 public:
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Creates the context and makes it current on this thread.
  static StatusOr<std::unique_ptr<GlContext>> Create(const GlContextOptions& options = {});
  // Whether this process has called Create (and so loaded and initialised an EGL driver, whose
  // threads a forked child would not have).
  static bool UsedInProcess();

  void MakeCurrent();
  // Leaves no EGL context current on this thread (so a window's GLX context can be made current).
  void Release();
  // "llvmpipe (LLVM 15.0.6, 256 bits) | Mesa 22.3.6 | EGL surfaceless" and the like.
  const std::string& description() const { return description_; }
  const std::string& renderer() const { return renderer_; }
  bool is_software() const;

 private:
  GlContext() = default;
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string description_, renderer_;
};

}  // namespace gazebank::synth
