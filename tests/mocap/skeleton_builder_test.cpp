// build_skeleton on documents made in code: the layout, the classification of channels, and
// every structural error it names (as ozz's skeleton builder tests try every invalid input).
#include "kinema/mocap/skeleton_builder.h"

#include <gtest/gtest.h>

#include <numbers>

#include "kinema/base/error.h"
#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/mocap/kinematics.h"
#include "kinema/mocap/timewarp.h"
#include "support/test_support.h"

namespace kinema {
namespace {

DocumentBone bone(const std::string& name, std::vector<Dof> dofs = {}, bool root = false,
                  int line = 0) {
  DocumentBone b;
  b.bone.name = name;
  b.bone.dofs = std::move(dofs);
  b.bone.direction = Eigen::Vector3d::UnitX();
  b.bone.length = 1;
  b.root = root;
  b.line = line;
  return b;
}

// root → a → b, root → c; given in the order c, b, root, a, so the builder must reorder.
SkeletonDocument tree() {
  SkeletonDocument d;
  d.path = "code";
  d.bones = {bone("c", {Dof::rz}, false, 1), bone("b", {Dof::rx, Dof::l}, false, 2),
             bone("root", {Dof::tx, Dof::ty, Dof::tz}, true, 3), bone("a", {}, false, 4)};
  d.links = {{2, 3, 10}, {3, 1, 11}, {2, 0, 12}};
  return d;
}

std::string build_error(SkeletonDocument d) {
  try {
    build_skeleton(std::move(d));
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SkeletonBuilder, ParentsBeforeChildrenInLinkOrder) {
  const Skeleton s = build_skeleton(tree());
  ASSERT_EQ(s.bones.size(), 4u);
  const char* names[] = {"root", "a", "b", "c"};
  const int parents[] = {-1, 0, 1, 0};
  const int offsets[] = {0, 3, 3, 5};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(s.bones[i].name, names[i]);
    EXPECT_EQ(s.bones[i].parent, parents[i]);
    EXPECT_EQ(s.bones[i].channel_offset, offsets[i]);
  }
  EXPECT_EQ(s.channel_count, 6);
}

TEST(SkeletonBuilder, ClassifiesChannelsOnce) {
  const Skeleton s = build_skeleton(tree());
  const BoneChannels& root = s.bones[0].channels;
  EXPECT_EQ(root.rotation_count, 0);
  EXPECT_EQ(root.translation, (std::array<int, 3>{0, 1, 2}));
  const BoneChannels& b = s.bones[2].channels;
  EXPECT_EQ(b.rotation_count, 1);
  EXPECT_EQ(b.rotation_axes[0], Axis::x);
  EXPECT_EQ(b.length, 1);
  EXPECT_EQ(b.translation, (std::array<int, 3>{-1, -1, -1}));
}

TEST(SkeletonBuilder, BvhRotationsAreReversedIntoApplicationOrder) {
  Bone acclaim;
  acclaim.dofs = {Dof::tx, Dof::rz, Dof::rx, Dof::ty, Dof::ry};
  BoneChannels c = classify_channels(acclaim);
  EXPECT_EQ(c.rotation, (std::array<int, 3>{1, 2, 4}));
  EXPECT_EQ(c.rotation_axes, (std::array<Axis, 3>{Axis::z, Axis::x, Axis::y}));
  Bone bvh = acclaim;
  bvh.rotations_about_own_axes = true;
  c = classify_channels(bvh);
  EXPECT_EQ(c.rotation, (std::array<int, 3>{4, 2, 1}));
  EXPECT_EQ(c.rotation_axes, (std::array<Axis, 3>{Axis::y, Axis::x, Axis::z}));
  EXPECT_EQ(c.translation, (std::array<int, 3>{0, 3, -1}));
}

TEST(SkeletonBuilder, AnglesToRadians) {
  SkeletonDocument d = tree();
  d.bones[0].bone.axis_angles_rad = {0, 0, 90};
  d.bones[0].bone.limits = {{-90, 45}};
  const Skeleton s = build_skeleton(d);
  EXPECT_NEAR(s.bones[3].axis_angles_rad.z(), std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(s.bones[3].limits[0].min, -std::numbers::pi / 2, 1e-15);
  EXPECT_TRUE(s.bones[3].axis.isApprox(axis_rotation(Axis::z, std::numbers::pi / 2)));
  d.angles_in_degrees = false;
  EXPECT_EQ(build_skeleton(d).bones[3].limits[0].min, -90.0);
}

TEST(SkeletonBuilder, StructuralErrors) {
  SkeletonDocument d = tree();
  d.bones[3].bone.name = "b";
  EXPECT_EQ(build_error(d), "code:4: duplicate bone name 'b'");
  d = tree();
  d.links.push_back({0, 1, 13});
  EXPECT_EQ(build_error(d), "code:13: bone 'b' already has a parent (line 11)");
  d = tree();
  d.links.pop_back();
  EXPECT_EQ(build_error(d), "code:1: bone 'c' has no parent in :hierarchy");
  d = tree();
  d.links = {{2, 0, 10}, {3, 1, 11}, {1, 3, 12}};  // a ↔ b, reachable from no root
  EXPECT_EQ(build_error(d), "code:11: cycle in :hierarchy: bone 'b' is not reachable from root");
  d = tree();
  d.links.push_back({0, 2, 14});
  EXPECT_EQ(build_error(d), "code:14: 'root' cannot be a child");
  d = tree();
  d.links.push_back({0, 7, 15});
  EXPECT_EQ(build_error(d), "code:15: a link names a bone that does not exist");
  d = tree();
  d.bones[1].bone.dofs = {Dof::rx, Dof::rx};
  EXPECT_EQ(build_error(d), "code:2: bone 'b': channel rx given twice");
}

TEST(SkeletonBuilder, AsfReadsThroughTheDocument) {
  const SkeletonDocument d = read_asf_document(test::read_text(test::sample_asf), test::sample_asf);
  EXPECT_TRUE(d.bones[0].root);
  EXPECT_EQ(d.bones[0].bone.name, "root");
  const Skeleton built = build_skeleton(d);
  const Skeleton parsed = read_asf(test::sample_asf);
  ASSERT_EQ(built.bones.size(), parsed.bones.size());
  for (std::size_t i = 0; i < built.bones.size(); ++i) {
    EXPECT_EQ(built.bones[i].name, parsed.bones[i].name);
    EXPECT_EQ(built.bones[i].axis, parsed.bones[i].axis);
  }
}

// --- The jobs check the spans they are given --------------------------------------------

TEST(Jobs, ForwardKinematicsChecksSizes) {
  const Skeleton s = build_skeleton(tree());
  std::vector<double> channels(6, 0.0);
  std::vector<Eigen::Matrix3d> r(4);
  std::vector<Eigen::Vector3d> start(4), tip(4), short_tip(3);
  EXPECT_NO_THROW(forward_kinematics(s, channels, r, start, tip));
  EXPECT_THROW(forward_kinematics(s, channels, r, start, short_tip), std::invalid_argument);
  channels.pop_back();
  try {
    forward_kinematics(s, channels, r, start, tip);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("has 6 channels and 4 bones, but was given 5 channels"),
              std::string::npos)
        << e.what();
  }
}

TEST(Jobs, SamplerChecksSizes) {
  const Skeleton s = build_skeleton(tree());
  Motion m;
  m.channel_count = 6;
  m.channels.assign(12, 0.0);
  const MotionSampler sampler(s);
  std::vector<double> out(6), small(5);
  EXPECT_NO_THROW(sampler.sample(m, 0.5, {}, out));
  EXPECT_THROW(sampler.sample(m, 0.5, {}, small), std::invalid_argument);
  EXPECT_THROW(sampler.sample(m, 0.5, small, out), std::invalid_argument);
  m.channel_count = 4;
  m.channels.assign(8, 0.0);
  EXPECT_THROW(sampler.sample(m, 0.5, {}, out), std::invalid_argument);
}

}  // namespace
}  // namespace kinema
