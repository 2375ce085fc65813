// `kinema align` end to end, and --map-file on warp: the CSV it writes, its summary, bad
// input (exit 2, one line, nothing written), and the warp undone through the CSV.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "kinema/mocap/io/read_clip.h"
#include "kinema/mocap/kinematics.h"
#include "support/test_support.h"

namespace kinema {
namespace {

using test::run_kinema;

std::string q(const std::string& s) { return "'" + s + "'"; }

struct Rows {
  std::vector<std::string> comments;
  std::string header;
  std::vector<std::array<double, 2>> pairs;
};

Rows parse_rows(const std::string& csv) {
  Rows rows;
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("#", 0) == 0) {
      rows.comments.push_back(line);
    } else if (rows.header.empty()) {
      rows.header = line;
    } else {
      const std::size_t comma = line.find(',');
      rows.pairs.push_back({std::stod(line.substr(0, comma)), std::stod(line.substr(comma + 1))});
    }
  }
  return rows;
}

// The largest distance between the two motions' bone tips over all frames, in units.
double largest_tip_distance(const Clip& a, const Clip& b) {
  EXPECT_EQ(a.motion.frame_count(), b.motion.frame_count());
  double largest = 0;
  Pose pa, pb;
  for (int f = 0; f < std::min(a.motion.frame_count(), b.motion.frame_count()); ++f) {
    forward_kinematics(a.skeleton, a.motion.frame(f), pa);
    forward_kinematics(b.skeleton, b.motion.frame(f), pb);
    for (std::size_t k = 0; k < pa.tip.size(); ++k)
      largest = std::max(largest, (pa.tip[k] - pb.tip[k]).norm());
  }
  return largest;
}

class AlignCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = test::make_temp_dir();
    warped = dir + "/warped.amc";
    const test::RunResult r = run_kinema("warp " + q(test::sample_asf) + " " + q(test::sample_amc) +
                                         " --map 100:130,300:310 -o " + q(warped));
    ASSERT_EQ(r.status, 0) << r.err;
  }
  std::string dir, warped;
};

