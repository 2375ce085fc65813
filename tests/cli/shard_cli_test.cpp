// kinema render --shard and --skip-existing: shards together write exactly a single run's
// files, byte for byte; a second run with --skip-existing renders nothing.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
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
using test::names_of;

// "f_00010.png" ... for AMC frame numbers first..last.
std::set<std::string> frame_names(int first, int last) {
  std::set<std::string> names;
  for (int f = first; f <= last; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "f_%05d.png", f);
    names.insert(name);
  }
  return names;
}

class ShardCli : public ::testing::Test {
 protected:
  void SetUp() override {
    test::unset_scheduler_variables();
    dir_ = test::make_temp_dir();
  }
  void TearDown() override {
    test::unset_scheduler_variables();
    fs::remove_all(dir_);
  }
  // kinema render on the sample at a small size, in dir_.
  test::RunResult render(const std::string& arguments) {
    return test::run_kinema(
        "render '" + sample_asf + "' '" + sample_amc + "' --size 64x48 " + arguments, dir_);
  }
  // All shards of `count`, one after another, into NAME/sharded; then the single run into
  // NAME/one; the two must hold the same files with the same bytes.
  void expect_shards_match_single_run(const std::string& options, int count,
                                      const std::string& name = "run") {
    for (int index = 0; index < count; ++index) {
      const std::string shard = std::to_string(index) + "/" + std::to_string(count);
      const auto r =
          render(options + " --shard " + shard + " -o '" + name + "/sharded/f_%05d.png'");
      ASSERT_EQ(r.status, 0) << shard << ": " << r.err;
      EXPECT_NE(r.err.find(", shard " + shard), std::string::npos) << r.err;
    }
    ASSERT_EQ(render(options + " -q -o '" + name + "/one/f_%05d.png'").status, 0);
    const auto single = files_with_bytes(dir_ + "/" + name + "/one");
    const auto sharded = files_with_bytes(dir_ + "/" + name + "/sharded");
    ASSERT_FALSE(single.empty());
    EXPECT_EQ(names_of(sharded), names_of(single)) << count << " shards";
    for (const auto& [file, bytes] : single) {
      const auto it = sharded.find(file);
      if (it != sharded.end()) {
        EXPECT_TRUE(it->second == bytes) << file << " differs";
      }
    }
  }
  std::string dir_;
};

class ShardCounts : public ShardCli, public ::testing::WithParamInterface<int> {};

TEST_P(ShardCounts, TogetherWriteExactlyTheSingleRunsFilesByteForByte) {
  expect_shards_match_single_run("--frames 10:30", GetParam());
}

INSTANTIATE_TEST_SUITE_P(Counts, ShardCounts, ::testing::Values(1, 2, 3, 7));

TEST_F(ShardCli, EachShardRendersOneContiguousBlock) {
  // 21 frames in 3 shards: 7 each, in order.
  for (int index = 0; index < 3; ++index) {
    const std::string out = "s" + std::to_string(index);
    const auto r = render("--frames 10:30 --shard " + std::to_string(index) + "/3 -o '" + out +
                          "/f_%05d.png'");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("wrote 7 frames"), std::string::npos) << r.err;
    EXPECT_EQ(names_of(files_with_bytes(dir_ + "/" + out)),
              frame_names(10 + 7 * index, 16 + 7 * index));
  }
}

TEST_F(ShardCli, ShardsCountTheStepAndTheWarpedFrames) {
  // The shards split what the run renders: every 7th frame of the motion played twice as
  // fast, and the fixed camera, which frames the whole motion.
  expect_shards_match_single_run("--speed 2 --frames 20:150:7", 3, "warp");
  expect_shards_match_single_run("--camera fixed --label --frames 100:104", 2, "fixed");
}

