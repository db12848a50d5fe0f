#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Gaze from a webcam (or a video file), printed once per frame: an OpenCV capture loop around
gazebank.Tracker.

    python3 webcam.py                       # the first camera, the default bank
    python3 webcam.py --input clip.mp4      # a video file
    python3 webcam.py --bank my.bank --max-frames 100

Each line: the frame, its time, and per face the combined gaze angles (OpenFace's gaze_angle_x
and _y, in degrees) with each eye's pitch and yaw. Ctrl-C stops it. Frames are read with OpenCV
(python3-opencv) by gazebank.read_frames.
"""
import argparse

import gazebank


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--input", default="0", help="camera number or video file (default: 0)")
    p.add_argument("--bank", help="bank file (default: the default bank)")
    p.add_argument("--max-frames", type=int, default=0, help="stop after this many (0 = all)")
    args = p.parse_args()

    tracker = gazebank.Tracker(bank=args.bank)
    try:
        for frame, t in gazebank.read_frames(args.input, args.max_frames):
            result = tracker.process(frame, t)
            parts = [f"frame {result.frame:5d}  {t:7.3f} s"]
            for face in result.faces:
                if not face.has_gaze:
                    parts.append(f"face {face.id}: no gaze")
                    continue
                x, y = face.gaze_angle_deg
                eyes = "  ".join(
                    f"eye {i}: pitch {e.pitch_deg:+6.1f} yaw {e.yaw_deg:+6.1f}" if e.has_gaze
                    else f"eye {i}: {e.status}" for i, e in enumerate(face.eyes))
                parts.append(f"face {face.id}: angle x {x:+6.1f} y {y:+6.1f} deg  {eyes}")
            if not result.faces:
                parts.append("no face")
            print("  ".join(parts), flush=True)
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    main()