TEST_F(AlignCli, WritesOneRowPerReferenceFrameAndASummary) {
  const std::string csv = dir + "/warp.csv";
  const test::RunResult r = run_kinema("align " + q(test::sample_asf) + " " + q(test::sample_amc) +
                                       " " + q(warped) + " -o " + q(csv));
  ASSERT_EQ(r.status, 0) << r.err;
  const Rows rows = parse_rows(test::read_text(csv));
  EXPECT_EQ(rows.header, "reference_frame,motion_frame");
  const Clip source = read_clip(test::sample_asf, test::sample_amc);
  ASSERT_EQ(int(rows.pairs.size()), source.motion.frame_count());
  EXPECT_EQ(rows.pairs.front()[0], 1.0);  // AMC numbers
  EXPECT_EQ(rows.pairs.front()[1], 1.0);
  for (std::size_t i = 1; i < rows.pairs.size(); ++i) {
    EXPECT_EQ(rows.pairs[i][0], rows.pairs[i - 1][0] + 1);
    EXPECT_GT(rows.pairs[i][1], rows.pairs[i - 1][1]);
  }
  EXPECT_NEAR(rows.pairs[99][1], 130, 3.0);  // the pin 100:130
  bool cost = false;
  for (const std::string& c : rows.comments) cost |= c.rfind("# cost ", 0) == 0;
  EXPECT_TRUE(cost);
  // The summary: the largest offset is about the 30 frames of the first pin, 0.25 s.
  EXPECT_NE(r.err.find("+0.2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at most"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("reference frame"), std::string::npos) << r.err;
}

TEST_F(AlignCli, ToStandardOutputAndMapFileUndoesTheWarp) {
  const test::RunResult r = run_kinema("align " + q(test::sample_asf) + " " + q(test::sample_amc) +
                                       " " + q(warped) + " -o - -q");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const std::string csv = dir + "/warp.csv";
  test::write_text(csv, r.out);
  const std::string back = dir + "/back.amc";
  const test::RunResult w = run_kinema("warp " + q(test::sample_asf) + " " + q(warped) +
                                       " --map-file " + q(csv) + " -o " + q(back));
  ASSERT_EQ(w.status, 0) << w.err;
  const Clip source = read_clip(test::sample_asf, test::sample_amc);
  const Clip undone = read_clip(test::sample_asf, back);
  // Decimetres: within 2 cm everywhere but at the pins' corners, which the curve rounds.
  EXPECT_LT(largest_tip_distance(source, undone), 1.0);
}

TEST_F(AlignCli, AHandWrittenMapFileIsMapWithTheNewFrameFirst) {
  const std::string csv = dir + "/hand.csv", a = dir + "/a.amc", b = dir + "/b.amc";
  test::write_text(csv, "# by hand\nnew,old\n1,1\n130,100\n310,300\n");
  const test::RunResult r1 = run_kinema("warp " + q(test::sample_asf) + " " + q(test::sample_amc) +
                                        " --map-file " + q(csv) + " -o " + q(a));
  ASSERT_EQ(r1.status, 0) << r1.err;
  EXPECT_EQ(test::read_text(a), test::read_text(warped));
  test::write_text(csv, "old;new\n1;1\n100;130\n300;310\n");
  const test::RunResult r2 = run_kinema("warp " + q(test::sample_asf) + " " + q(test::sample_amc) +
                                        " --map-file " + q(csv) + " -o " + q(b));
  ASSERT_EQ(r2.status, 0) << r2.err;
  EXPECT_EQ(test::read_text(b), test::read_text(warped));
  // render takes it as it takes --map: the same frame, pixel for pixel.
  const std::string by_file = dir + "/file.png", by_map = dir + "/map.png";
  const std::string frame = " --frames 200 --size 96x72 -q -o ";
  const test::RunResult r3 =
      run_kinema("render " + q(test::sample_asf) + " " + q(test::sample_amc) + " --map-file " +
                 q(csv) + frame + q(by_file));
  ASSERT_EQ(r3.status, 0) << r3.err;
  const test::RunResult r4 =
      run_kinema("render " + q(test::sample_asf) + " " + q(test::sample_amc) +
                 " --map 100:130,300:310" + frame + q(by_map));
  ASSERT_EQ(r4.status, 0) << r4.err;
  EXPECT_EQ(test::read_text(by_file), test::read_text(by_map));
  EXPECT_FALSE(test::read_text(by_file).empty());
}

TEST_F(AlignCli, BadInputExitsTwoWithOneLine) {
  const std::string csv = dir + "/x.csv";
  const auto expect_refusal = [&](const std::string& arguments, const std::string& words) {
    const test::RunResult r = run_kinema(arguments);
    EXPECT_EQ(r.status, 2) << arguments << "\n" << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(csv));
  };
  const std::string pair = q(test::sample_asf) + " " + q(test::sample_amc) + " " + q(warped);
  expect_refusal("align " + pair + " --joints nosuch -o " + q(csv), "--joints");
  expect_refusal("align " + pair + " --window 0 -o " + q(csv), "--window");
  expect_refusal("align " + q(test::sample_amc) + " " + q(warped) + " -o " + q(csv), "ASF");
  // Another skeleton whose bones are all named otherwise (its root is still "root").
  std::string asf = test::read_text(test::sample_asf);
  for (std::size_t at = asf.find("name "); at != std::string::npos; at = asf.find("name ", at + 7))
    asf.insert(at + 5, "z");
  std::istringstream lines(asf.substr(asf.find(":hierarchy")));
  std::string renamed = asf.substr(0, asf.find(":hierarchy")), line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string word, out;
    while (words >> word)
      out += (out.empty() ? "  " : " ") +
             (word == "begin" || word == "end" || word == "root" || word[0] == ':' ? word
                                                                                   : "z" + word);
    renamed += out + "\n";
  }
  asf = renamed;
  const std::string other = dir + "/other.asf";
  test::write_text(other, asf);
  std::istringstream amc_lines(test::read_text(test::sample_amc));
  std::string amc;
  while (std::getline(amc_lines, line))
    amc += (std::isalpha(static_cast<unsigned char>(line[0])) && line.rfind("root", 0) != 0
                ? "z" + line
                : line) +
           "\n";
  const std::string other_amc = dir + "/other.amc";
  test::write_text(other_amc, amc);
  expect_refusal("align " + q(test::sample_asf) + " " + q(test::sample_amc) + " " + q(other) + " " +
                     q(other_amc) + " -o " + q(csv),
                 "--joints: no joint of the selection is in both");
  test::write_text(dir + "/bad.csv", "1,1\n50,x\n");
  const test::RunResult w =
      run_kinema("warp " + q(test::sample_asf) + " " + q(warped) + " --map-file " +
                 q(dir + "/bad.csv") + " -o " + q(dir + "/y.amc"));
  EXPECT_EQ(w.status, 2);
  EXPECT_NE(w.err.find("bad.csv:2:"), std::string::npos) << w.err;
}

