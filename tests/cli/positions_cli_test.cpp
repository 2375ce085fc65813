// Joint positions through the kinema binary (issue 24): render, strip, info, positions,
// warp and convert over a .npy or a positions CSV with --chain or --parents, and every bad
// file or option an exit status 2 with one line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ranges>

#include "kinema/mocap/joint_positions.h"
#include "kinema/mocap/positions/npy.h"
#include "support/positions_support.h"
#include "support/test_support.h"

namespace kinema {
namespace {

class PositionsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = test::make_temp_dir();
    walk = test::t2m_walk(frames, 20.0);
    test::write_text(dir + "/walk.npy", npy_bytes(walk, frames, 22));
    test::write_text(dir + "/walk_cm_zup.npy", npy_bytes(test::z_up_centimetres(walk), frames, 22));
  }
  // A .npy with its header dict as given, and `data` after it.
  void write_npy(const std::string& name, const std::string& dict, const std::string& data) {
    std::string header = dict;
    header.append((10 + header.size() + 1 + 63) / 64 * 64 - 10 - header.size() - 1, ' ');
    header += '\n';
    std::string bytes = std::string("\x93NUMPY\x01\x00", 8);
    bytes += char(header.size() & 0xff);
    bytes += char(header.size() >> 8);
    test::write_text(dir + "/" + name, bytes + header + data);
  }
  test::RunResult run(const std::string& arguments) { return test::run_kinema(arguments, dir); }
  // Exit status 2 and one line on stderr holding `text`.
  void expect_refused(const std::string& arguments, const std::string& text) {
    const test::RunResult r = run(arguments);
    EXPECT_EQ(r.status, 2) << arguments << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << arguments << ": " << r.err;
    EXPECT_NE(r.err.find(text), std::string::npos) << arguments << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << arguments;
  }

  static constexpr int frames = 30;
  std::string dir;
  std::vector<double> walk;
};

