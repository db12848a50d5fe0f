// SPDX-License-Identifier: MIT
#include "synth/interactive.h"

#include <GLFW/glfw3.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "core/eye_sample.h"
#include "core/file_io.h"
#include "core/log.h"
#include "synth/render_job.h"

namespace gazebank::synth {
namespace fs = std::filesystem;

void ApplyDrag(ViewState* v, Control c, double dx, double dy) {
  constexpr double kDegPerPixel = 0.3;
  if (c == Control::kOrbit) {
    v->camera_yaw_deg = std::clamp(v->camera_yaw_deg - kDegPerPixel * dx, -89.0, 89.0);
    v->camera_pitch_deg = std::clamp(v->camera_pitch_deg + kDegPerPixel * dy, -89.0, 89.0);
  } else {
    v->gaze_yaw_deg = std::clamp(v->gaze_yaw_deg - kDegPerPixel * dx, -60.0, 60.0);
    v->gaze_pitch_deg = std::clamp(v->gaze_pitch_deg - kDegPerPixel * dy, -60.0, 60.0);
  }
}

void ApplyZoom(ViewState* v, double steps) {
  v->half_height_cm = std::clamp(v->half_height_cm * std::pow(0.9, steps), 0.3, 8.0);
}

SceneParams ViewScene(const ViewState& v, const EyeModelPack& pack,
                      const std::vector<std::string>& environment_names) {
  SceneOptions o;
  SceneParams s = SampleScene(o, pack, v.seed, v.index, environment_names);
  s.camera_pitch_deg = v.camera_pitch_deg;
  s.camera_yaw_deg = v.camera_yaw_deg;
  // Unity Euler x is positive looking down; y positive turns the eye towards the camera's left
  // when the camera is in front (SceneOptions' sense).
  s.eye_euler_x_deg = -v.gaze_pitch_deg;
  s.eye_euler_y_deg = v.gaze_yaw_deg;
  return s;
}

namespace {

GLFWwindow* g_window = nullptr;
double g_scroll = 0;

}  // namespace

Status RunInteractive(const InteractiveOptions& o) {
  GB_ASSIGN_OR_RETURN(auto setup, OpenRenderSetup(o.assets_dir, o.hdr_dir, o.preset));
  const EyeModelPack* pack = setup.pack.get();
  Renderer& r = *setup.renderer;
  const auto names = r.environment_names();

  r.ReleaseContext();
  glfwSetErrorCallback([](int code, const char* what) { GB_LOG_ERROR("GLFW {}: {}", code, what); });
  if (!glfwInit())
    return Status::Error(
        "cannot open a window: no display (set DISPLAY or run under xvfb-run; "
        "`gazebank-synth render` needs none)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 2);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
  g_window =
      glfwCreateWindow(o.size.width, o.size.height, "gazebank-synth interactive", nullptr, nullptr);
  if (!g_window) {
    glfwTerminate();
    return Status::Error("cannot create a window");
  }
  glfwSetScrollCallback(g_window, [](GLFWwindow*, double, double y) { g_scroll += y; });
  glfwMakeContextCurrent(g_window);
  glfwSwapInterval(1);
  GLuint tex = 0;
  glGenTextures(1, &tex);

  ViewState view;
  view.seed = o.seed;
  std::string pending = o.keys;
  std::map<int, bool> down;
  double last_x = 0, last_y = 0;
  bool dirty = true;
  int frames = 0, saved = 0;
  cv::Mat shown;
  EyeSample sample;
  Status result;
  auto pressed = [&](int key) {
    const bool now = glfwGetKey(g_window, key) == GLFW_PRESS;
    const bool edge = now && !down[key];
    down[key] = now;
    return edge;
  };
  while (!glfwWindowShouldClose(g_window)) {
    glfwPollEvents();
    char key = 0;
    if (!pending.empty()) key = pending[0], pending.erase(0, 1);
    if (pressed(GLFW_KEY_Q) || pressed(GLFW_KEY_ESCAPE)) break;
    if (pressed(GLFW_KEY_R) || key == 'R') {
      ++view.index;
      dirty = true;
    }
    double x = 0, y = 0;
    glfwGetCursorPos(g_window, &x, &y);
    if (glfwGetMouseButton(g_window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS)
      ApplyDrag(&view, Control::kOrbit, x - last_x, y - last_y),
          dirty |= x != last_x || y != last_y;
    if (glfwGetMouseButton(g_window, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS)
      ApplyDrag(&view, Control::kGaze, x - last_x, y - last_y), dirty |= x != last_x || y != last_y;
    last_x = x, last_y = y;
    if (g_scroll != 0) ApplyZoom(&view, g_scroll), g_scroll = 0, dirty = true;

    if (dirty) {
      // The renderer has its own (EGL) context: release the window's while it draws.
      glfwMakeContextCurrent(nullptr);
      const SceneParams scene = ViewScene(view, *pack, names);
      const EyeGeometry geo = BuildSceneGeometry(*pack, scene, r.options().lashes);
      const EyeCamera cam =
          MakeCamera(scene.camera_pitch_deg, scene.camera_yaw_deg, o.size, view.half_height_cm);
      auto img = r.Render(scene, geo, cam);
      r.ReleaseContext();
      glfwMakeContextCurrent(g_window);
      if (!img.ok()) {
        result = img.status();
        break;
      }
      shown = *img;
      sample = DescribeScene(*pack, scene, geo, cam);
      dirty = false;
      cv::Mat rgb;
      cv::cvtColor(shown, rgb, cv::COLOR_BGR2RGB);
      cv::flip(rgb, rgb, 0);
      glBindTexture(GL_TEXTURE_2D, tex);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, rgb.cols, rgb.rows, 0, GL_RGB, GL_UNSIGNED_BYTE,
                   rgb.data);
    }
    if (pressed(GLFW_KEY_S) || key == 'S') {
      GB_RETURN_IF_ERROR(EnsureDirectory(o.out_dir));
      const std::string stem = std::to_string(++saved);
      GB_RETURN_IF_ERROR(WriteImageAtomic(o.out_dir / (stem + ".png"), shown, 95));
      GB_RETURN_IF_ERROR(WriteEyeSampleFile(o.out_dir / (stem + ".json"), sample));
      GB_LOG_INFO("saved {}/{}.png and .json", o.out_dir.string(), stem);
    }
    int w = 0, h = 0;
    glfwGetFramebufferSize(g_window, &w, &h);
    glViewport(0, 0, w, h);
    glClearColor(0.5f, 0.5f, 0.5f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glEnable(GL_TEXTURE_2D);
    glBindTexture(GL_TEXTURE_2D, tex);
    glBegin(GL_QUADS);
    glTexCoord2f(0, 0), glVertex2f(-1, -1);
    glTexCoord2f(1, 0), glVertex2f(1, -1);
    glTexCoord2f(1, 1), glVertex2f(1, 1);
    glTexCoord2f(0, 1), glVertex2f(-1, 1);
    glEnd();
    ++frames;
    if (!o.screenshot.empty() && frames >= std::max(1, o.frames) && pending.empty()) {
      cv::Mat rgb(h, w, CV_8UC3);
      glPixelStorei(GL_PACK_ALIGNMENT, 1);
      glReadBuffer(GL_BACK);
      glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, rgb.data);
      cv::Mat bgr;
      cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
      cv::flip(bgr, bgr, 0);
      if (!cv::imwrite(o.screenshot.string(), bgr))
        result = Status::Error("cannot write " + o.screenshot.string());
      break;
    }
    glfwSwapBuffers(g_window);
  }
  glDeleteTextures(1, &tex);
  glfwDestroyWindow(g_window);
  glfwTerminate();
  return result;
}

}  // namespace gazebank::synth
