// Frame lists (--frames): parsing, resolving against a motion, and shards of a list.
#include "kinema/base/frame_list.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "kinema/base/error.h"
#include "kinema/base/shard.h"

namespace kinema {
namespace {

std::vector<int> frames_of(const std::string& text, int first = 1, int last = 300) {
  return resolve_frame_list(parse_frame_list(text), first, last);
}

std::string error_of(const std::string& text, int first = 1, int last = 300) {
  try {
    frames_of(text, first, last);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(FrameList, EmptyIsEveryFrame) {
  EXPECT_TRUE(parse_frame_list("").every_frame());
  EXPECT_EQ(frames_of("", 0, 4), (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(FrameList, TheStepFormsOfBefore) {
  EXPECT_EQ(frames_of("7"), (std::vector<int>{7}));
  EXPECT_EQ(frames_of("3:6"), (std::vector<int>{3, 4, 5, 6}));
  EXPECT_EQ(frames_of("10:40:10"), (std::vector<int>{10, 20, 30, 40}));
  EXPECT_EQ(frames_of("10:45:10"), (std::vector<int>{10, 20, 30, 40}));
  EXPECT_EQ(frames_of("297:"), (std::vector<int>{297, 298, 299, 300}));
  EXPECT_EQ(frames_of(":3"), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(frames_of("::100"), (std::vector<int>{1, 101, 201}));
}

TEST(FrameList, ListsAndDashRangesInTheOrderWritten) {
  EXPECT_EQ(frames_of("1,50,100-103"), (std::vector<int>{1, 50, 100, 101, 102, 103}));
  EXPECT_EQ(frames_of("200-201,1:21:10,5"), (std::vector<int>{200, 201, 1, 11, 21, 5}));
  EXPECT_EQ(frames_of("4-4"), (std::vector<int>{4}));
}

TEST(FrameList, RefusesWhatItCannotRead) {
  for (const char* text : {"x", "1,", ",1", "1,,2", "1-", "-", "1-2-3", "1:x", "a-b", "1.5"})
    EXPECT_NE(error_of(text).find("expected a frame N, a range A-B or A:B[:STEP]"),
              std::string::npos)
        << text << ": " << error_of(text);
  EXPECT_EQ(error_of("5-2"), "'5-2': the first frame is after the last");
  EXPECT_EQ(error_of("9:3"), "'9:3': the first frame is after the last");
  EXPECT_EQ(error_of("1:9:0"), "'1:9:0': the step must be at least 1");
  // The library names no option: the command line adds "--frames".
  EXPECT_EQ(error_of("x").find("--"), std::string::npos);
}

TEST(FrameList, RefusesFramesOutsideTheMotionOrTwice) {
  EXPECT_EQ(error_of("301"), "frame 301 is outside the motion, which has frames 1 to 300");
  EXPECT_EQ(error_of("0"), "frame 0 is outside the motion, which has frames 1 to 300");
  EXPECT_EQ(error_of("290-310"), "'290-310' is outside the motion, which has frames 1 to 300");
  EXPECT_EQ(error_of("400:"), "'400:' is outside the motion, which has frames 1 to 300");
  EXPECT_EQ(error_of("1:4294967297"),
            "'1:4294967297' is outside the motion, which has frames 1 to 300");
  EXPECT_EQ(error_of("1,50,40-60"), "frame 50 is listed twice");
  EXPECT_EQ(error_of("1:300,1:300"), "frame 1 is listed twice");
  // A huge step is counted, not multiplied past the end.
  EXPECT_EQ(frames_of("1:300:99999999999999"), (std::vector<int>{1}));
}

TEST(FrameList, Contiguous) {
  EXPECT_TRUE(is_contiguous(frames_of("5-9")));
  EXPECT_TRUE(is_contiguous(frames_of("5:7,8-9")));
  EXPECT_FALSE(is_contiguous(frames_of("5-9,11")));
  EXPECT_FALSE(is_contiguous(frames_of("1:9:2")));
  EXPECT_FALSE(is_contiguous(frames_of("3,2")));
}

// Shards split the resolved list: between them they hold every listed frame once, in the
// list's order, whatever the pieces.
TEST(FrameList, ShardsPartitionTheList) {
  for (const char* text : {"1,50,100-200", "1:300:7,2,4-6", "300,1", "5", ""}) {
    const std::vector<int> frames = frames_of(text);
    for (int count : {1, 2, 3, 7, 200, 400}) {
      std::vector<int> joined;
      for (int index = 0; index < count; ++index) {
        const ShardBlock block = shard_block(Shard{index, count}, int(frames.size()));
        for (int k = block.begin; k < block.end; ++k) joined.push_back(frames[std::size_t(k)]);
      }
      EXPECT_EQ(joined, frames) << text << " in " << count << " shards";
    }
  }
}

}  // namespace
}  // namespace kinema