TEST_F(PositionsCli, InfoRenderAndStripTakeANpyWithItsChain) {
  const test::RunResult info = run("info walk.npy --chain t2m --fps-in 20");
  EXPECT_EQ(info.status, 0) << info.err;
  EXPECT_NE(info.out.find("joints   22 positions per frame, no rotations"), std::string::npos)
      << info.out;
  EXPECT_EQ(info.out.find("angle"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("left_shoulder"), std::string::npos);
  // A joint's length is its distance to its parent at the first frame.
  const double dx = walk[3] - walk[0], dy = walk[4] - walk[1], dz = walk[5] - walk[2];
  char length[32];
  std::snprintf(length, sizeof length, " %.4g ", std::sqrt(dx * dx + dy * dy + dz * dz));
  const std::size_t row = info.out.find(" left_hip ");
  ASSERT_NE(row, std::string::npos) << info.out;
  EXPECT_NE(info.out.substr(row, info.out.find('\n', row) - row).find(length), std::string::npos)
      << length << " in " << info.out;
  EXPECT_NE(info.out.find("fps      20"), std::string::npos);
  EXPECT_NE(info.out.find("frames   30 (0 to 29)"), std::string::npos);
  // Explicit parents do as well as the preset; -1 marks the root.
  const std::string parents = "-1,0,0,0,1,2,3,4,5,6,7,8,9,9,9,12,13,14,16,17,18,19";
  const test::RunResult by_parents = run("info walk.npy --parents=" + parents);
  EXPECT_EQ(by_parents.status, 0) << by_parents.err;
  EXPECT_NE(by_parents.out.find("joint_21"), std::string::npos);

  for (const char* file : {"walk.npy", "walk_cm_zup.npy"}) {
    const test::RunResult r =
        run(std::string("render ") + file + " --chain t2m --fps-in 20 --size 160x120 -o " +
            std::filesystem::path(file).stem().string() + "/f_%02d.png");
    EXPECT_EQ(r.status, 0) << r.err;
  }
  EXPECT_EQ(test::files_with_bytes(dir + "/walk").size(), std::size_t(frames));
  EXPECT_EQ(test::files_with_bytes(dir + "/walk_cm_zup").size(), std::size_t(frames));
  const test::RunResult strip =
      run("strip walk.npy --chain t2m --fps-in 20 --speed 2 --cell 80x60 -o strip.png");
  EXPECT_EQ(strip.status, 0) << strip.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/strip.png"));
}

TEST_F(PositionsCli, RendersTheIssuesExampleToAVideo) {
  const test::RunResult r =
      run("render walk.npy --chain t2m --fps-in 20 --size 160x120 -o walk.mp4");
  if (r.err.find("video module") != std::string::npos) GTEST_SKIP() << r.err;
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_GT(std::filesystem::file_size(dir + "/walk.mp4"), 1000u);
}

// A manifest line of joint positions: the file alone, its chain in a column (a preset, or
// parents), the same files as render; a line without its chain says which columns give it.
TEST_F(PositionsCli, BatchTakesJointPositionsWithTheirChainInAColumn) {
  std::string parents = "-1";
  for (int p : find_chain("t2m")->parents | std::views::drop(1)) parents += "," + std::to_string(p);
  test::write_text(dir + "/jobs.csv",
                   "skeleton,output,chain,parents,fps_in,size,frames\n"
                   "walk.npy,out/preset/f_%03d.png,t2m,,20,80x60,0:2\n"
                   "walk_cm_zup.npy,out/parents/f_%03d.png,,\"" +
                       parents + "\",20,80x60,0:2\n");
  const test::RunResult r = run("batch -q jobs.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_EQ(run("render -q walk.npy --chain t2m --fps-in 20 --size 80x60 --frames 0:2 "
                "-o 'r/f_%03d.png'")
                .status,
            0);
  const auto single = test::files_with_bytes(dir + "/r");
  ASSERT_EQ(single.size(), 3u);
  EXPECT_EQ(test::files_with_bytes(dir + "/out/preset"), single);
  EXPECT_EQ(test::files_with_bytes(dir + "/out/parents").size(), 3u);

  test::write_text(dir + "/no_chain.csv", "skeleton,output\nwalk.npy,out/none/f_%03d.png\n");
  const test::RunResult missing = run("batch -q no_chain.csv");
  EXPECT_EQ(missing.status, 2) << missing.err;
  EXPECT_EQ(missing.err,
            "kinema: no_chain.csv:2: 'walk.npy' holds joint positions: give their chain in a "
            "'chain' column (a preset: t2m, smpl, h36m) or a 'parents' column, or --chain on the "
            "command line\n");
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/none"));
}

TEST_F(PositionsCli, PositionsWritesThemBackAndReadsItsOwnCsv) {
  ASSERT_EQ(run("positions walk.npy --chain t2m -o p.csv").status, 0);
  const std::string csv = test::read_text(dir + "/p.csv");
  const std::vector<test::PositionRow> rows = test::parse_positions_csv(csv);
  ASSERT_EQ(rows.size(), std::size_t(frames * 22));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_NEAR(rows[i].x, walk[3 * i], 1e-12);
    EXPECT_NEAR(rows[i].y, walk[3 * i + 1], 1e-12);
    EXPECT_NEAR(rows[i].z, walk[3 * i + 2], 1e-12);
  }
  // The CSV back in: the same CSV again, and the same .npy.
  const test::RunResult again = run("positions p.csv --chain t2m");
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(again.out, csv);
  ASSERT_EQ(run("positions p.csv --chain t2m -o p.npy").status, 0);
  const NpyPositions back = parse_npy_positions(test::read_text(dir + "/p.npy"), "p.npy");
  EXPECT_EQ(back.frame_count, frames);
  ASSERT_EQ(back.xyz.size(), walk.size());
  for (std::size_t i = 0; i < walk.size(); ++i) EXPECT_NEAR(back.xyz[i], walk[i], 1e-12);
}

