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

// The scroll wheel's steps since the last frame (GLFW reports them through a callback).
double g_scroll = 0;

// The window (legacy GL 2.1, to show the off-screen render as one textured quad) and its
// texture: made by Open, torn down by the destructor, whichever way the loop ends.
class InteractiveWindow {
 public:
  static StatusOr<std::unique_ptr<InteractiveWindow>> Open(cv::Size size) {
    glfwSetErrorCallback(
        [](int code, const char* what) { GB_LOG_ERROR("GLFW {}: {}", code, what); });
    if (!glfwInit())
      return Status::Error(
          "cannot open a window: no display (set DISPLAY or run under xvfb-run; "
          "`gazebank-synth render` needs none)");
    std::unique_ptr<InteractiveWindow> w(new InteractiveWindow);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 2);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
    w->window_ =
        glfwCreateWindow(size.width, size.height, "gazebank-synth interactive", nullptr, nullptr);
    if (!w->window_) return Status::Error("cannot create a window");
    glfwSetScrollCallback(w->window_, [](GLFWwindow*, double, double y) { g_scroll += y; });
    glfwMakeContextCurrent(w->window_);
    glfwSwapInterval(1);
    glGenTextures(1, &w->texture_);
    return w;
  }
  ~InteractiveWindow() {
    if (texture_) glDeleteTextures(1, &texture_);
    if (window_) glfwDestroyWindow(window_);
    glfwTerminate();
  }

  GLFWwindow* get() const { return window_; }
  // True once per press of `key`.
  bool Pressed(int key) {
    const bool now = glfwGetKey(window_, key) == GLFW_PRESS;
    const bool edge = now && !down_[key];
    down_[key] = now;
    return edge;
  }
  // The mouse's drags (orbit with the left button, gaze with the middle) and the wheel's zoom
  // since the last call; true when the view changed.
  bool ApplyMouse(ViewState* view) {
    double x = 0, y = 0;
    glfwGetCursorPos(window_, &x, &y);
    const bool moved = x != last_x_ || y != last_y_;
    bool changed = false;
    if (glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS)
      ApplyDrag(view, Control::kOrbit, x - last_x_, y - last_y_), changed |= moved;
    if (glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS)
      ApplyDrag(view, Control::kGaze, x - last_x_, y - last_y_), changed |= moved;
    last_x_ = x, last_y_ = y;
    if (g_scroll != 0) ApplyZoom(view, g_scroll), g_scroll = 0, changed = true;
    return changed;
  }
  // Shows a BGR image (top row first) from the next Draw on.
  void Show(const cv::Mat& bgr) {
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    cv::flip(rgb, rgb, 0);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, rgb.cols, rgb.rows, 0, GL_RGB, GL_UNSIGNED_BYTE,
                 rgb.data);
  }
  // The shown image as one quad over the whole window (into the back buffer).
  void Draw() {
    const cv::Size fb = FramebufferSize();
    glViewport(0, 0, fb.width, fb.height);
    glClearColor(0.5f, 0.5f, 0.5f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glEnable(GL_TEXTURE_2D);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glBegin(GL_QUADS);
    glTexCoord2f(0, 0), glVertex2f(-1, -1);
    glTexCoord2f(1, 0), glVertex2f(1, -1);
    glTexCoord2f(1, 1), glVertex2f(1, 1);
    glTexCoord2f(0, 1), glVertex2f(-1, 1);
    glEnd();
  }
  // The back buffer as a PNG.
  Status Screenshot(const fs::path& path) const {
    const cv::Size fb = FramebufferSize();
    cv::Mat rgb(fb, CV_8UC3);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, fb.width, fb.height, GL_RGB, GL_UNSIGNED_BYTE, rgb.data);
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    cv::flip(bgr, bgr, 0);
    if (!cv::imwrite(path.string(), bgr)) return Status::Error("cannot write " + path.string());
    return Status::Ok();
  }

 private:
  InteractiveWindow() = default;
  cv::Size FramebufferSize() const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return {w, h};
  }
  GLFWwindow* window_ = nullptr;
  GLuint texture_ = 0;
  std::map<int, bool> down_;
  double last_x_ = 0, last_y_ = 0;
};

struct ViewRender {
  cv::Mat image;  // BGR
  EyeSample sample;
};

// Renders the view. The renderer has its own (EGL) context: the window's is released meanwhile.
StatusOr<ViewRender> RenderView(const ViewState& view, const EyeModelPack& pack, Renderer& r,
                                const std::vector<std::string>& names, cv::Size size,
                                GLFWwindow* window) {
  glfwMakeContextCurrent(nullptr);
  const SceneParams scene = ViewScene(view, pack, names);
  const EyeGeometry geo = BuildSceneGeometry(pack, scene, r.options().lashes);
  const EyeCamera cam =
      MakeCamera(scene.camera_pitch_deg, scene.camera_yaw_deg, size, view.half_height_cm);
  auto img = r.Render(scene, geo, cam);
  r.ReleaseContext();
  glfwMakeContextCurrent(window);
  if (!img.ok()) return img.status();
  return ViewRender{std::move(img).value(), DescribeScene(pack, scene, geo, cam)};
}

// Saves the shown view as OUT/<n>.png + OUT/<n>.json.
Status SaveView(const fs::path& out_dir, int n, const ViewRender& shown) {
  GB_RETURN_IF_ERROR(EnsureDirectory(out_dir));
  const std::string stem = std::to_string(n);
  GB_RETURN_IF_ERROR(WriteImageAtomic(out_dir / (stem + ".png"), shown.image, 95));
  GB_RETURN_IF_ERROR(WriteEyeSampleFile(out_dir / (stem + ".json"), shown.sample));
  GB_LOG_INFO("saved {}/{}.png and .json", out_dir.string(), stem);
  return Status::Ok();
}

}  // namespace

Status RunInteractive(const InteractiveOptions& o) {
  GB_ASSIGN_OR_RETURN(auto setup, OpenRenderSetup(o.assets_dir, o.hdr_dir, o.preset));
  const EyeModelPack& pack = *setup.pack;
  Renderer& r = *setup.renderer;
  const auto names = r.environment_names();
  r.ReleaseContext();
  GB_ASSIGN_OR_RETURN(auto window, InteractiveWindow::Open(o.size));

  ViewState view;
  view.seed = o.seed;
  std::string pending = o.keys;  // scripted key presses, one per frame
  bool dirty = true;
  int frames = 0, saved = 0;
  ViewRender shown;
  while (!glfwWindowShouldClose(window->get())) {
    glfwPollEvents();
    char key = 0;
    if (!pending.empty()) key = pending[0], pending.erase(0, 1);
    if (window->Pressed(GLFW_KEY_Q) || window->Pressed(GLFW_KEY_ESCAPE)) break;
    if (window->Pressed(GLFW_KEY_R) || key == 'R') {
      ++view.index;
      dirty = true;
    }
    dirty |= window->ApplyMouse(&view);
    if (dirty) {
      GB_ASSIGN_OR_RETURN(shown, RenderView(view, pack, r, names, o.size, window->get()));
      window->Show(shown.image);
      dirty = false;
    }
    if (window->Pressed(GLFW_KEY_S) || key == 'S')
      GB_RETURN_IF_ERROR(SaveView(o.out_dir, ++saved, shown));
    window->Draw();
    ++frames;
    if (!o.screenshot.empty() && frames >= std::max(1, o.frames) && pending.empty())
      return window->Screenshot(o.screenshot);
    glfwSwapBuffers(window->get());
  }
  return Status::Ok();
}

}  // namespace gazebank::synth
