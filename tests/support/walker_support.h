// A small walking figure whose pose is a known function of time, written as BVH at any frame
// rate: for the tests of several motions in one picture (tests/render/scene_test.cpp,
// tests/cli/scene_cli_test.cpp). Y-up, centimetres, about 170 tall, facing +Z with its left
// at +X, as the Mixamo-style files of tests/data/camera; the joint names give the sides.
#pragma once

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "support/test_support.h"

namespace kinema::test {

struct Walker {
  double frames_per_second = 30.0;
  double seconds = 2.0;     // the time of its last frame
  double speed = 80.0;      // cm/s along +Z
  double swing_deg = 28.0;  // the legs' swing either way; the arms swing half of it
  double phase_s = 0.0;     // a lag of the gait, in seconds
};

// The walker's channels at time t (seconds): the root's place and the joints' angles.
inline std::string walker_frame(const Walker& w, double t) {
  const double cycle = 2.0 * std::numbers::pi * (t - w.phase_s);  // one stride a second
  const double swing = w.swing_deg * std::sin(cycle);
  const double knee_left = 30.0 * std::max(0.0, std::sin(cycle + 1.2));
  const double knee_right = 30.0 * std::max(0.0, -std::sin(cycle + 1.2));
  char row[512];
  // Hips (6), Spine, Neck, Head, LeftArm, LeftForeArm, RightArm, RightForeArm, LeftUpLeg,
  // LeftLeg, RightUpLeg, RightLeg (3 each: Z X Y rotation).
  std::snprintf(row, sizeof row,
                "0 %.4f %.4f 0 0 0  0 4 0  0 0 0  0 -4 0  "
                "0 %.4f 0  0 %.4f 0  0 %.4f 0  0 %.4f 0  "
                "0 %.4f 0  0 %.4f 0  0 %.4f 0  0 %.4f 0\n",
                92.0 + 1.5 * std::cos(2.0 * cycle), w.speed * t, 0.5 * swing, -15.0, -0.5 * swing,
                -15.0, -swing, knee_left, swing, knee_right);
  return row;
}

inline std::string walker_bvh(const Walker& w) {
  std::string bvh =
      "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n";
  const auto joint = [](const std::string& name, const char* offset, const std::string& inner) {
    return " JOINT " + name + "\n {\n  OFFSET " + offset +
           "\n  CHANNELS 3 Zrotation Xrotation Yrotation\n" + inner + " }\n";
  };
  const auto end = [](const char* offset) {
    return std::string("  End Site\n  {\n   OFFSET ") + offset + "\n  }\n";
  };
  const std::string arms =
      joint("LeftArm", "17 38 0", joint("LeftForeArm", "0 -27 0", end("0 -24 0"))) +
      joint("RightArm", "-17 38 0", joint("RightForeArm", "0 -27 0", end("0 -24 0")));
  bvh += joint("Spine", "0 10 0",
               joint("Neck", "0 40 0", joint("Head", "0 10 0", end("0 17 0"))) + arms);
  bvh += joint("LeftUpLeg", "10 0 0", joint("LeftLeg", "0 -43 0", end("0 -43 8")));
  bvh += joint("RightUpLeg", "-10 0 0", joint("RightLeg", "0 -43 0", end("0 -43 8")));
  bvh += "}\nMOTION\n";
  const int frames = int(std::lround(w.seconds * w.frames_per_second)) + 1;
  char header[96];
  std::snprintf(header, sizeof header, "Frames: %d\nFrame Time: %.9f\n", frames,
                1.0 / w.frames_per_second);
  bvh += header;
  for (int f = 0; f < frames; ++f) bvh += walker_frame(w, f / w.frames_per_second);
  return bvh;
}

// The three motions of the several-motions CLI tests, in `dir`: gt.bvh (60 frames/s, 1 s),
// pred1.bvh (30 frames/s, 1 s, a wider swing) and pred2.bvh (24 frames/s, ending at 0.5 s).
inline void write_three_walkers(const std::string& dir) {
  Walker gt, slow, shorter;
  gt.frames_per_second = 60, gt.seconds = 1.0;
  slow.frames_per_second = 30, slow.seconds = 1.0, slow.swing_deg = 40;
  shorter.frames_per_second = 24, shorter.seconds = 0.5;
  write_text(dir + "/gt.bvh", walker_bvh(gt));
  write_text(dir + "/pred1.bvh", walker_bvh(slow));
  write_text(dir + "/pred2.bvh", walker_bvh(shorter));
}

}  // namespace kinema::test
