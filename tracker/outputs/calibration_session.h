// SPDX-License-Identifier: MIT
// A calibration session's timetable and sample collection, apart from any window or camera: the
// targets are shown one after another, each for settle_s + dwell_s seconds; frames that arrive
// after the eye has settled on the current target become samples (tracker/screen/calibration.h).
// The `calibrate` command drives it with the pipeline's results and draws what it says; tests drive
// it with a simulated subject.
#pragma once

#include <vector>

#include "tracker/gaze/pipeline.h"
#include "tracker/screen/calibration.h"

namespace gazebank::tracker {

struct CalibrationSchedule {
  double settle_s = 0.8;  // after a target appears, before samples are taken (the saccade and the
                          // gaze filter settling)
  double dwell_s = 1.2;   // samples taken for this long
  Status Check() const;
  double per_target_s() const { return settle_s + dwell_s; }
};

class CalibrationSession {
 public:
  CalibrationSession(std::vector<CalibrationTarget> targets, CalibrationSchedule schedule);

  // The target shown `t` seconds after the session started; -1 once every target was shown.
  int TargetAt(double t) const;
  // How far the current target's time has run, 0..1 (the dot shrinks with it).
  double PhaseAt(double t) const;
  bool Settled(double t) const;  // samples are being taken
  bool Done(double t) const { return TargetAt(t) < 0; }
  // The first face of a frame at `t`: a sample when the current target has settled.
  void Add(double t, const GazeResult& result);

  const std::vector<CalibrationTarget>& targets() const { return targets_; }
  const std::vector<CalibrationSample>& samples() const { return samples_; }
  int frames_without_face() const { return frames_without_face_; }

 private:
  std::vector<CalibrationTarget> targets_;
  CalibrationSchedule schedule_;
  std::vector<CalibrationSample> samples_;
  int frames_without_face_ = 0;
};

// A face's sample for `target` (its head pose gives the eye centres; measured eyes give gaze).
CalibrationSample SampleFromFace(int target, double t, const FaceResult& face);

}  // namespace gazebank::tracker