TEST_F(PositionsCli, WarpLerpsPositionsIntoNpyOrCsv) {
  ASSERT_EQ(run("warp walk.npy --chain t2m --fps-in 20 --speed 0.5 -o slow.npy").status, 0);
  const NpyPositions slow = parse_npy_positions(test::read_text(dir + "/slow.npy"), "slow.npy");
  ASSERT_EQ(slow.frame_count, 2 * frames - 1);
  // New frame 2k+1 lies halfway between old frames k and k+1.
  for (int k = 0; k + 1 < frames; ++k)
    for (int i = 0; i < 66; ++i) {
      const double a = walk[std::size_t(66 * k + i)], b = walk[std::size_t(66 * (k + 1) + i)];
      EXPECT_NEAR(slow.xyz[std::size_t(66 * (2 * k + 1) + i)], 0.5 * (a + b), 1e-12);
    }
  ASSERT_EQ(run("warp walk.npy --chain t2m --speed 2 -o fast.csv").status, 0);
  EXPECT_EQ(test::parse_positions_csv(test::read_text(dir + "/fast.csv")).size(), 15u * 22);
  expect_refused("warp walk.npy --chain t2m --speed 2 -o fast.bvh",
                 "fast.bvh: warped joint positions are written as .npy or CSV");
  expect_refused("warp walk.npy --chain t2m --speed 2 -o fast.amc",
                 "fast.amc: warped joint positions are written as .npy or CSV");
  EXPECT_FALSE(std::filesystem::exists(dir + "/fast.bvh"));
}

TEST_F(PositionsCli, ConvertToBvhIsRefused) {
  expect_refused("convert walk.npy --chain t2m -o walk.bvh",
                 "walk.npy: joint positions have no rotations, and a BVH needs them");
  EXPECT_FALSE(std::filesystem::exists(dir + "/walk.bvh"));
}

TEST_F(PositionsCli, EveryBadFileAndOptionIsOneLine) {
  const std::string data(std::size_t(frames) * 22 * 3 * 8, '\0');
  const auto dict = [](const std::string& descr, const std::string& shape, bool fortran) {
    return "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") +
           ", 'shape': " + shape + ", }";
  };
  write_npy("fortran.npy", dict("<f8", "(30, 22, 3)", true), data);
  write_npy("ints.npy", dict("<i8", "(30, 22, 3)", false), data);
  write_npy("flat.npy", dict("<f8", "(30, 66)", false), data);
  write_npy("short.npy", dict("<f8", "(30, 22, 3)", false), data.substr(0, 1000));
  std::vector<double> nan = walk;
  nan[100] = std::nan("");
  test::write_text(dir + "/nan.npy", npy_bytes(nan, frames, 22));
  test::write_text(dir + "/bad.csv", "frame,bone,x,y,z\n0,a,1,2,3\n0,b,1,2\n");
  const std::string expected = "expected a (frames, joints, 3) float32 or float64 array in C order";
  expect_refused("info fortran.npy --chain t2m", "fortran.npy: the array is in Fortran order");
  expect_refused("render ints.npy --chain t2m -o x.png", "ints.npy: dtype '<i8': " + expected);
  expect_refused("info flat.npy --chain t2m", "flat.npy: shape (30, 66): " + expected);
  expect_refused("info short.npy --chain t2m", "(cut short)");
  expect_refused("render nan.npy --chain t2m -o x.png",
                 "nan.npy: frame 1, joint 11: the position is not a finite number");
  expect_refused("info walk.npy --chain smpl",
                 "walk.npy: the chain smpl has 24 joints, the file 22 (the preset of 22 joints "
                 "is t2m)");
  expect_refused("info walk.npy --chain kit", "walk.npy: no chain is named 'kit': t2m, smpl, h36m");
  expect_refused("info walk.npy", "walk.npy: joint positions need their chain");
  expect_refused("info walk.npy --parents=-1,0,1", "walk.npy: 3 parents for the file's 22 joints");
  expect_refused("info walk.npy --parents=-1,x", "'x' is not a joint index");
  expect_refused("info walk.npy --chain t2m --parents=-1,0", "a chain is given twice");
  expect_refused("info walk.npy --chain t2m --joint-names=a,b", "2 joint names for 22 joints");
  expect_refused("info walk.npy --chain t2m walk.npy", "joint positions are a whole clip");
  expect_refused("info bad.csv --parents=-1,0", "bad.csv:3: 4 cells, not 5 (frame,bone,x,y,z)");
  expect_refused("info " + test::sample_asf + " " + test::sample_amc + " --chain t2m",
                 "a chain is for joint positions (.npy or CSV), not this file");
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.png"));
}

}  // namespace
}  // namespace kinema
