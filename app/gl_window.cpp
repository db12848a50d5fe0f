// SPDX-License-Identifier: MIT
#include "app/gl_window.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/log.h"

namespace gazebank::app {

StatusOr<std::unique_ptr<GlWindow>> GlWindow::Open(const Options& o) {
  glfwSetErrorCallback([](int code, const char* what) { GB_LOG_ERROR("GLFW {}: {}", code, what); });
  if (!glfwInit())
    return Status::Error(
        "cannot open a window: no display (set DISPLAY, or run under xvfb-run; for files "
        "without a window use `gazebank track`)");
  std::unique_ptr<GlWindow> w(new GlWindow);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_RESIZABLE, o.resizable ? GLFW_TRUE : GLFW_FALSE);
  GLFWmonitor* monitor = o.fullscreen ? glfwGetPrimaryMonitor() : nullptr;
  cv::Size size = o.size;
  if (monitor) {
    const GLFWvidmode* mode = glfwGetVideoMode(monitor);
    if (!mode) return Status::Error("cannot read the primary monitor's video mode");
    size = {mode->width, mode->height};
  }
  w->window_ = glfwCreateWindow(size.width, size.height, o.title.c_str(), monitor, nullptr);
  if (!w->window_) return Status::Error("cannot create an OpenGL 3.3 window");
  glfwMakeContextCurrent(w->window_);
  glfwSwapInterval(o.vsync ? 1 : 0);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(w->window_, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  w->imgui_ = true;
  return w;
}

GlWindow::~GlWindow() {
  if (imgui_) {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

bool GlWindow::ShouldClose() const { return glfwWindowShouldClose(window_); }

bool GlWindow::Pressed(int key) {
  const bool down = glfwGetKey(window_, key) == GLFW_PRESS;
  const bool edge = down && !key_down_[key];
  key_down_[key] = down;
  return edge;
}

cv::Size GlWindow::FramebufferSize() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return {w, h};
}

cv::Size2d GlWindow::MonitorSizeMm() const {
  int w = 0, h = 0;
  if (GLFWmonitor* m = glfwGetPrimaryMonitor()) glfwGetMonitorPhysicalSize(m, &w, &h);
  return {static_cast<double>(w), static_cast<double>(h)};
}

void GlWindow::PollEvents() { glfwPollEvents(); }

void GlWindow::BeginFrame() {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void GlWindow::Render(float grey) {
  const cv::Size fb = FramebufferSize();
  ImGui::Render();
  glViewport(0, 0, fb.width, fb.height);
  glClearColor(grey, grey, grey, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void GlWindow::Swap() { glfwSwapBuffers(window_); }

Status GlWindow::Save(const std::string& path) const {
  const cv::Size fb = FramebufferSize();
  cv::Mat rgba(fb.height, fb.width, CV_8UC4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, fb.width, fb.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  cv::flip(bgr, bgr, 0);
  if (!cv::imwrite(path, bgr)) return Status::Error("cannot write " + path);
  return Status::Ok();
}

}  // namespace gazebank::app
