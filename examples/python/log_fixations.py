#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Fixations from a webcam or a video, logged as CSV: gazebank.Tracker's gaze through a
dispersion-threshold detector (I-DT, Salvucci and Goldberg 2000).

    python3 log_fixations.py --input clip.mp4 --csv fixations.csv
    python3 log_fixations.py --input 0 --csv fixations.csv --dispersion-deg 2.5

A fixation is a run of frames whose combined gaze angles (OpenFace's gaze_angle_x and _y) stay
within --dispersion-deg (the run's horizontal plus vertical spread) for at least
--min-duration-s. Frames without a gaze end the current run. Columns: start_s, end_s,
duration_s, yaw_deg, pitch_deg (the run's mean gaze angles), frames.
"""
import argparse
import csv
import math
import sys

import gazebank


def dispersion(points):
    xs = [p[1] for p in points]
    ys = [p[2] for p in points]
    return (max(xs) - min(xs)) + (max(ys) - min(ys))


class Fixations:
    """I-DT over (t, x_deg, y_deg) samples, fed in time order."""

    def __init__(self, max_dispersion_deg, min_duration_s, on_fixation):
        self.max_dispersion = max_dispersion_deg
        self.min_duration = min_duration_s
        self.on_fixation = on_fixation
        self.window = []
        self.fixating = False

    def add(self, sample):
        self.window.append(sample)
        if self.fixating:
            if dispersion(self.window) <= self.max_dispersion:
                return
            last = self.window.pop()
            self.emit()
            self.window = [last]
            return
        # Not yet fixating: drop the oldest samples until the window is compact again, and
        # start a fixation once a compact window lasts long enough.
        while len(self.window) > 1 and dispersion(self.window) > self.max_dispersion:
            self.window.pop(0)
        if self.window[-1][0] - self.window[0][0] >= self.min_duration:
            self.fixating = True

    def flush(self):
        if self.fixating:
            self.emit()
        self.window = []
        self.fixating = False

    def emit(self):
        w = self.window
        n = len(w)
        self.on_fixation(w[0][0], w[-1][0], sum(p[1] for p in w) / n, sum(p[2] for p in w) / n, n)
        self.fixating = False


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--input", default="0", help="camera number or video file (default: 0)")
    p.add_argument("--bank", help="bank file (default: the default bank)")
    p.add_argument("--csv", required=True, help="where to write the fixations")
    p.add_argument("--dispersion-deg", type=float, default=3.0,
                   help="largest horizontal + vertical spread of a fixation (default 3)")
    p.add_argument("--min-duration-s", type=float, default=0.1,
                   help="shortest fixation (default 0.1)")
    args = p.parse_args()

    tracker = gazebank.Tracker(bank=args.bank)
    with open(args.csv, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["start_s", "end_s", "duration_s", "yaw_deg", "pitch_deg", "frames"])
        count = [0]

        def write(start, end, x, y, n):
            out.writerow([f"{start:.6f}", f"{end:.6f}", f"{end - start:.6f}", f"{x:.3f}",
                          f"{y:.3f}", n])
            count[0] += 1

        fix = Fixations(args.dispersion_deg, args.min_duration_s, write)
        try:
            for frame, t in gazebank.read_frames(args.input):
                result = tracker.process(frame, t)
                face = result.faces[0] if result.faces else None
                if face is None or not face.has_gaze:
                    fix.flush()
                    continue
                x, y = face.gaze_angle_rad
                fix.add((t, math.degrees(x), math.degrees(y)))
        except KeyboardInterrupt:
            pass
        fix.flush()
    print(f"{count[0]} fixations written to {args.csv}", file=sys.stderr)


if __name__ == "__main__":
    main()