TEST_F(AlignCli, StripAlignShowsTheMotionAligned) {
  const std::string clip = q(test::sample_asf) + " " + q(test::sample_amc);
  const std::string plain = dir + "/plain.png", aligned = dir + "/aligned.png";
  const std::string small = " --columns 3 --cell 160x120 ";
  const test::RunResult a =
      run_kinema("strip " + clip + " --after " + q(warped) + small + "-o " + q(plain));
  ASSERT_EQ(a.status, 0) << a.err;
  const test::RunResult b = run_kinema("strip " + clip + " --after " + q(warped) + " --align" +
                                       small + "-o " + q(aligned));
  ASSERT_EQ(b.status, 0) << b.err;
  // The aligned strip has a plot (the other has none), so it is taller: the PNG's IHDR.
  const auto png_height = [](const std::string& bytes) {
    return bytes.size() < 24 ? 0
                             : (std::uint8_t(bytes[20]) << 24) | (std::uint8_t(bytes[21]) << 16) |
                                   (std::uint8_t(bytes[22]) << 8) | std::uint8_t(bytes[23]);
  };
  EXPECT_GT(png_height(test::read_text(aligned)), png_height(test::read_text(plain)) + 100);
  const test::RunResult c = run_kinema("strip " + clip + " --speed 2 --align -o " + q(plain));
  EXPECT_EQ(c.status, 2);
  EXPECT_NE(c.err.find("--align"), std::string::npos) << c.err;
  const test::RunResult d =
      run_kinema("strip " + clip + " --after " + q(warped) + " --align-window 1 -o " + q(plain));
  EXPECT_EQ(d.status, 2);
  EXPECT_NE(d.err.find("--align"), std::string::npos) << d.err;
}

TEST_F(AlignCli, JointPositionsAgainstAnAcclaimClip) {
  const std::string positions = dir + "/warped.csv";
  ASSERT_EQ(run_kinema("positions " + q(test::sample_asf) + " " + q(warped) + " -o " + q(positions))
                .status,
            0);
  // The sample skeleton's parents, in the positions' joint order (the ASF's bone order).
  const std::string parents = "-1,0,1,2,3,4,0,6,7,8,9,0,11,12,13,14,13,16,17,18,13,20,21,22";
  const test::RunResult r = run_kinema("align " + q(test::sample_asf) + " " + q(test::sample_amc) +
                                       " " + q(positions) + " --parents " + parents + " -o - -q");
  ASSERT_EQ(r.status, 0) << r.err;
  const Rows rows = parse_rows(r.out);
  ASSERT_EQ(rows.pairs.size(), 396u);
  EXPECT_NEAR(rows.pairs[99][1], 130, 3.0);   // the pin 100:130
  EXPECT_NEAR(rows.pairs[299][1], 310, 3.0);  // the pin 300:310
}

TEST(AlignCliCmu, RunAgainstWalkAtAnotherRate) {
  KINEMA_REQUIRE_SHARED();
  const std::string asf = test::shared_path("mocap/cmu/07-walk.asf");
  const std::string amc = test::shared_path("mocap/cmu/07_05-walk.amc");
  const std::string dir = test::make_temp_dir();
  // The walk retimed, then as a BVH at 30 frames/s: another format, rate and numbering.
  ASSERT_EQ(
      run_kinema("warp " + q(asf) + " " + q(amc) + " --speed 0.8 -o " + q(dir + "/s.amc")).status,
      0);
  ASSERT_EQ(
      run_kinema("warp " + q(asf) + " " + q(dir + "/s.amc") + " --fps 30 -o " + q(dir + "/s.bvh"))
          .status,
      0);
  const test::RunResult r =
      run_kinema("align " + q(asf) + " " + q(amc) + " " + q(dir + "/s.bvh") + " -o - -q");
  ASSERT_EQ(r.status, 0) << r.err;
  const Rows rows = parse_rows(r.out);
  ASSERT_EQ(rows.pairs.size(), 517u);
  EXPECT_EQ(rows.pairs.front()[1], 0.0);  // BVH counts from 0
  // Reference frame 261 (index 260) is at 2.167 s; at 0.8x that is 2.708 s, BVH frame 81.25.
  EXPECT_NEAR(rows.pairs[260][1], 260 / 120.0 / 0.8 * 30, 1.0);
}

}  // namespace
}  // namespace kinema
