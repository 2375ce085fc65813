// kinema render and kinema batch --jobs N: worker processes write exactly the files of one
// process (PNG byte for byte; a video decodes to the same frames); a worker that dies fails
// the run with status 1 and a message, leaves no temporary file, and --skip-existing
// resumes the run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "kinema/base/cpu.h"
#include "support/test_support.h"

namespace kinema {
namespace {
namespace fs = std::filesystem;

using test::files_with_bytes;
using test::names_of;
using test::sample_amc;
using test::sample_asf;

class JobsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    test::unset_scheduler_variables();
    dir_ = test::make_temp_dir();
  }
  void TearDown() override { fs::remove_all(dir_); }
  test::RunResult render(const std::string& arguments) {
    return test::run_kinema("render '" + sample_asf + "' '" + sample_amc + "' " + arguments, dir_);
  }
  void expect_same_files(const std::string& a, const std::string& b) {
    const auto one = files_with_bytes(dir_ + "/" + a), other = files_with_bytes(dir_ + "/" + b);
    ASSERT_FALSE(one.empty());
    EXPECT_EQ(names_of(other), names_of(one));
    for (const auto& [file, bytes] : one) {
      const auto it = other.find(file);
      if (it != other.end()) {
        EXPECT_TRUE(it->second == bytes) << file << " differs";
      }
    }
  }
  std::string dir_;
};

// The files, and the summary's counts: the parent adds up what its workers report.
TEST_F(JobsCli, RenderWorkersWriteTheSingleRunsFilesByteForByte) {
  const auto single = render("--size 64x48 --frames 10:60 -o one/f_%05d.png");
  ASSERT_EQ(single.status, 0) << single.err;
  std::smatch per_frame;
  ASSERT_TRUE(std::regex_search(single.err, per_frame, std::regex("[0-9.]+ KB/frame")))
      << single.err;
  for (const char* jobs : {"3", "auto"}) {
    const std::string out = std::string("jobs") + jobs;
    const auto r = render("--size 64x48 --frames 10:60 --jobs " + std::string(jobs) + " -o " + out +
                          "/f_%05d.png");
    ASSERT_EQ(r.status, 0) << r.err;
    const int workers = std::string(jobs) == "3" ? 3 : usable_cpu_count();
    const std::string ending =
        workers > 1 ? ", " + std::to_string(workers) + " workers (--jobs)\n" : "\n";
    EXPECT_NE(r.err.find("kinema: wrote 51 frames (64x48) to " + out + "/f_%05d.png in "),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find(per_frame.str() + ending), std::string::npos) << r.err;
    expect_same_files("one", out);
  }
}

// --shard I/N with --jobs: the workers split the shard's block, no more.
TEST_F(JobsCli, WorkersSplitTheShardTheyAreGiven) {
  ASSERT_EQ(render("--size 64x48 --frames 10:40 --shard 1/3 -q -o one/f_%05d.png").status, 0);
  const auto r = render("--size 64x48 --frames 10:40 --shard 1/3 --jobs 2 -q -o two/f_%05d.png");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  expect_same_files("one", "two");
}

TEST_F(JobsCli, ABadJobsCountIsAUsageError) {
  for (const char* jobs : {"0", "-1", "two", ""}) {
    const auto r = render("--size 64x48 --frames 1 --jobs '" + std::string(jobs) + "' -o a.png");
    EXPECT_EQ(r.status, 2) << jobs;
    EXPECT_NE(r.err.find("--jobs"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ + "/a.png"));
  }
}

// Bad input found by the workers: one message (not one per worker) and status 2.
TEST_F(JobsCli, BadInputInTheWorkersIsReportedOnce) {
  const auto r = render("--size 64x48 --frames 1:99999 --jobs 2 -q -o f_%05d.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--frames"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("--frames"), r.err.rfind("--frames")) << r.err;
}

