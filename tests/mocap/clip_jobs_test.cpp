// The jobs over one clip (clip_jobs.h): positions, warp, convert and info, called as the CLI
// and the Python module call them, each bad request an InputError about its field.
#include "kinema/mocap/io/clip_jobs.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/mocap/acclaim/acclaim.h"
#include "support/test_support.h"

namespace kinema {
namespace {

namespace fs = std::filesystem;

std::string subject_of(const auto& call) {
  try {
    call();
  } catch (const InputError& e) {
    return e.subject();
  }
  return "(no error)";
}

std::string message_of(const auto& call) {
  try {
    call();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

WarpJob speed_job(const std::string& output, double speed) {
  WarpJob job;
  job.skeleton_path = test::sample_asf;
  job.motion_path = test::sample_amc;
  job.warp.kind = WarpRequest::Kind::speed;
  job.warp.speed = speed;
  job.output_path = output;
  return job;
}

TEST(WarpJob, ValidateNamesTheWarpAndTheOutput) {
  WarpJob job = speed_job("out.amc", 2);
  EXPECT_NO_THROW(job.validate());
  job.warp = {};
  EXPECT_EQ(subject_of([&] { job.validate(); }), "warp");
  job = speed_job("", 2);
  EXPECT_EQ(message_of([&] { job.validate(); }), "a file name is empty (give the path of a file)");
}

TEST(WarpJob, WritesTheClipWarpClipMakes) {
  const std::string dir = test::make_temp_dir();
  speed_job(dir + "/fast.amc", 2).run();
  const Skeleton skeleton = read_asf(test::sample_asf);
  const Motion written = read_amc(dir + "/fast.amc", skeleton);
  WarpRequest twice;
  twice.kind = WarpRequest::Kind::speed;
  twice.speed = 2;
  const Clip expected = warp_clip(read_clip(test::sample_asf, test::sample_amc), twice);
  const Motion original = read_amc(test::sample_amc, skeleton);
  ASSERT_EQ(written.frame_count(), expected.motion.frame_count());
  EXPECT_EQ(written.frame_count(), (original.frame_count() + 1) / 2);
  for (int f = 0; f < written.frame_count(); f += 50)
    for (int c = 0; c < skeleton.channel_count; ++c)
      EXPECT_NEAR(written.frame(f)[std::size_t(c)], expected.motion.frame(f)[std::size_t(c)], 1e-9)
          << "frame " << f << " channel " << c;
}

TEST(WarpJob, RefusesAnOutputTheClipCannotBeWrittenAs) {
  const std::string dir = test::make_temp_dir();
  // An Acclaim clip written as BVH is converted; named anything else it is an AMC. A BVH
  // clip is written as BVH only.
  speed_job(dir + "/fast.bvh", 2).run();
  EXPECT_EQ(read_file(dir + "/fast.bvh").rfind("HIERARCHY", 0), 0u);
  WarpJob from_bvh = speed_job(dir + "/again.amc", 2);
  from_bvh.skeleton_path = dir + "/fast.bvh";
  from_bvh.motion_path.clear();
  EXPECT_EQ(message_of([&] { from_bvh.run(); }),
            dir + "/again.amc: a warped BVH is written as BVH; name it .bvh");
  EXPECT_EQ(subject_of([&] { from_bvh.run(); }), "output");

  // Joint positions have no rotations for an AMC.
  PositionsJob positions;
  positions.skeleton_path = test::sample_asf;
  positions.motion_path = test::sample_amc;
  positions.output_path = dir + "/tips.npy";
  positions.run();
  WarpJob from_positions = speed_job(dir + "/tips.amc", 2);
  from_positions.skeleton_path = dir + "/tips.npy";
  from_positions.motion_path.clear();
  std::vector<int> parents;
  for (const Bone& bone : read_asf(test::sample_asf).bones) parents.push_back(bone.parent);
  from_positions.chain.parents = parents;
  EXPECT_EQ(subject_of([&] { from_positions.run(); }), "output");
  EXPECT_FALSE(fs::exists(dir + "/tips.amc"));
  from_positions.output_path = dir + "/tips-fast.npy";
  from_positions.run();
  EXPECT_TRUE(fs::exists(dir + "/tips-fast.npy"));
}

TEST(PositionsJob, WritesEveryTipOfEveryFrame) {
  const std::string dir = test::make_temp_dir();
  PositionsJob job;
  job.skeleton_path = test::sample_asf;
  job.motion_path = test::sample_amc;
  job.output_path = dir + "/tips.csv";
  job.run();
  const std::vector<test::PositionRow> rows = test::parse_positions_csv(read_file(job.output_path));
  const Clip clip = read_clip(test::sample_asf, test::sample_amc);
  EXPECT_EQ(rows.size(), std::size_t(clip.motion.frame_count()) * clip.skeleton.bones.size());
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.front().frame, clip.motion.first_frame);
  EXPECT_EQ(rows.front().bone, clip.skeleton.bones.front().name);
}

TEST(ConvertJob, WritesBvhAndNamesABadOutput) {
  const std::string dir = test::make_temp_dir();
  ConvertJob job;
  job.skeleton_path = test::sample_asf;
  job.motion_path = test::sample_amc;
  job.output_path = dir + "/walk.amc";
  EXPECT_EQ(message_of([&] { job.validate(); }),
            dir + "/walk.amc: convert writes BVH; name the output .bvh");
  EXPECT_EQ(subject_of([&] { job.validate(); }), "output");
  job.output_path = dir + "/walk.bvh";
  job.run();
  const Clip bvh = read_clip(job.output_path, "");
  EXPECT_EQ(bvh.format, ClipFormat::bvh);
  EXPECT_EQ(bvh.motion.frame_count(),
            read_clip(test::sample_asf, test::sample_amc).motion.frame_count());
}

// A motion missing a bone in one frame, read leniently: its warning reaches the sink once.
TEST(InfoJob, ReadsTheClipItsBoundsAndHandsOnWarnings) {
  InfoJob skeleton_only{test::sample_asf, "", {}};
  const InfoJob::Result alone = skeleton_only.run();
  EXPECT_EQ(alone.clip.motion.frame_count(), 0);
  EXPECT_FALSE(alone.bounds);

  std::string amc = read_file(test::sample_amc);
  const std::size_t frame2 = amc.find("\n2\n");
  const std::size_t lfemur = amc.find("\nlfemur ", frame2);
  amc.erase(lfemur, amc.find('\n', lfemur + 1) - lfemur);
  const std::string dir = test::make_temp_dir();
  std::ofstream(dir + "/damaged.amc") << amc;
  InfoJob damaged{test::sample_asf, dir + "/damaged.amc", {}};
  damaged.reading.motion.lenient = true;
  std::vector<std::string> warnings;
  const InfoJob::Result read = damaged.run([&](const std::string& w) { warnings.push_back(w); });
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("'lfemur' is missing from frame 2"), std::string::npos) << warnings[0];
  EXPECT_TRUE(read.clip.warnings.empty());
  ASSERT_TRUE(read.bounds);
  EXPECT_LT(read.bounds->min.z(), read.bounds->max.z());
  EXPECT_EQ(subject_of([] { InfoJob{}.validate(); }), "skeleton");
}

}  // namespace
}  // namespace kinema
