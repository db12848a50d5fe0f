// SPDX-License-Identifier: MIT
// How `track` and `live` read their input: as a frame sequence (faces tracked from frame to
// frame, gaze smoothed and held over closed eyes) or, with --stills, as unrelated photos (each
// image on its own, as OpenFace separates its image and video tools).
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "core/status.h"

namespace gazebank::app {

// `input`, or when it is empty the first usable camera (tracker/sources/v4l2_source.h
// FindFirstCamera), saying which; an error says there is none and what to pass instead.
StatusOr<std::string> InputOrFirstCamera(const std::string& input);

// Adds --stills to a command.
void AddStillsFlag(CLI::App* cmd, bool* stills);
// Logs the mode in use, and for an image folder read as a sequence, that --stills exists.
void LogInputMode(const std::string& input, bool stills);

}  // namespace gazebank::app
