// SPDX-License-Identifier: MIT
// `gazebank live --input (VIDEO | DIR) --bank FILE`: the tracker in a GLFW window. The frame
// with its overlay (tracker/overlay.h) fills the window; a Dear ImGui panel shows FPS, per-stage
// milliseconds and the settings. Keys: Space pause, L landmarks, A arrows, C crops, T text,
// I exact/FLANN search, S save a screenshot, Q or Esc quit.
// `--screenshot FILE --frames N` saves the window after N frames and exits (for tests, under Xvfb).
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <deque>
#include <map>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "app/commands.h"
#include "app/index_flags.h"
#include "core/log.h"
#include "tracker/frame_source.h"
#include "tracker/overlay.h"
#include "tracker/pipeline.h"

namespace gazebank::app {
namespace {

struct LiveFlags {
  std::string input, bank, screenshot, landmarks = tracker::kDefaultShapePredictor;
  int frames = 0;  // with --screenshot: frames before the shot
  int k = 5;
  bool no_pacing = false;
  IndexFlags index;
};

using Clock = std::chrono::steady_clock;

Status SaveWindow(GLFWwindow* window, const std::string& path) {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window, &w, &h);
  cv::Mat rgba(h, w, CV_8UC4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  cv::flip(bgr, bgr, 0);
  if (!cv::imwrite(path, bgr)) return Status::Error("cannot write " + path);
  return Status::Ok();
}

int RunLive(const LiveFlags& f) {
  auto bank = OpenBank(f.bank);
  if (!bank.ok()) return GB_LOG_ERROR("{}", bank.message()), 1;
  auto source = tracker::OpenSource(f.input);
  if (!source.ok()) return GB_LOG_ERROR("{}", source.message()), 1;
  // Both searches ready, so I switches at once.
  IndexFlags exact_flags = f.index, flann_flags = f.index;
  exact_flags.kind = "exact";
  flann_flags.kind = "flann";
  auto flann = flann_flags.Build(**bank);
  if (!flann.ok()) return GB_LOG_ERROR("{}", flann.message()), 1;
  tracker::PipelineOptions po;
  po.k = f.k;
  po.keep_crops = true;
  po.landmarks.model_path = f.landmarks;
  bool use_flann = f.index.kind == "flann";
  auto make = [&](bool with_flann) {
    std::unique_ptr<tracker::KnnIndex> idx;
    if (with_flann)
      idx = std::move(tracker::FlannIndex::Build(**bank, flann_flags.flann).value());
    else
      idx = std::make_unique<tracker::ExactIndex>(**bank, f.index.threads);
    return tracker::Pipeline::Create(**bank, std::move(idx), po);
  };
  auto pipeline = make(use_flann);
  if (!pipeline.ok()) return GB_LOG_ERROR("{}", pipeline.message()), 1;

  glfwSetErrorCallback([](int code, const char* what) { GB_LOG_ERROR("GLFW {}: {}", code, what); });
  if (!glfwInit())
    return GB_LOG_ERROR(
               "cannot open a window: no display (set DISPLAY, or run under xvfb-run; "
               "for files without a window use `gazebank track`)"),
           1;
  tracker::Frame frame;
  auto first = (*source)->Next(&frame);
  if (!first.ok() || !*first) {
    glfwTerminate();
    return GB_LOG_ERROR("{}: no frames", f.input), 1;
  }
  const cv::Size size = frame.bgr.size();
  const int panel_w = 300;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(size.width * 2 + panel_w, size.height * 2, "gazebank live",
                                        nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    return GB_LOG_ERROR("cannot create an OpenGL 3.3 window"), 1;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(f.screenshot.empty() ? 1 : 0);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  GLuint tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);

  tracker::OverlayOptions overlay;
  bool paused = false, ended = false, want_shot = false;
  int shown = 0, rc = 0;
  std::deque<double> frame_times;
  std::map<int, bool> key_down;
  tracker::GazeResult result;
  cv::Mat shown_frame;
  const auto start = Clock::now();
  const double first_ts = frame.timestamp_s;
  bool have_frame = true;
  while (!glfwWindowShouldClose(window)) {
    glfwPollEvents();
    const ImGuiIO& io = ImGui::GetIO();
    // Key presses (edges), read from GLFW: this ImGui (1.86) names only a few letter keys.
    auto pressed = [&](int key) {
      const bool down = glfwGetKey(window, key) == GLFW_PRESS;
      const bool edge = down && !key_down[key];
      key_down[key] = down;
      return edge;
    };
    if (!io.WantCaptureKeyboard) {
      if (pressed(GLFW_KEY_SPACE)) paused = !paused;
      if (pressed(GLFW_KEY_L)) overlay.landmarks = !overlay.landmarks;
      if (pressed(GLFW_KEY_A)) overlay.arrows = !overlay.arrows;
      if (pressed(GLFW_KEY_C)) overlay.crops = !overlay.crops;
      if (pressed(GLFW_KEY_T)) overlay.text = !overlay.text;
      if (pressed(GLFW_KEY_S)) want_shot = true;
      if (pressed(GLFW_KEY_Q) || pressed(GLFW_KEY_ESCAPE)) break;
      if (pressed(GLFW_KEY_I)) {
        use_flann = !use_flann;
        auto next = make(use_flann);
        if (next.ok()) pipeline = std::move(next);
      }
    }
    if (!paused && have_frame && !ended) {
      // Files play at their own rate unless --no-pacing.
      if (!f.no_pacing && f.screenshot.empty()) {
        const double due = frame.timestamp_s - first_ts;
        const double now = std::chrono::duration<double>(Clock::now() - start).count();
        if (due > now) std::this_thread::sleep_for(std::chrono::duration<double>(due - now));
      }
      result = (*pipeline)->Process(frame);
      shown_frame = frame.bgr.clone();
      frame_times.push_back(std::chrono::duration<double>(Clock::now() - start).count());
      while (frame_times.size() > 30) frame_times.pop_front();
      ++shown;
      auto next = (*source)->Next(&frame);
      if (!next.ok()) {
        GB_LOG_ERROR("{}", next.message());
        ended = true;
      } else if (!*next) {
        ended = true;
      }
    }
    const double fps = frame_times.size() > 1
                           ? (frame_times.size() - 1) / (frame_times.back() - frame_times.front())
                           : 0;
    cv::Mat drawn = shown_frame.clone();
    tracker::DrawOverlay(&drawn, result, overlay, "");
    cv::cvtColor(drawn, drawn, cv::COLOR_BGR2RGB);
    glBindTexture(GL_TEXTURE_2D, tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, drawn.cols, drawn.rows, 0, GL_RGB, GL_UNSIGNED_BYTE,
                 drawn.data);

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    int ww = 0, wh = 0;
    glfwGetFramebufferSize(window, &ww, &wh);
    // The video fills the window left of the panel, keeping its aspect ratio.
    const float vw = static_cast<float>(ww - panel_w),
                scale = std::min(vw / drawn.cols, static_cast<float>(wh) / drawn.rows);
    ImGui::GetBackgroundDrawList()->AddImage(
        reinterpret_cast<ImTextureID>(static_cast<intptr_t>(tex)), ImVec2(0, 0),
        ImVec2(drawn.cols * scale, drawn.rows * scale));
    ImGui::SetNextWindowPos(ImVec2(static_cast<float>(ww - panel_w), 0));
    ImGui::SetNextWindowSize(ImVec2(static_cast<float>(panel_w), static_cast<float>(wh)));
    ImGui::Begin("gazebank", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    ImGui::Text("%s", paused ? "PAUSED" : ended ? "END OF INPUT" : "live");
    ImGui::Text("frame %lld  %.1f FPS", static_cast<long long>(result.frame), fps);
    ImGui::Separator();
    const auto& t = result.timings;
    ImGui::Text("detect    %6.2f ms", t.landmarks_detect_ms);
    ImGui::Text("landmarks %6.2f ms", t.landmarks_shape_ms);
    ImGui::Text("align     %6.2f ms", t.align_ms);
    ImGui::Text("kNN       %6.2f ms", t.knn_ms);
    ImGui::Text("total     %6.2f ms", t.total_ms);
    ImGui::Separator();
    ImGui::Text("bank %llu crops", static_cast<unsigned long long>((*bank)->size()));
    ImGui::TextWrapped("%s", (*pipeline)->index().Describe().c_str());
    ImGui::Text("k = %d", f.k);
    ImGui::Separator();
    for (const auto& face : result.faces) {
      ImGui::Text("face %d: x %+.1f y %+.1f deg", face.id, face.gaze_angle_x_rad * 57.2958,
                  face.gaze_angle_y_rad * 57.2958);
      for (int e = 0; e < 2; ++e)
        ImGui::Text("  eye %d: %s err %.2f", e, face.eyes[e].status.c_str(),
                    face.eyes[e].pixel_error);
    }
    if (result.faces.empty()) ImGui::Text("no face");
    ImGui::Separator();
    ImGui::Checkbox("landmarks (L)", &overlay.landmarks);
    ImGui::Checkbox("gaze arrows (A)", &overlay.arrows);
    ImGui::Checkbox("crops (C)", &overlay.crops);
    ImGui::Checkbox("text (T)", &overlay.text);
    ImGui::TextWrapped("Space pause, I exact/FLANN, S screenshot, Q quit");
    ImGui::End();
    ImGui::Render();
    glViewport(0, 0, ww, wh);
    glClearColor(0.1f, 0.1f, 0.1f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    const bool auto_shot = !f.screenshot.empty() && (shown >= f.frames || ended);
    if (want_shot || auto_shot) {
      const std::string path = f.screenshot.empty() ? "gazebank-live.png" : f.screenshot;
      if (Status st = SaveWindow(window, path); !st.ok()) {
        GB_LOG_ERROR("{}", st.message());
        rc = 1;
      } else {
        GB_LOG_INFO("saved {}", path);
      }
      want_shot = false;
      if (auto_shot) break;
    }
    glfwSwapBuffers(window);
  }
  glDeleteTextures(1, &tex);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return rc;
}

}  // namespace

Runner RegisterLive(CLI::App& app) {
  auto f = std::make_shared<LiveFlags>();
  auto* cmd = app.add_subcommand("live", "track gaze in a window (video file or image folder)");
  cmd->add_option("--input", f->input, "video file or folder of images")->required();
  cmd->add_option("--bank", f->bank, "bank file")->required();
  cmd->add_option("--k", f->k, "neighbours blended per eye")->capture_default_str();
  cmd->add_option("--landmarks", f->landmarks, "dlib 68-point shape predictor")
      ->capture_default_str();
  cmd->add_flag("--no-pacing", f->no_pacing, "process files as fast as possible");
  cmd->add_option("--screenshot", f->screenshot, "save the window as PNG after --frames and exit");
  cmd->add_option("--frames", f->frames, "frames before --screenshot")->capture_default_str();
  f->index.kind = "flann";
  f->index.flann.checks = 256;
  f->index.Add(cmd);
  return [f] { return RunLive(*f); };
}

}  // namespace gazebank::app
