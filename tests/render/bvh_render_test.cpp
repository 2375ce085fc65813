// BVH figures through the renderer: a joint's bone is the segment from its parent, the
// sides come from the names, and the framing does not depend on the length unit.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "kinema/mocap/bvh/bvh.h"
#include "kinema/mocap/io/read_clip.h"
#include "kinema/mocap/joint_positions.h"
#include "kinema/mocap/kinematics.h"
#include "kinema/render/clip_view.h"
#include "kinema/render/figure.h"
#include "kinema/render/renderer.h"
#include "support/render_support.h"
#include "support/test_support.h"

namespace kinema::render {
namespace {

using test::Box;
using test::figure_box;

const char* const leg_bvh =
    "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n"
    " JOINT LeftKnee\n {\n  OFFSET 1 -4 0\n  CHANNELS 1 Xrotation\n  End Site\n  {\n"
    "   OFFSET 0 -4 0\n  }\n }\n JOINT RightKnee\n {\n  OFFSET -1 -4 0\n  CHANNELS 1 Xrotation\n"
    "  End Site\n  {\n   OFFSET 0 -4 0\n  }\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 8 0 0 "
    "0\n";

TEST(BvhFigure, SegmentsRunFromEachJointToItsChildren) {
  const Clip clip = parse_bvh(leg_bvh, "leg.bvh");
  const std::vector<int> linked = offset_parents(clip.skeleton);
  EXPECT_EQ(linked, (std::vector<int>{-1, 0, 1, 0, 3}));
  Pose pose;
  forward_kinematics(clip.skeleton, clip.motion.frame(0), pose);
  const std::vector<BodySide> sides = body_sides(clip.skeleton);
  const Figure figure = make_figure(pose.start, pose.tip, sides, joint_at_tip(clip.skeleton),
                                    linked, FigureStyle{}, 0.1);
  int segments = 0;
  for (const Capsule& c : figure.capsules) {
    if ((c.end - c.start).norm() < 1e-6) continue;  // a joint's sphere
    ++segments;
  }
  EXPECT_EQ(segments, 4);  // hip to each knee, each knee to its foot
  // The hip-to-knee segment on the left is drawn in the left colour.
  const Eigen::Vector3f hip(0, 8, 0), left_knee(1, 4, 0);
  bool found = false;
  for (const Capsule& c : figure.capsules)
    if ((c.start - hip).norm() < 1e-6 && (c.end - left_knee).norm() < 1e-6) {
      found = true;
      EXPECT_EQ(c.color.b, FigureStyle{}.left.b);
    }
  EXPECT_TRUE(found);
}

TEST(BvhFigure, SidesFromTheUsualNames) {
  Skeleton s;
  for (const char* name : {"Hips", "LeftArm", "RightArm", "thigh_l", "thigh_r", "l_hand", "r_hand",
                           "LHipJoint", "RHipJoint", "LowerBack", "thigh_l_end"}) {
    Bone bone;
    bone.name = name;
    s.bones.push_back(bone);
  }
  using enum BodySide;
  EXPECT_EQ(body_sides(s), (std::vector<BodySide>{centre, left, right, left, right, left, right,
                                                  left, right, centre, left}));
}

// The CMU walk's OFFSETs and root positions times `scale` (inches to metres, say).
std::string scaled_walk(double scale) {
  std::istringstream in(test::read_text(test::shared_path("mocap/bvh/cmu_12_01-walk.bvh")));
  std::string out, line;
  bool rows = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string first;
    words >> first;
    if (first == "OFFSET" || rows) {
      std::vector<double> v;
      for (double x; words >> x;) v.push_back(x);
      if (rows) v.insert(v.begin(), std::stod(first));
      for (std::size_t i = 0; i < v.size(); ++i)
        if (!rows || i < 3) v[i] *= scale;
      out += rows ? "" : "OFFSET ";
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (i) out += ' ';
        out += std::to_string(v[i]);
      }
      out += "\n";
      continue;
    }
    out += line + "\n";
    if (first == "Frame") rows = true;
  }
  return out;
}

