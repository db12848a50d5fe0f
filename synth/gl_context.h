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

class GlContext {
 public:
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Creates the context and makes it current on this thread.
  static StatusOr<std::unique_ptr<GlContext>> Create(const GlContextOptions& options = {});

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
