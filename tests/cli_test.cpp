// The kinema binary: info, positions, usage errors and input errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "kinema/kinematics.h"
#include "kinema/mocap.h"
#include "test_support.h"

namespace kinema {
namespace {

using test::sample_amc;
using test::sample_asf;

TEST(Cli, HelpListsCommands) {
  const auto r = test::run_kinema("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("info"), std::string::npos);
  EXPECT_NE(r.out.find("positions"), std::string::npos);
  const auto p = test::run_kinema("positions --help");
  EXPECT_EQ(p.status, 0);
  EXPECT_NE(p.out.find("--output"), std::string::npos);
}

TEST(Cli, UsageErrorsExitTwoWithOneLine) {
  for (const char* args : {"", "frobnicate", "positions --bogus a b", "info"}) {
    const auto r = test::run_kinema(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find("--help"), std::string::npos) << args;
  }
}

TEST(Cli, InfoDescribesSampleSkeletonAndMotion) {
  const auto r = test::run_kinema("info '" + sample_asf + "' '" + sample_amc + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("lfemur"), std::string::npos);
  EXPECT_NE(r.out.find("fps      120"), std::string::npos);
  // From the first frame to the last (Motion::duration_seconds): 395 / 120, not 396 / 120.
  EXPECT_NE(r.out.find("duration 3.292 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bounds"), std::string::npos);
}

TEST(Cli, BadInputGivesPathLineAndStatusTwo) {
  const std::string dir = test::make_temp_dir();
  test::write_text(dir + "/bad.amc",
                   ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0 0\nnosuchbone 1 2 3\n");
  const auto r = test::run_kinema("positions '" + sample_asf + "' '" + dir + "/bad.amc' -o '" +
                                  dir + "/out.csv'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("kinema: " + dir + "/bad.amc:5: bone 'nosuchbone'", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1) << "only bad.amc";
  const auto missing = test::run_kinema("info /nonexistent.asf");
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.err, "kinema: /nonexistent.asf: cannot open file: No such file or directory\n");
  std::filesystem::remove_all(dir);
}

TEST(Cli, OutputThroughSymlinksAndDevices) {
  const std::string dir = test::make_temp_dir();
  const std::string args = "positions '" + sample_asf + "' '" + sample_amc + "' -o ";
  // A symlink at the output name is replaced, never followed: whoever planted it cannot
  // make kinema overwrite the file it points to.
  test::write_text(dir + "/real.csv", "old");
  std::filesystem::create_symlink(dir + "/real.csv", dir + "/link.csv");
  ASSERT_EQ(test::run_kinema(args + "'" + dir + "/link.csv'").status, 0);
  EXPECT_FALSE(std::filesystem::is_symlink(dir + "/link.csv"));
  EXPECT_GT(std::filesystem::file_size(dir + "/link.csv"), 1000u);
  EXPECT_EQ(test::read_text(dir + "/real.csv"), "old");
  // A device is written to, not replaced (a copy of /dev/null, where mknod is allowed).
  const std::string device = dir + "/null";
  if (std::system(("mknod -m 666 '" + device + "' c 1 3 2>/dev/null").c_str()) == 0) {
    ASSERT_EQ(test::run_kinema(args + "'" + device + "'").status, 0);
    EXPECT_TRUE(std::filesystem::is_character_file(device));
  }
  const auto out = test::run_kinema(args + "/dev/stdout");
  EXPECT_EQ(out.status, 0);
  EXPECT_EQ(out.out.rfind("frame,bone,x,y,z\n1,root,", 0), 0u);
  std::filesystem::remove_all(dir);
}

TEST(Cli, PositionsCsvShape) {
  const std::string dir = test::make_temp_dir();
  const auto r = test::run_kinema("positions '" + sample_asf + "' '" + sample_amc + "' -o '" + dir +
                                  "/p.csv'");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(dir + "/p.csv");
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header, "frame,bone,x,y,z");
  EXPECT_EQ(first.rfind("1,root,", 0), 0u) << first;
  std::filesystem::remove_all(dir);
}

// Every coordinate, root rows and bone rows alike, reads back as the double forward
// kinematics computed (before: %.9g, 9 significant digits, so 1e-6 was lost beyond 1000
// length units, and the root's rows looked shorter than the bones').
TEST(Cli, PositionsAreWrittenExactly) {
  const auto r = test::run_kinema("positions '" + sample_asf + "' '" + sample_amc + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const Clip clip = read_clip(sample_asf, sample_amc);
  const Poses poses = forward_kinematics(clip.skeleton, clip.motion);
  const auto rows = test::parse_positions_csv(r.out);
  const std::size_t bones = clip.skeleton.bones.size();
  ASSERT_EQ(rows.size(), std::size_t(poses.frame_count()) * bones);
  int inexact = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Eigen::Vector3d& tip = poses.tips(int(i / bones))[i % bones];
    inexact += rows[i].x != tip.x() || rows[i].y != tip.y() || rows[i].z != tip.z();
  }
  EXPECT_EQ(inexact, 0) << "of " << rows.size() << " rows";
}

// `kinema positions` against the independent implementation, every frame and bone.
void expect_cli_matches_reference(const std::string& asf, const std::string& amc,
                                  const std::string& reference) {
  const auto r = test::run_kinema("positions '" + test::shared_path("mocap/cmu/" + asf) + "' '" +
                                  test::shared_path("mocap/cmu/" + amc) + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto expected =
      test::parse_positions_csv(test::read_text(test::shared_path("mocap/reference/" + reference)));
  const auto actual = test::parse_positions_csv(r.out);
  ASSERT_EQ(actual.size(), expected.size());
  ASSERT_GT(actual.size(), 1000u);
  // Same frames and bones in the same order; coordinates within 1e-4.
  double worst = 0;
  for (std::size_t i = 0; i < actual.size(); ++i) {
    ASSERT_EQ(actual[i].frame, expected[i].frame) << "row " << i;
    ASSERT_EQ(actual[i].bone, expected[i].bone) << "row " << i;
    worst =
        std::max({worst, std::abs(actual[i].x - expected[i].x),
                  std::abs(actual[i].y - expected[i].y), std::abs(actual[i].z - expected[i].z)});
  }
  EXPECT_LT(worst, 1e-4);
}

TEST(CliCmu, PositionsWalk) {
  KINEMA_REQUIRE_SHARED();
  expect_cli_matches_reference("07-walk.asf", "07_05-walk.amc", "07_05-walk.positions.csv");
}

TEST(CliCmu, PositionsRun) {
  KINEMA_REQUIRE_SHARED();
  expect_cli_matches_reference("09-run.asf", "09_06-run.amc", "09_06-run.positions.csv");
}

}  // namespace
}  // namespace kinema