TEST(BvhFigure, CmuWalkIsFramedAlikeInAnyUnit) {
  KINEMA_REQUIRE_SHARED();
  ClipOptions options;
  options.width = 320;
  options.height = 240;
  options.ground = false;  // the grid's lines fall at round numbers of the unit
  Renderer renderer;
  std::vector<Box> boxes;
  for (double scale : {1.0, 0.0254, 100.0}) {
    const Clip clip = parse_bvh(scaled_walk(scale), "walk.bvh");
    const ClipView view = ClipView::analyse(clip.skeleton, clip.motion, options);
    EXPECT_EQ(view.up(), Eigen::Vector3d::UnitY());
    boxes.push_back(figure_box(renderer.render(view.scene(200))));
  }
  const Box& a = boxes[0];
  EXPECT_GT(a.count, 1500);                    // both sides drawn
  EXPECT_GT(a.y1 - a.y0, options.height / 2);  // fills most of the height
  EXPECT_GT(a.x0, 2);
  EXPECT_LT(a.y1, options.height - 3);
  for (const Box& b : boxes) {
    EXPECT_LE(std::abs(b.x0 - a.x0) + std::abs(b.x1 - a.x1), 2);
    EXPECT_LE(std::abs(b.y0 - a.y0) + std::abs(b.y1 - a.y1), 2);
    EXPECT_NEAR(b.count, a.count, 0.02 * a.count);
  }
}

const std::string camera_data = std::string(KINEMA_SOURCE_DIR) + "/tests/data/camera/";

// Rokoko-like: the OFFSETs are a tenth of what the translation channels place, so that the
// rest pose is 17 tall for a figure that dances 170 tall. The bones and the floor are sized
// by the motion (they were by the rest pose: bones of radius 0.37, a floor under the feet).
TEST(BvhFigure, ScaleComesFromTheMotionWhenTheRestPoseIsTiny) {
  const Clip clip = read_clip(camera_data + "rokoko_tiny_rest.bvh", "");
  const Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  EXPECT_LT(rest_height(clip.skeleton, up), 20.0);
  ClipOptions options;
  options.width = 160;
  options.height = 120;
  const ClipView view = ClipView::analyse(clip.skeleton, clip.motion, options);
  EXPECT_GT(view.figure_height(), 150.0);
  EXPECT_LT(view.figure_height(), 200.0);
  EXPECT_DOUBLE_EQ(view.bone_radius(), default_bone_radius(view.figure_height()));
  const Scene scene = view.scene(10);
  ASSERT_TRUE(scene.ground);
  EXPECT_GE(scene.ground->fade_radius, 3 * 150.0);
}

// One definition of the figure's size for every clip: joint positions taken from a CMU clip
// (which have no rest pose) give the figure the clip's height and bones, so that they draw
// alike (a CMU figure was as tall as its rest pose, the positions as their motion).
TEST(BvhFigure, JointPositionsOfAClipHaveItsScale) {
  const Clip clip = read_clip(test::sample_asf, test::sample_amc);
  const Skeleton& s = clip.skeleton;
  const int frames = clip.motion.frame_count();
  std::vector<double> xyz;
  std::vector<int> parents;
  std::vector<std::string> names;
  Pose pose;
  for (int f = 0; f < frames; ++f) {
    forward_kinematics(s, clip.motion.frame(f), pose);
    for (const auto& p : pose.tip) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  }
  for (const auto& bone : s.bones) {
    parents.push_back(bone.parent);
    names.push_back(bone.name);
  }
  const Clip positions = clip_from_positions(xyz, frames, parents, names, 120.0);
  const ClipView a = ClipView::analyse(s, clip.motion, ClipOptions{});
  const ClipView b = ClipView::analyse(positions.skeleton, positions.motion, ClipOptions{});
  EXPECT_NEAR(b.figure_height(), a.figure_height(), 1e-9 * a.figure_height());
  EXPECT_NEAR(b.bone_radius(), a.bone_radius(), 1e-9 * a.bone_radius());
  EXPECT_NEAR(b.ground_height(0), a.ground_height(0), 1e-9 * a.figure_height());
  // A walk's figure is about as tall as it stands.
  const double rest = rest_height(s, a.up());
  EXPECT_GT(a.figure_height(), 0.85 * rest);
  EXPECT_LT(a.figure_height(), 1.1 * rest);
}

