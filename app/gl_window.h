// SPDX-License-Identifier: MIT
// A GLFW window with an OpenGL 3.3 core context and a Dear ImGui context, for the commands that
// show something (`live`, `calibrate`): made by Open, torn down in reverse order by the
// destructor. Built only with GAZEBANK_HAVE_WINDOW.
#pragma once

#include <opencv2/core/types.hpp>

#include <map>
#include <memory>
#include <string>

#include "core/status.h"

struct GLFWwindow;

namespace gazebank::app {

class GlWindow {
 public:
  struct Options {
    cv::Size size{1280, 720};
    std::string title = "gazebank";
    bool fullscreen = false;  // on the primary monitor, at its current mode (size ignored)
    bool vsync = true;
    bool resizable = true;
  };
  static StatusOr<std::unique_ptr<GlWindow>> Open(const Options& options);
  ~GlWindow();
  GlWindow(const GlWindow&) = delete;
  GlWindow& operator=(const GlWindow&) = delete;

  GLFWwindow* get() const { return window_; }
  bool ShouldClose() const;
  // True once per press of `key` (GLFW's key state: this ImGui, 1.86, names few letter keys).
  bool Pressed(int key);
  cv::Size FramebufferSize() const;
  // The primary monitor's physical size in mm as GLFW reports it (0 x 0 when unknown).
  cv::Size2d MonitorSizeMm() const;

  void PollEvents();
  void BeginFrame();  // starts an ImGui frame
  // Renders the ImGui frame over a clear of `grey` (0..1) into the back buffer.
  void Render(float grey);
  void Swap();
  // The back buffer (what Render drew) as a PNG.
  Status Save(const std::string& path) const;

 private:
  GlWindow() = default;
  GLFWwindow* window_ = nullptr;
  bool imgui_ = false;
  std::map<int, bool> key_down_;
};

}  // namespace gazebank::app