TEST_F(ShardCli, MoreShardsThanFramesLeavesSomeEmptyAndSucceeds) {
  for (int index = 0; index < 5; ++index) {
    const auto r =
        render("--frames 10:12 --shard " + std::to_string(index) + "/5 -o 'out/f_%05d.png'");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_EQ(names_of(files_with_bytes(dir_ + "/out")), frame_names(10, 12));
  const auto empty = render("--frames 10:12 --shard 0/5 -o 'empty/f_%05d.png'");
  EXPECT_EQ(empty.status, 0);
  EXPECT_NE(empty.err.find("wrote 0 frames"), std::string::npos) << empty.err;
  EXPECT_TRUE(files_with_bytes(dir_ + "/empty").empty());
}

struct FileStamp {
  ino_t inode = 0;
  timespec modified{};
  bool operator==(const FileStamp& o) const {
    return inode == o.inode && modified.tv_sec == o.modified.tv_sec &&
           modified.tv_nsec == o.modified.tv_nsec;
  }
};

std::map<std::string, FileStamp> stamps(const std::string& dir) {
  std::map<std::string, FileStamp> result;
  for (const auto& entry : fs::directory_iterator(dir)) {
    struct stat s {};
    EXPECT_EQ(::stat(entry.path().c_str(), &s), 0);
    result[entry.path().filename().string()] = {s.st_ino, s.st_mtim};
  }
  return result;
}

TEST_F(ShardCli, SkipExistingRendersNothingTheSecondTimeAndTouchesNoFile) {
  const std::string args = "--frames 10:30 -o 'out/f_%05d.png' --skip-existing";
  const auto first = render(args);
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_NE(first.err.find("wrote 21 frames"), std::string::npos) << first.err;
  EXPECT_NE(first.err.find("skipped 0 that existed"), std::string::npos) << first.err;
  const auto before = stamps(dir_ + "/out");
  const auto bytes = files_with_bytes(dir_ + "/out");

  const auto second = render(args);
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_NE(second.err.find("wrote 0 frames"), std::string::npos) << second.err;
  EXPECT_NE(second.err.find("skipped 21 that existed"), std::string::npos) << second.err;
  EXPECT_EQ(stamps(dir_ + "/out"), before) << "a file was rewritten";

  // A pre-empted run: two files missing, and a temporary file a killed writer left behind.
  fs::remove(dir_ + "/out/f_00011.png");
  fs::remove(dir_ + "/out/f_00029.png");
  test::write_text(dir_ + "/out/.f_00011.png.kinema-Zq3xK9pLmW2a", "half a PNG");
  const auto resumed = render(args);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("wrote 2 frames"), std::string::npos) << resumed.err;
  EXPECT_NE(resumed.err.find("skipped 19 that existed"), std::string::npos) << resumed.err;
  fs::remove(dir_ + "/out/.f_00011.png.kinema-Zq3xK9pLmW2a");
  EXPECT_EQ(files_with_bytes(dir_ + "/out"), bytes);
  const auto after = stamps(dir_ + "/out");
  for (const auto& [name, stamp] : before) {
    if (name != "f_00011.png" && name != "f_00029.png") {
      EXPECT_EQ(after.at(name), stamp) << name;
    }
  }

  // With a shard, only its own block is looked at.
  fs::remove(dir_ + "/out/f_00010.png");
  const auto shard = render(args + " --shard 2/3");
  ASSERT_EQ(shard.status, 0) << shard.err;
  EXPECT_NE(shard.err.find("wrote 0 frames"), std::string::npos) << shard.err;
  EXPECT_NE(shard.err.find("skipped 7 that existed"), std::string::npos) << shard.err;
  EXPECT_FALSE(fs::exists(dir_ + "/out/f_00010.png"));

  // A symlink at a frame's name is not a frame kinema wrote: it is rendered, and the file
  // replaces the link.
  fs::remove(dir_ + "/out/f_00012.png");
  fs::create_symlink("f_00013.png", dir_ + "/out/f_00012.png");
  const auto linked = render(args);
  ASSERT_EQ(linked.status, 0) << linked.err;
  EXPECT_NE(linked.err.find("wrote 2 frames"), std::string::npos) << linked.err;
  EXPECT_FALSE(fs::is_symlink(dir_ + "/out/f_00012.png"));
  EXPECT_EQ(files_with_bytes(dir_ + "/out"), bytes);
}