// Axis Neuron's hands: the fingers are thin beside the arm, and their joints no wider than
// them (every bone had one radius, and the hand was a heap of spheres).
TEST(BvhFigure, FingersAreAFractionOfALimb) {
  const Clip clip = read_clip(camera_data + "axis_neuron_hands.bvh", "");
  const Skeleton& s = clip.skeleton;
  const ClipView view = ClipView::analyse(s, clip.motion, ClipOptions{});
  const double r = view.bone_radius();
  const auto radius_of = [&](const char* name) {
    const int bone = s.find_bone(name);
    EXPECT_GE(bone, 0) << name;
    return view.bone_radii()[std::size_t(bone)];
  };
  for (const char* limb : {"RightArm", "RightForeArm", "RightHand", "LeftUpLeg", "Spine2", "Head"})
    EXPECT_EQ(radius_of(limb), r) << limb;
  for (const char* finger : {"RightHandIndex1", "RightHandIndex2", "RightHandIndex3",
                             "RightHandThumb2", "LeftHandPinky3", "RightInHandMiddle"})
    EXPECT_LT(radius_of(finger), 0.4 * r) << finger;
  // Every finger joint's sphere is at most joint_radius_scale times the bone that ends there.
  const Figure figure = view.figure(10, FigureStyle{});
  const Pose pose = view.pose(10);
  int spheres = 0;
  for (std::size_t i = 0; i < s.bones.size(); ++i) {
    const std::string& name = s.bones[i].name;
    if (name.find("Hand") == std::string::npos || name == "RightHand" || name == "LeftHand")
      continue;
    for (const Capsule& c : figure.capsules) {
      if (c.start != c.end || (pose.tip[i].cast<float>() - c.start).norm() > 1e-4f) continue;
      EXPECT_LE(c.radius, FigureStyle{}.joint_radius_scale * view.bone_radii()[i] + 1e-6) << name;
      ++spheres;
    }
  }
  EXPECT_GE(spheres, 30);
}

// A MakeHuman-like head: its face bones (jaw, eyes, lips) start from the head's joint, about
// a head's length away, and end a couple of centimetres further on. Drawn finer, in
// proportion to their length; the neck and head keep the body's radius.
std::string joint_text(const std::string& name, const std::string& offset,
                       const std::string& inside) {
  return "JOINT " + name + "\n{\nOFFSET " + offset +
         "\nCHANNELS 3 Zrotation Xrotation Yrotation\n" + inside + "}\n";
}

TEST(BvhFigure, FaceBonesAreFinerThanTheNeck) {
  std::string face;
  int triples = 5;  // channels in threes: the root's two, upperleg.L's, neck01's, head's
  for (const char* bone : {"jaw", "eye.L", "eye.R", "lip.T", "lip.B", "cheek.L", "cheek.R"}) {
    face += joint_text(
        bone, "1.5 6 9",
        joint_text(std::string(bone) + "_tip", "0 0 2", "End Site\n{\nOFFSET 0 0 1\n}\n"));
    triples += 2;
  }
  const std::string text =
      "HIERARCHY\nROOT root\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n" +
      joint_text("upperleg.L", "10 -5 0", "End Site\n{\nOFFSET 0 -85 0\n}\n") +
      joint_text("neck01", "0 60 0", joint_text("head", "0 12 0", face)) +
      "}\nMOTION\nFrames: 1\nFrame Time: 0.04\n";
  std::string row;
  for (int i = 0; i < 3 * triples; ++i) row += "0 ";
  const Clip clip = parse_bvh(text + row + "\n", "face.bvh");
  const ClipView view = ClipView::analyse(clip.skeleton, clip.motion, ClipOptions{});
  const auto radius_of = [&](const std::string& name) {
    return view.bone_radii()[std::size_t(clip.skeleton.find_bone(name))];
  };
  const double r = view.bone_radius();
  EXPECT_EQ(radius_of("neck01"), r);
  EXPECT_EQ(radius_of("head"), r);
  EXPECT_EQ(radius_of("upperleg.L"), r);
  for (const std::string bone : {"jaw", "eye.L", "lip.B"}) {
    EXPECT_LT(radius_of(bone), 0.9 * r) << bone;
    EXPECT_LT(radius_of(bone + "_tip"), 0.2 * r) << bone;
  }
}

// The body's look is unchanged where there is no hand of fingers or face: every bone of a
// CMU skeleton keeps the one radius (its hands end in two bones).
void expect_one_radius(const Clip& clip, const std::string& what) {
  const ClipView view = ClipView::analyse(clip.skeleton, clip.motion, ClipOptions{});
  for (double radius : view.bone_radii()) EXPECT_EQ(radius, view.bone_radius()) << what;
}

TEST(BvhFigure, CmuBonesKeepOneRadius) {
  expect_one_radius(read_clip(test::sample_asf, test::sample_amc), "sample");
}

TEST(BvhFigure, CmuBonesKeepOneRadiusInRealClips) {
  KINEMA_REQUIRE_SHARED();
  expect_one_radius(read_clip(test::shared_path("mocap/bvh/cmu_12_01-walk.bvh"), ""), "BVH");
  expect_one_radius(read_clip(test::shared_path("mocap/cmu/07-walk.asf"),
                              test::shared_path("mocap/cmu/07_05-walk.amc")),
                    "07_05");
}

}  // namespace
}  // namespace kinema::render