// A manifest of PNG sequences and a video, in turn over the workers.
TEST_F(JobsCli, BatchWorkersWriteTheSingleRunsFiles) {
  std::string manifest = "skeleton,motion,output,frames,size\n";
  for (int k = 0; k < 5; ++k) {
    manifest += sample_asf + "," + sample_amc + ",OUT/j" + std::to_string(k) + "/f_%05d.png," +
                std::to_string(1 + 20 * k) + ":" + std::to_string(8 + 20 * k) + ",48x32\n";
  }
  manifest += sample_asf + "," + sample_amc + ",OUT/v/walk.mp4,1:60,64x48\n";
  std::string text;
  for (const char* out : {"one", "two"}) {
    std::string m = manifest;
    for (std::size_t at; (at = m.find("OUT")) != std::string::npos;) m.replace(at, 3, out);
    test::write_text(dir_ + "/" + out + ".csv", m);
  }
  const auto single = test::run_kinema("batch one.csv", dir_);
  ASSERT_EQ(single.status, 0) << single.err;
  const auto r = test::run_kinema("batch --jobs 2 two.csv", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  // The parent's totals are one process's, gathered from the workers.
  const std::regex totals("kinema: batch: 6 of 6 jobs done, ([0-9]+) frames in ");
  std::smatch one_total, two_total;
  ASSERT_TRUE(std::regex_search(single.err, one_total, totals)) << single.err;
  ASSERT_TRUE(std::regex_search(r.err, two_total, totals)) << r.err;
  EXPECT_EQ(two_total[1], one_total[1]);
  EXPECT_TRUE(r.err.ends_with(", 2 workers (--jobs)\n")) << r.err;
  // Each job's line, as one process prints it, from the worker that ran it.
  for (int line = 2; line <= 7; ++line) {
    const std::string one_line = "kinema: one.csv:" + std::to_string(line) + ": wrote ";
    const std::string two_line = "kinema: two.csv:" + std::to_string(line) + ": wrote ";
    EXPECT_NE(single.err.find(one_line), std::string::npos) << single.err;
    EXPECT_NE(r.err.find(two_line), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find(two_line), r.err.rfind(two_line)) << r.err;
  }
  const auto one = files_with_bytes(dir_ + "/one"), two = files_with_bytes(dir_ + "/two");
  ASSERT_EQ(names_of(one), names_of(two));
  for (const auto& [file, bytes] : one) {
    if (file.ends_with(".png")) {
      EXPECT_TRUE(two.at(file) == bytes) << file << " differs";
    }
  }
  // The video's frames, decoded (ffmpeg, as tests/video does).
  const auto frames = [&](const std::string& video) {
    const std::string out = dir_ + "/" + video + ".md5";
    const std::string command =
        "ffmpeg -v error -i '" + dir_ + "/" + video + "' -f framemd5 '" + out + "' 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
    std::string lines, line;
    for (std::ifstream in(out); std::getline(in, line);)
      if (!line.starts_with("#")) lines += line.substr(line.rfind(',') + 1) + "\n";
    return lines;
  };
  const std::string decoded = frames("one/v/walk.mp4");
  EXPECT_GT(std::count(decoded.begin(), decoded.end(), '\n'), 10);
  EXPECT_EQ(frames("two/v/walk.mp4"), decoded);
}

// A job that fails in one worker is reported as one process reports it; the other jobs
// and workers go on, and the run's status is 1.
TEST_F(JobsCli, ABatchJobThatFailsInAWorkerStopsNoOther) {
  const std::string row = sample_asf + "," + sample_amc + ",";
  test::write_text(dir_ + "/jobs.csv",
                   "skeleton,motion,output,frames,size\n" + row + "out/a/f_%05d.png,3:5,32x24\n" +
                       sample_asf + ",missing.amc,out/b/f_%05d.png,,32x24\n" + row +
                       "out/c/f_%05d.png,7:8,32x24\n" + row + "out/d/f_%05d.png,9:9,32x24\n");
  const auto r = test::run_kinema("batch -q --jobs 2 jobs.csv", dir_);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("kinema: jobs.csv:3: job failed: missing.amc: cannot open file"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("stopped the other workers"), std::string::npos) << r.err;
  EXPECT_EQ(names_of(files_with_bytes(dir_ + "/out")).size(), 3u + 2u + 1u);
}

// --- A worker that dies ----------------------------------------------------------------

// The processes whose parent is `parent` (from /proc/PID/stat).
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> children;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator("/proc", error)) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string text;
    std::getline(stat, text);
    const std::size_t close = text.rfind(')');
    if (close == std::string::npos) continue;
    char state = 0;
    int ppid = 0;
    if (std::sscanf(text.c_str() + close + 1, " %c %d", &state, &ppid) == 2 && ppid == parent)
      children.push_back(pid_t(std::stoi(name)));
  }
  return children;
}

TEST_F(JobsCli, AWorkerKilledFailsTheRunLeavingNoTemporaryFileAndSkipExistingResumes) {
  const std::string out = dir_ + "/two", err = dir_ + "/err";
  fs::create_directories(out);
  const std::vector<std::string> arguments = {
      "render", sample_asf, sample_amc, "--size", "160x120",
      "-q",     "--jobs",   "2",        "-o",     out + "/f_%05d.png"};
  const pid_t pid = test::start_kinema(arguments, err);
  ASSERT_GT(pid, 0);
  std::vector<pid_t> workers;
  for (int waited_ms = 0; waited_ms < 60000 && workers.size() < 2; waited_ms += 2) {
    workers = children_of(pid);
    ::usleep(2000);
  }
  ASSERT_EQ(workers.size(), 2u);
  // Once the run is under way: some files written, more to come.
  for (int waited_ms = 0; waited_ms < 60000 && test::directory_entries(out).size() < 10;
       waited_ms += 2)
    ::usleep(2000);
  ::kill(workers[0], SIGKILL);
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 1);
  const std::string message = test::read_text(err);
  EXPECT_NE(message.find("was killed by signal 9"), std::string::npos) << message;
  EXPECT_NE(message.find("--skip-existing resumes"), std::string::npos) << message;
  const std::vector<std::string> left = test::directory_entries(out);
  EXPECT_LT(left.size(), 396u) << "it finished before the kill";
  for (const std::string& name : left) EXPECT_EQ(name.rfind("f_", 0), 0u) << name << " left behind";

  const auto resumed = render("--size 160x120 -q --jobs 2 --skip-existing -o two/f_%05d.png");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  ASSERT_EQ(render("--size 160x120 -q -o one/f_%05d.png").status, 0);
  expect_same_files("one", "two");
}

}  // namespace
}  // namespace kinema