TEST_F(ShardCli, AutoReadsASlurmJobArray) {
  // --array=1-3: task IDs 1, 2, 3 are shards 0, 1, 2.
  setenv("SLURM_ARRAY_TASK_COUNT", "3", 1);
  setenv("SLURM_ARRAY_TASK_MIN", "1", 1);
  setenv("SLURM_ARRAY_TASK_MAX", "3", 1);
  setenv("SLURM_ARRAY_TASK_STEP", "1", 1);
  for (int id = 1; id <= 3; ++id) {
    setenv("SLURM_ARRAY_TASK_ID", std::to_string(id).c_str(), 1);
    const std::string out = "t" + std::to_string(id);
    const auto r = render("--frames 10:30 --shard auto -o '" + out + "/f_%05d.png'");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find(", shard " + std::to_string(id - 1) + "/3"), std::string::npos) << r.err;
    EXPECT_EQ(names_of(files_with_bytes(dir_ + "/" + out)),
              frame_names(10 + 7 * (id - 1), 16 + 7 * (id - 1)));
  }
}

TEST_F(ShardCli, AutoReadsAKubernetesIndexedJobWithTheCountGiven) {
  setenv("JOB_COMPLETION_INDEX", "1", 1);
  const auto r = render("--frames 10:30 --shard auto --shard-count 3 -o 'out/f_%05d.png'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find(", shard 1/3"), std::string::npos) << r.err;
  EXPECT_EQ(names_of(files_with_bytes(dir_ + "/out")), frame_names(17, 23));
  const auto no_count = render("--frames 10:30 --shard auto -o 'out/f_%05d.png'");
  EXPECT_EQ(no_count.status, 2);
  EXPECT_NE(no_count.err.find("--shard-count"), std::string::npos) << no_count.err;
}

TEST_F(ShardCli, BadShardsFailWithOneLineAndWriteNothing) {
  const std::pair<const char*, const char*> cases[] = {
      {"--shard 3/3", "from 0 to 2"},
      {"--shard=-1/2", "expected I/N"},
      {"--shard 1/0", "at least 1"},
      {"--shard x/2", "expected I/N"},
      {"--shard 99999999999/2", "expected I/N"},
      {"--shard 1", "expected I/N"},
      {"--shard auto", "neither SLURM_ARRAY_TASK_ID"},
      {"--shard auto --shard-count 0", "--shard-count"},
      {"--shard auto --shard-count 99999999999", "--shard-count"},
      {"--shard-count 3", "goes with --shard auto"},
      {"--shard 1/3 --shard-count 3", "goes with --shard auto"},
  };
  for (const auto& [args, expected] : cases) {
    const auto r = render(std::string(args) + " --frames 10:30 -o 'out/f_%05d.png'");
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("kinema render: --shard", 0), 0u) << args << ": " << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir_ + "/out")) << args;
  }
  // A Slurm array the shards cannot be numbered in: --array=1,2,7.
  setenv("SLURM_ARRAY_TASK_ID", "7", 1);
  setenv("SLURM_ARRAY_TASK_COUNT", "3", 1);
  setenv("SLURM_ARRAY_TASK_MIN", "1", 1);
  setenv("SLURM_ARRAY_TASK_MAX", "7", 1);
  const auto uneven = render("--shard auto --frames 10:30 -o 'out/f_%05d.png'");
  EXPECT_EQ(uneven.status, 2) << uneven.err;
  EXPECT_NE(uneven.err.find("--array=0-2"), std::string::npos) << uneven.err;
  EXPECT_FALSE(fs::exists(dir_ + "/out"));
}

}  // namespace
}  // namespace kinema
