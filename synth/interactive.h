// SPDX-License-Identifier: MIT
// `gazebank-synth interactive`: the paper's interactive mode (section 6) in a GLFW window. The
// eye is rendered off-screen by the same renderer as every dataset (EGL) and shown as a texture.
// Left mouse drag moves the camera on its sphere around the eyeball (head pose), middle drag
// rotates the eyeball (gaze), the wheel zooms, R draws a new random scene, S saves the current
// view as <n>.png + <n>.json (UnityEyes schema) into the output folder, Q or Esc quits.
#pragma once

#include <filesystem>
#include <string>

#include "core/status.h"
#include "synth/renderer.h"
#include "synth/scene.h"

namespace gazebank::synth {

// What the controls change, kept apart from the window so it can be tested.
struct ViewState {
  uint64_t seed = 1, index = 1;
  double camera_pitch_deg = 0, camera_yaw_deg = 0;  // camera on its sphere
  double gaze_pitch_deg = 0, gaze_yaw_deg = 0;      // eyeball, MPIIGaze sense
  double half_height_cm = 4.0;                      // orthographic zoom
};

enum class Control { kOrbit, kGaze };
// A mouse drag of (dx, dy) window pixels: 0.3 deg per pixel, clamped to the ranges the renderer
// accepts (camera +-89 deg pitch, gaze +-60 deg).
void ApplyDrag(ViewState* view, Control control, double dx, double dy);
// A wheel step (positive = in): the orthographic window shrinks or grows by 10%, within
// [0.3, 8] cm.
void ApplyZoom(ViewState* view, double steps);
// The scene of a view: the sampled sample `index`, with the view's camera and gaze.
SceneParams ViewScene(const ViewState& view, const EyeModelPack& pack,
                      const std::vector<std::string>& environment_names);

struct InteractiveOptions {
  std::string assets_dir;
  std::filesystem::path hdr_dir;
  std::filesystem::path out_dir = "out/interactive";
  cv::Size size{800, 600};
  Preset preset = Preset::kBalanced;
  uint64_t seed = 1;
  // For scripts and tests: keys pressed at start, in order (R, S), then --screenshot after
  // `frames` frames and exit.
  std::string keys;
  std::filesystem::path screenshot;
  int frames = 0;
};

Status RunInteractive(const InteractiveOptions& options);

}  // namespace gazebank::synth
