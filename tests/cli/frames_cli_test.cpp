// kinema render --frames lists, --number and --start-number: which files a run writes.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>

#include "support/test_support.h"

namespace kinema {
namespace {
namespace fs = std::filesystem;

using test::sample_amc;
using test::sample_asf;

using test::files_with_bytes;

// The files directly in `dir` (its output directories have no subdirectories).
std::set<std::string> names_in(const std::string& dir) {
  return test::names_of(test::files_with_bytes(dir));
}

class FramesCli : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::make_temp_dir(); }
  void TearDown() override { fs::remove_all(dir_); }
  test::RunResult render(const std::string& args) {
    return test::run_kinema(
        "render '" + sample_asf + "' '" + sample_amc + "' --size 32x24 -q " + args, dir_);
  }
  std::string dir_;
};

TEST_F(FramesCli, AListRendersItsFramesUnderTheirNumbers) {
  const auto r = render("--frames 1,50,100-102,200:220:10 -o 'a/f_%03d.png'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(names_in(dir_ + "/a"),
            (std::set<std::string>{"f_001.png", "f_050.png", "f_100.png", "f_101.png", "f_102.png",
                                   "f_200.png", "f_210.png", "f_220.png"}));
}

// What ffmpeg's image2 reader wants after a stepped range: files 0, 1, 2, ... or from N,
// holding the same pictures as the frame-numbered files.
TEST_F(FramesCli, NumberIndexCountsTheListFromStartNumber) {
  ASSERT_EQ(render("--frames 10:40:10 -o 'by_frame/f_%03d.png'").status, 0);
  const auto from_zero = render("--frames 10:40:10 --number index -o 'zero/f_%03d.png'");
  ASSERT_EQ(from_zero.status, 0) << from_zero.err;
  EXPECT_EQ(names_in(dir_ + "/zero"),
            (std::set<std::string>{"f_000.png", "f_001.png", "f_002.png", "f_003.png"}));
  const auto from_seven =
      render("--frames 10:40:10 --number index --start-number 7 -o 'seven/f_%03d.png'");
  ASSERT_EQ(from_seven.status, 0) << from_seven.err;
  EXPECT_EQ(names_in(dir_ + "/seven"),
            (std::set<std::string>{"f_007.png", "f_008.png", "f_009.png", "f_010.png"}));
  const auto by_frame = files_with_bytes(dir_ + "/by_frame");
  const auto seven = files_with_bytes(dir_ + "/seven");
  EXPECT_EQ(seven.at("f_007.png"), by_frame.at("f_010.png"));
  EXPECT_EQ(seven.at("f_010.png"), by_frame.at("f_040.png"));
  // The list's order, not the frames': 30 first is file 0.
  ASSERT_EQ(render("--frames 30,10 --number index -o 'order/f_%d.png'").status, 0);
  EXPECT_EQ(files_with_bytes(dir_ + "/order").at("f_0.png"), by_frame.at("f_030.png"));
}

// Shards of a list write, between them, exactly the single run's files, with either
// numbering, and --skip-existing looks for the files under the numbers they are written as.
TEST_F(FramesCli, ShardsOfAListWriteTheSingleRunsFiles) {
  for (const std::string numbering : {"", " --number index --start-number 1"}) {
    fs::remove_all(dir_ + "/one");
    fs::remove_all(dir_ + "/shards");
    const std::string frames = "--frames 5,1,60-63,100:130:15" + numbering;
    ASSERT_EQ(render(frames + " -o 'one/f_%03d.png'").status, 0);
    for (int i = 0; i < 3; ++i) {
      const auto r = render(frames + " --shard " + std::to_string(i) + "/3 -o 'shards/f_%03d.png'");
      ASSERT_EQ(r.status, 0) << r.err;
    }
    EXPECT_EQ(files_with_bytes(dir_ + "/shards"), files_with_bytes(dir_ + "/one")) << numbering;
    EXPECT_EQ(files_with_bytes(dir_ + "/one").size(), 9u);
    const auto again =
        test::run_kinema("render '" + sample_asf + "' '" + sample_amc + "' --size 32x24 " + frames +
                             " --skip-existing -o 'one/f_%03d.png'",
                         dir_);
    ASSERT_EQ(again.status, 0) << again.err;
    EXPECT_NE(again.err.find("wrote 0 frames"), std::string::npos) << again.err;
  }
}

TEST_F(FramesCli, BadListsAndNumberingAreUsageErrors) {
  const std::pair<const char*, const char*> cases[] = {
      {"--frames 1,x",
       "kinema render: --frames: 'x': expected a frame N, a range A-B or "
       "A:B[:STEP], comma-separated (see 'kinema render --help')\n"},
      {"--frames 1,50,40-60", "kinema render: --frames: frame 50 is listed twice"},
      {"--frames 390-400",
       "kinema render: --frames: '390-400' is outside the motion, which has frames 1 to 396"},
      {"--start-number 3", "kinema render: --start-number goes with --number index"},
      {"--number frames", "kinema render: --number: expected frame or index, got 'frames'"},
      {"--frames 1,3 -o v.gif", "kinema render: --frames: a step or gaps do not go with video"},
      {"--frames 1:3 --number index -o v.gif",
       "kinema render: --number: index (numbering files in order; a video is one file) does "
       "not go with video output"},
  };
  for (const auto& [args, message] : cases) {
    const std::string a = args;
    const auto r = render(a.find(" -o ") == std::string::npos ? a + " -o 'out/f_%03d.png'" : a);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(r.err.rfind(message, 0), 0u) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir_ + "/out")) << args;
  }
}

}  // namespace
}  // namespace kinema
