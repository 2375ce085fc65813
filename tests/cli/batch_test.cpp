// kinema batch: a manifest's jobs write exactly the files of separate `kinema render` runs;
// per-job options, relative paths and quoting; bad manifests fail before anything is
// written; a failing job does not stop the others; shards over jobs; --skip-existing.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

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

using Files = std::map<std::string, std::string>;  // relative name -> bytes

using test::files_with_bytes;
using test::names_of;

// Both hold the same files with the same bytes (names listed on failure, not bytes).
void expect_same_files(const Files& actual, const Files& expected, const std::string& what) {
  ASSERT_FALSE(expected.empty()) << what;
  EXPECT_EQ(names_of(actual), names_of(expected)) << what;
  for (const auto& [name, bytes] : expected) {
    const auto it = actual.find(name);
    if (it != actual.end()) {
      EXPECT_TRUE(it->second == bytes) << what << ": " << name << " differs";
    }
  }
}

class BatchCli : public ::testing::Test {
 protected:
  void SetUp() override {
    test::unset_scheduler_variables();
    dir_ = test::make_temp_dir();
  }
  void TearDown() override {
    test::unset_scheduler_variables();
    fs::remove_all(dir_);
  }
  // Writes `text` as dir_/NAME and runs `kinema batch` on it from dir_.
  test::RunResult batch(const std::string& name, const std::string& text,
                        const std::string& options = "") {
    fs::create_directories(fs::path(dir_ + "/" + name).parent_path());
    test::write_text(dir_ + "/" + name, text);
    return test::run_kinema("batch '" + name + "' " + options, dir_);
  }
  test::RunResult render(const std::string& arguments) {
    return test::run_kinema("render -q '" + sample_asf + "' '" + sample_amc + "' " + arguments,
                            dir_);
  }
  std::string dir_;
};

// The three jobs of the tests below, as manifest lines and as render options; OUT is the
// directory all three write into.
struct Job {
  std::string cells;    // after skeleton,motion: output,size,frames,camera,speed,label
  std::string options;  // the same for kinema render
};
const std::string header = "skeleton,motion,output,size,frames,camera,speed,label\n";
std::vector<Job> three_jobs(const std::string& out) {
  return {
      {out + "/a/f_%05d.png,64x48,10:14,,,",
       "--size 64x48 --frames 10:14 -o '" + out + "/a/f_%05d.png'"},
      {out + "/b/f_%05d.png,48x48,20:22,fixed,,true",
       "--size 48x48 --frames 20:22 --camera fixed --label -o '" + out + "/b/f_%05d.png'"},
      {out + "/c/g_%03d.png,40x30,1:4,,2,",
       "--size 40x30 --frames 1:4 --speed 2 -o '" + out + "/c/g_%03d.png'"},
  };
}
std::string manifest_of(const std::vector<Job>& jobs) {
  std::string text = header;
  for (const Job& job : jobs) text += sample_asf + "," + sample_amc + "," + job.cells + "\n";
  return text;
}

TEST_F(BatchCli, ThreeJobsWriteExactlyTheFilesOfThreeRenders) {
  const auto jobs = three_jobs("batch");
  const auto r = batch("jobs.csv", manifest_of(jobs));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("jobs.csv:2: wrote 5 frames (64x48)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("jobs.csv:4: wrote 4 frames (40x30)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("batch: 3 of 3 jobs done, 12 frames"), std::string::npos) << r.err;
  for (const Job& job : three_jobs("single")) ASSERT_EQ(render(job.options).status, 0);
  const Files single = files_with_bytes(dir_ + "/single");
  EXPECT_EQ(single.size(), 12u);
  expect_same_files(files_with_bytes(dir_ + "/batch"), single, "batch against render");
}

TEST_F(BatchCli, ManifestCellsOverrideTheCommandLine) {
  // The command line sets every job's size and label; the second line sets its own.
  const std::string manifest = "skeleton,motion,output,size,label,frames\n" + sample_asf + "," +
                               sample_amc + ",b/one/f_%05d.png,,,5:6\n" + sample_asf + "," +
                               sample_amc + ",b/two/f_%05d.png,40x30,no,5:6\n";
  const auto r = batch("jobs.csv", manifest, "--size 32x24 --label --camera fixed");
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_EQ(render("--frames 5:6 --size 32x24 --label --camera fixed -o 'r/one/f_%05d.png'").status,
            0);
  ASSERT_EQ(render("--frames 5:6 --size 40x30 --camera fixed -o 'r/two/f_%05d.png'").status, 0);
  expect_same_files(files_with_bytes(dir_ + "/b"), files_with_bytes(dir_ + "/r"), "overrides");
  // And the override really changes the picture: the two jobs differ.
  EXPECT_NE(test::read_text(dir_ + "/b/one/f_00005.png"),
            test::read_text(dir_ + "/b/two/f_00005.png"));
}

TEST_F(BatchCli, PathsAreRelativeToTheManifestsDirectory) {
  fs::create_directories(dir_ + "/project/clips");
  fs::copy_file(sample_asf, dir_ + "/project/clips/walk.asf");
  fs::copy_file(sample_amc, dir_ + "/project/clips/walk.amc");
  const auto r = batch("project/jobs.csv",
                       "skeleton,motion,output,frames,size\n"
                       "clips/walk.asf,clips/walk.amc,out/f_%05d.png,3:4,32x24\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(names_of(files_with_bytes(dir_ + "/project/out")),
            (std::set<std::string>{"f_00003.png", "f_00004.png"}));
  EXPECT_FALSE(fs::exists(dir_ + "/out")) << "not relative to the working directory";
}

TEST_F(BatchCli, QuotedCellsCommentsBlankLinesAndCrLf) {
  // Commas and quotes in paths, a quoted option value, a comment and a blank line.
  const std::string odd = "clips, \"odd\"";
  fs::create_directories(dir_ + "/" + odd);
  fs::copy_file(sample_asf, dir_ + "/" + odd + "/walk.asf");
  fs::copy_file(sample_amc, dir_ + "/" + odd + "/walk.amc");
  const auto r = batch("jobs.csv",
                       "# jobs for the test\r\n"
                       "skeleton,motion,output,frames,size\r\n"
                       "\r\n"
                       "\"clips, \"\"odd\"\"/walk.asf\",\"clips, \"\"odd\"\"/walk.amc\","
                       "\"out, \"\"q\"\"/f_%05d.png\",\"3:4\",32x24\r\n"
                       "# done\r\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(names_of(files_with_bytes(dir_ + "/out, \"q\"")),
            (std::set<std::string>{"f_00003.png", "f_00004.png"}));
}

TEST_F(BatchCli, BadManifestsExitTwoWithPathAndLineAndWriteNothing) {
  const std::string good = sample_asf + "," + sample_amc + ",out/a/f_%05d.png,32x24\n";
  const std::string head = "skeleton,motion,output,size\n";
  struct Case {
    std::string text, message;  // the message after "kinema: "
  };
  const std::vector<Case> cases = {
      {"skeleton,motion,output,sise\n" + good, "jobs.csv:1: unknown column 'sise'"},
      {"skeleton,motion,threads\n", "jobs.csv:1: unknown column 'threads'"},
      {"skeleton,motion,size\n", "jobs.csv:1: the header has no 'output' column"},
      {"skeleton,motion,output,size,size\n", "jobs.csv:1: column 'size' appears twice"},
      {head + good + sample_asf + ",," + "out/b/f_%05d.png,\n",
       "jobs.csv:3: the motion cell is empty, but '" + sample_asf + "' is an ASF skeleton"},
      {head + good + sample_asf + "," + sample_amc + ",out/b/f_%05d.png,32x24\n" + sample_asf +
           "," + sample_amc + ",out/c/f_%05d.png,abc\n",
       "jobs.csv:4: --size: expected WIDTHxHEIGHT (e.g. 640x480), got 'abc'"},
      {"skeleton,motion,output,camera\n" + sample_asf + "," + sample_amc + ",o/f_%05d.png,fixd\n",
       "jobs.csv:2: --camera: expected follow or fixed, got 'fixd'"},
      {"skeleton,motion,output,speed\n" + sample_asf + "," + sample_amc + ",o/f_%05d.png,0\n",
       "jobs.csv:2: --speed: expected a number from 0.001 to 1000, got '0'"},
      {"skeleton,motion,output,frames\n" + sample_asf + "," + sample_amc + ",o/f_%05d.png,1:x\n",
       "jobs.csv:2: --frames: '1:x': expected a frame N, a range A-B or A:B[:STEP]"},
      {"skeleton,motion,output,speed,fps\n" + sample_asf + "," + sample_amc +
           ",o/f_%05d.png,2,30\n",
       "jobs.csv:2: "},
      {"skeleton,motion,output,label\n" + sample_asf + "," + sample_amc + ",o/f_%05d.png,maybe\n",
       "jobs.csv:2: "},
      {"skeleton,motion,output\n" + sample_asf + "," + sample_amc + ",o/f_%05d.bmpx\n",
       "jobs.csv:2: o/f_00001.bmpx: unknown image format"},
      {head + good + sample_asf + "," + sample_amc + ",out/b.png\n",
       "jobs.csv:3: 3 cells, but the header has 4 columns"},
      {head + good + "\"" + sample_asf + "\"x," + sample_amc + ",o/f.png,\n",
       "jobs.csv:3: a quote inside an unquoted cell"},
      {head + good + "\"" + sample_asf + "," + sample_amc + ",o/f.png,\n",
       "jobs.csv:3: a quoted cell that starts on this line is never closed"},
      {"# nothing but a comment\n", "jobs.csv: no header row"},
  };
  for (const Case& c : cases) {
    const auto r = batch("jobs.csv", c.text);
    EXPECT_EQ(r.status, 2) << c.text << r.err;
    EXPECT_EQ(r.err.rfind("kinema: " + c.message, 0), 0u) << c.text << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir_ + "/out")) << c.text;
    EXPECT_FALSE(fs::exists(dir_ + "/o")) << c.text;
  }
  const auto missing = test::run_kinema("batch no/such.csv", dir_);
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.err, "kinema: no/such.csv: cannot open file: No such file or directory\n");
  const auto directory = test::run_kinema("batch .", dir_);
  EXPECT_EQ(directory.status, 2) << directory.err;
}

// Excel's "CSV UTF-8" starts the file with a byte order mark, which is not part of the
// first column's name.
TEST_F(BatchCli, AByteOrderMarkBeforeTheHeaderIsSkipped) {
  const auto r = batch("jobs.csv",
                       "\xEF\xBB\xBFskeleton,motion,output,size,frames\n" + sample_asf + "," +
                           sample_amc + ",out/f_%05d.png,32x24,1:2\n",
                       "-q");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(names_of(files_with_bytes(dir_ + "/out")),
            (std::set<std::string>{"f_00001.png", "f_00002.png"}));
}

// A NUL byte would cut the path at the system call: "victim\0.png" passes the .png check
// and names "victim". Any cell holding one is refused at the check, before any job runs.
TEST_F(BatchCli, ANulByteInACellIsRefused) {
  test::write_text(dir_ + "/victim", "precious");
  const std::string row = sample_asf + "," + sample_amc + ",";
  for (const std::string& line :
       {row + "victim" + '\0' + ".png,1,32x24", row + "out/f_%05d.png,1,32" + '\0' + "x24",
        sample_asf + '\0' + "x," + sample_amc + ",out/f_%05d.png,1,32x24"}) {
    const auto r = batch("jobs.csv", "skeleton,motion,output,frames,size\n" + row +
                                         "out/g_%05d.png,1,32x24\n" + line + "\n");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.err.rfind("kinema: jobs.csv:3: a cell holds a NUL byte ('", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(test::read_text(dir_ + "/victim"), "precious");
    EXPECT_FALSE(fs::exists(dir_ + "/out"));
  }
}

// What a line can only get wrong with another line, or with its motion, is found at the
// check too, with the line numbers: two lines writing the same files, one file name for
// many frames.
TEST_F(BatchCli, SameOutputsAndOneNameForManyFramesAreRefusedAtTheCheck) {
  const std::string head = "skeleton,motion,output,frames,size\n";
  const std::string row = sample_asf + "," + sample_amc + ",";
  const std::string good = row + "out/a/f_%05d.png,1:2,32x24\n";
  struct Case {
    std::string text, message;
  };
  const std::vector<Case> cases = {
      {head + good + row + "out/b/f_%05d.png,3,32x24\n" + row + "out/a/f_%05d.png,5:6,32x24\n",
       "jobs.csv:4: output 'out/a/f_%05d.png' is also line 2's: the two jobs would write the same "
       "files\n"},
      {head + good + row + "out/./a/../a/f_%05d.png,5:6,32x24\n",
       "jobs.csv:3: output 'out/./a/../a/f_%05d.png' is also line 2's"},
      {head + good + row + "out/still.png,1,32x24\n" + row + "out/still.png,9,32x24\n",
       "jobs.csv:4: output 'out/still.png' is also line 3's"},
      {head + good + row + "out/still.png,1:3,32x24\n",
       "jobs.csv:3: output pattern 'out/still.png' has no %d field for 3 frames"},
      {head + good + row + "out/still.png,1-2,32x24\n",
       "jobs.csv:3: output pattern 'out/still.png' has no %d field for 2 frames"},
      // Every frame of the motion: the check reads it to count them.
      {head + good + row + "out/still.png,,32x24\n",
       "jobs.csv:3: output pattern 'out/still.png' has no %d field for 396 frames"},
  };
  for (const Case& c : cases) {
    const auto r = batch("jobs.csv", c.text);
    EXPECT_EQ(r.status, 2) << c.text << r.err;
    EXPECT_EQ(r.err.rfind("kinema: " + c.message, 0), 0u) << c.text << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir_ + "/out")) << c.text;
  }
  // One frame to one name is a still, and a clip that cannot be read is the run's to report.
  const auto still = batch("jobs.csv",
                           head + good + row + "out/still.png,7,32x24\n" + sample_asf +
                               ",missing.amc,out/other.png,,32x24\n",
                           "-q");
  EXPECT_EQ(still.status, 1) << still.err;
  EXPECT_NE(still.err.find("jobs.csv:4: job failed: missing.amc: cannot open file"),
            std::string::npos)
      << still.err;
  EXPECT_TRUE(fs::exists(dir_ + "/out/still.png"));
}

// "--shard ''" is not "no shard" (a variable that a script forgot to set).
TEST_F(BatchCli, AnEmptyShardIsRefused) {
  const std::string manifest = "skeleton,motion,output,frames,size\n" + sample_asf + "," +
                               sample_amc + ",out/f_%05d.png,1,32x24\n";
  for (const char* option : {"--shard ''", "--shard=", "--shard auto --shard-count ''"}) {
    const auto r = batch("jobs.csv", manifest, option);
    EXPECT_EQ(r.status, 2) << option << r.err;
    EXPECT_EQ(r.err.rfind("kinema batch: --shard", 0), 0u) << option << r.err;
    EXPECT_FALSE(fs::exists(dir_ + "/out")) << option;
  }
  const auto render_run = render("--shard '' --frames 1 -o 'out/f_%05d.png'");
  EXPECT_EQ(render_run.status, 2) << render_run.err;
  EXPECT_FALSE(fs::exists(dir_ + "/out"));
}

TEST_F(BatchCli, AFailingJobIsReportedAndTheOthersComplete) {
  test::write_text(dir_ + "/bad.amc",
                   ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0 0\nnosuchbone 1\n");
  fs::create_directories(dir_ + "/blocked");
  test::write_text(dir_ + "/blocked/c", "a file where a directory should be");
  const std::string row = sample_asf + "," + sample_amc + ",";
  const auto r = batch("jobs.csv",
                       "skeleton,motion,output,frames,size\n" +    //
                           row + "out/a/f_%05d.png,3:5,32x24\n" +  // line 2
                           sample_asf + ",missing.amc,out/b/f_%05d.png,,32x24\n" + row +
                           "blocked/c/f_%05d.png,1:2,32x24\n" +  // line 4: cannot write
                           sample_asf + ",bad.amc,out/d/f_%05d.png,,32x24\n" +  // line 5
                           row + "out/e/f_%05d.png,7:8,32x24\n");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("kinema: jobs.csv:3: job failed: missing.amc: cannot open file"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("kinema: jobs.csv:4: job failed: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("kinema: jobs.csv:5: job failed: bad.amc:5: bone 'nosuchbone'"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("batch: 2 of 5 jobs done, 5 frames"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(", 3 failed"), std::string::npos) << r.err;
  ASSERT_EQ(render("--size 32x24 --frames 3:5 -o 'single/a/f_%05d.png'").status, 0);
  ASSERT_EQ(render("--size 32x24 --frames 7:8 -o 'single/e/f_%05d.png'").status, 0);
  expect_same_files(files_with_bytes(dir_ + "/out"), files_with_bytes(dir_ + "/single"),
                    "the jobs that succeeded");
}

// A BVH file holds its skeleton and its motion: a line names it in the skeleton or the
// motion cell, with the other empty. Two legs and a spine, in the layout of a Mixamo
// export (namespaced names, Z X Y rotations), `frames` frames of a stride.
std::string legs_bvh(int frames) {
  std::string text =
      "HIERARCHY\nROOT mixamorig:Hips\n{\n\tOFFSET 0 0 0\n"
      "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "\tJOINT mixamorig:LeftUpLeg\n\t{\n\t\tOFFSET 9 -5 0\n"
      "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 -80 0\n\t\t}\n\t}\n"
      "\tJOINT mixamorig:RightUpLeg\n\t{\n\t\tOFFSET -9 -5 0\n"
      "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 -80 0\n\t\t}\n\t}\n"
      "\tJOINT mixamorig:Spine\n\t{\n\t\tOFFSET 0 10 0\n"
      "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 60 0\n\t\t}\n\t}\n}\n";
  text += "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: 0.0333333\n";
  for (int f = 0; f < frames; ++f) {
    const int swing = 20 * (f % 3) - 20;
    text += std::to_string(f * 4) + " 90 0 0 0 0 0 " + std::to_string(swing) + " 0 0 " +
            std::to_string(-swing) + " 0 0 5 0\n";
  }
  return text;
}

TEST_F(BatchCli, ABvhFileInEitherCellRendersAsRenderDoes) {
  test::write_text(dir_ + "/walk.bvh", legs_bvh(6));
  // A BVH file is known by its HIERARCHY too, whatever its name.
  test::write_text(dir_ + "/walk.txt", legs_bvh(6));
  const std::string row = sample_asf + "," + sample_amc + ",";
  const auto r = batch("jobs.csv",
                       "skeleton,motion,output,frames,size\n"
                       "walk.bvh,,out/skeleton/f_%05d.png,1:3,32x24\n"
                       ",walk.bvh,out/motion/f_%05d.png,1:3,32x24\n" +
                           row + "out/amc/f_%05d.png,1:3,32x24\n" +
                           ",walk.txt,out/sniffed/f_%05d.png,1:3,32x24\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("jobs.csv:2: wrote 3 frames (32x24)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("jobs.csv:3: wrote 3 frames (32x24)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("batch: 4 of 4 jobs done, 12 frames"), std::string::npos) << r.err;
  ASSERT_EQ(test::run_kinema("render -q walk.bvh --frames 1:3 --size 32x24 -o 'r/f_%05d.png'", dir_)
                .status,
            0);
  const Files single = files_with_bytes(dir_ + "/r");
  EXPECT_EQ(single.size(), 3u);
  for (const char* cell : {"skeleton", "motion", "sniffed"})
    expect_same_files(files_with_bytes(dir_ + "/out/" + cell), single, cell);
  ASSERT_EQ(render("--frames 1:3 --size 32x24 -o 'r-amc/f_%05d.png'").status, 0);
  expect_same_files(files_with_bytes(dir_ + "/out/amc"), files_with_bytes(dir_ + "/r-amc"),
                    "the ASF/AMC line among BVH ones");
}

TEST_F(BatchCli, AManifestOfBvhFilesNeedsOneClipColumn) {
  test::write_text(dir_ + "/walk.bvh", legs_bvh(6));
  for (const char* column : {"skeleton", "motion"}) {
    const auto r = batch("jobs.csv",
                         std::string(column) + ",output,frames,size\nwalk.bvh,out/" + column +
                             "/f_%05d.png,2,32x24\n",
                         "-q");
    EXPECT_EQ(r.status, 0) << column << ": " << r.err;
    EXPECT_EQ(names_of(files_with_bytes(dir_ + "/out/" + column)),
              (std::set<std::string>{"f_00002.png"}));
  }
}

// A still of a one-frame BVH file: the check reads the clip to count its frames, and the
// job renders the clip it read.
TEST_F(BatchCli, AOneFrameBvhStillSaysOneFrame) {
  test::write_text(dir_ + "/pose.bvh", legs_bvh(1));
  const auto r = batch("jobs.csv", "skeleton,output,size\npose.bvh,out/pose.png,32x24\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("kinema: jobs.csv:2: wrote 1 frame (32x24) to out/pose.png"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("kinema: batch: 1 of 1 job done, 1 frame in "), std::string::npos) << r.err;
  ASSERT_EQ(test::run_kinema("render -q pose.bvh --size 32x24 -o r/pose.png", dir_).status, 0);
  expect_same_files(files_with_bytes(dir_ + "/out"), files_with_bytes(dir_ + "/r"), "the still");
}

TEST_F(BatchCli, BadBvhLinesNameTheManifestAndLine) {
  test::write_text(dir_ + "/walk.bvh", legs_bvh(6));
  const std::string head = "skeleton,motion,output,size\n";
  const std::string good = "walk.bvh,,out/a/f_%05d.png,32x24\n";
  struct Case {
    std::string text, message;
  };
  const std::vector<Case> cases = {
      {head + good + ",,out/b/f_%05d.png,32x24\n",
       "jobs.csv:3: no clip: the skeleton and motion cells are empty"},
      {head + good + "walk.bvh," + sample_amc + ",out/b/f_%05d.png,32x24\n",
       "jobs.csv:3: a BVH file holds its own motion: give 'walk.bvh' alone, with the other "
       "cell empty\n"},
      {head + good + sample_asf + ",walk.bvh,out/b/f_%05d.png,32x24\n",
       "jobs.csv:3: a BVH file holds its own motion"},
      {head + good + "," + sample_amc + ",out/b/f_%05d.png,32x24\n",
       "jobs.csv:3: the skeleton cell is empty, but '" + sample_amc +
           "' is an AMC motion: only a BVH file or joint positions stand alone (an ASF skeleton "
           "goes "
           "with its AMC "
           "motion)\n"},
      {head + good + sample_asf + ",,out/b/f_%05d.png,32x24\n",
       "jobs.csv:3: the motion cell is empty, but '" + sample_asf + "' is an ASF skeleton"},
      {"output,size\n" + good, "jobs.csv:1: the header has neither a 'skeleton' nor a 'motion'"},
      {head + "walk.bvh,,,32x24\n", "jobs.csv:2: the 'output' cell is empty"},
  };
  for (const Case& c : cases) {
    const auto r = batch("jobs.csv", c.text);
    EXPECT_EQ(r.status, 2) << c.text << r.err;
    EXPECT_EQ(r.err.rfind("kinema: " + c.message, 0), 0u) << c.text << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir_ + "/out")) << c.text;
  }
  // A file that cannot be read is the run's to report, as on an ASF/AMC line.
  const auto missing = batch("jobs.csv", head + good + ",gone.bvh,out/b/f_%05d.png,32x24\n" +
                                             ",gone,out/c/f_%05d.png,32x24\n");
  EXPECT_EQ(missing.status, 1) << missing.err;
  EXPECT_NE(missing.err.find("kinema: jobs.csv:3: job failed: gone.bvh: cannot open"),
            std::string::npos)
      << missing.err;
  EXPECT_NE(missing.err.find("kinema: jobs.csv:4: job failed: gone: cannot open"),
            std::string::npos)
      << missing.err;
}

TEST_F(BatchCli, ShardsSplitTheJobsAndTogetherEqualOneRun) {
  std::string manifest = "skeleton,motion,output,frames,size\n";
  for (int k = 0; k < 5; ++k) {
    manifest += sample_asf + "," + sample_amc + ",OUT/j" + std::to_string(k) + "/f_%05d.png," +
                std::to_string(10 + k) + ":" + std::to_string(11 + k) + ",32x24\n";
  }
  auto with_out = [&](const std::string& out) {
    std::string text = manifest;
    for (std::size_t at; (at = text.find("OUT/")) != std::string::npos;) text.replace(at, 3, out);
    return text;
  };
  ASSERT_EQ(batch("one.csv", with_out("one"), "-q").status, 0);
  const Files single = files_with_bytes(dir_ + "/one");
  ASSERT_EQ(single.size(), 10u);
  for (int count : {2, 7}) {  // 7: more shards than jobs, two of them empty
    const std::string out = "sharded" + std::to_string(count);
    for (int index = 0; index < count; ++index) {
      const std::string shard = std::to_string(index) + "/" + std::to_string(count);
      const auto r = batch("s.csv", with_out(out), "--shard " + shard);
      ASSERT_EQ(r.status, 0) << shard << ": " << r.err;
      EXPECT_NE(r.err.find(", shard " + shard), std::string::npos) << r.err;
    }
    expect_same_files(files_with_bytes(dir_ + "/" + out), single, out);
  }
  // Job k goes to shard k mod N: shard 1 of 2 runs the second and the fourth.
  ASSERT_EQ(batch("s.csv", with_out("alone"), "--shard 1/2").status, 0);
  EXPECT_EQ(names_of(files_with_bytes(dir_ + "/alone")),
            (std::set<std::string>{"j1/f_00011.png", "j1/f_00012.png", "j3/f_00013.png",
                                   "j3/f_00014.png"}));
  // --shard auto reads a Slurm array's task.
  setenv("SLURM_ARRAY_TASK_ID", "0", 1);
  setenv("SLURM_ARRAY_TASK_COUNT", "4", 1);
  const auto automatic = batch("s.csv", with_out("auto"), "--shard auto");
  ASSERT_EQ(automatic.status, 0) << automatic.err;
  EXPECT_EQ(names_of(files_with_bytes(dir_ + "/auto")),
            (std::set<std::string>{"j0/f_00010.png", "j0/f_00011.png", "j4/f_00014.png",
                                   "j4/f_00015.png"}));
  unsetenv("SLURM_ARRAY_TASK_ID");
  const auto unset = batch("s.csv", with_out("none"), "--shard auto");
  EXPECT_EQ(unset.status, 2) << unset.err;
}

TEST_F(BatchCli, SkipExistingResumesFrameByFrame) {
  const auto jobs = three_jobs("out");
  ASSERT_EQ(batch("jobs.csv", manifest_of(jobs), "-q").status, 0);
  const Files first = files_with_bytes(dir_ + "/out");
  ASSERT_EQ(first.size(), 12u);
  // As a pre-empted run leaves it: some frames of two jobs missing. The files that remain
  // are marked, to show they are not written again.
  fs::remove(dir_ + "/out/a/f_00012.png");
  fs::remove(dir_ + "/out/c/g_003.png");
  fs::remove(dir_ + "/out/c/g_004.png");
  const auto old = fs::file_time_type::clock::now() - std::chrono::hours(24);
  for (const auto& [name, bytes] : first)
    if (fs::exists(dir_ + "/out/" + name)) fs::last_write_time(dir_ + "/out/" + name, old);
  const auto r = batch("jobs.csv", manifest_of(jobs), "--skip-existing");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("3 frames in"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("skipped 9 frames that existed"), std::string::npos) << r.err;
  expect_same_files(files_with_bytes(dir_ + "/out"), first, "resumed");
  for (const auto& [name, bytes] : first) {
    const bool rewritten =
        name == "a/f_00012.png" || name == "c/g_003.png" || name == "c/g_004.png";
    EXPECT_EQ(fs::last_write_time(dir_ + "/out/" + name) == old, !rewritten) << name;
  }
  const auto again = batch("jobs.csv", manifest_of(jobs), "--skip-existing");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find(" 0 frames in"), std::string::npos) << again.err;
}

// --skip-existing leaves out only frames whose file looks whole: a 0-byte file, one cut
// short (a full disk, a copy) or garbage under the name is rendered again.
TEST_F(BatchCli, SkipExistingRendersAgainWhatIsNotAWholePng) {
  ASSERT_EQ(render("--size 32x24 --frames 1:5 -o 'out/f_%05d.png'").status, 0);
  const Files first = files_with_bytes(dir_ + "/out");
  ASSERT_EQ(first.size(), 5u);
  test::write_text(dir_ + "/out/f_00001.png", "");
  test::write_text(dir_ + "/out/f_00002.png", first.at("f_00002.png").substr(0, 100));
  test::write_text(dir_ + "/out/f_00003.png", "garbage, not a PNG");
  const std::string bytes = first.at("f_00004.png");
  test::write_text(dir_ + "/out/f_00004.png", bytes.substr(0, bytes.size() - 1));  // no IEND CRC
  const auto r =
      test::run_kinema("render '" + sample_asf + "' '" + sample_amc +
                           "' --size 32x24 --frames 1:5 --skip-existing -o 'out/f_%05d.png'",
                       dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("wrote 4 frames"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("skipped 1 that existed"), std::string::npos) << r.err;
  expect_same_files(files_with_bytes(dir_ + "/out"), first, "rendered again");
}

// A name of 235 to 255 bytes is one the file system takes: the temporary name beside it,
// 21 bytes longer, must not make it fail with "File name too long".
TEST_F(BatchCli, OutputNamesUpTo255BytesAreWritten) {
  for (const std::size_t length : {235, 255}) {
    const std::string name = std::string(length - 4, 'n') + ".png";
    const auto r = render("--size 32x24 --frames 1 -o 'long/" + name + "'");
    EXPECT_EQ(r.status, 0) << length << r.err;
    EXPECT_EQ(names_of(files_with_bytes(dir_ + "/long")), std::set<std::string>{name}) << length;
    fs::remove_all(dir_ + "/long");
  }
}

// An output ending in .mp4, .mkv, .webm or .gif makes one video, as kinema render does, with
// the video options as columns; --skip-existing leaves out a video whose file exists.
TEST_F(BatchCli, VideoOutputsWriteTheVideosOfRender) {
  const std::string manifest = "skeleton,motion,output,size,frames,fps-out,crf\n" + sample_asf +
                               "," + sample_amc + ",b/walk.mp4,64x48,1:80,,30\n" + sample_asf +
                               "," + sample_amc + ",b/walk.gif,48x36,1:80,20,\n" + sample_asf +
                               "," + sample_amc + ",b/f_%05d.png,32x24,5:6,,\n";
  const auto r = batch("jobs.csv", manifest);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("jobs.csv:2: wrote 20 frames (64x48) to b/walk.mp4"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("jobs.csv:3: wrote 14 frames (48x36) to b/walk.gif"), std::string::npos)
      << r.err;
  ASSERT_EQ(render("--size 64x48 --frames 1:80 --crf 30 -o r/walk.mp4").status, 0);
  ASSERT_EQ(render("--size 48x36 --frames 1:80 --fps-out 20 -o r/walk.gif").status, 0);
  ASSERT_EQ(render("--size 32x24 --frames 5:6 -o 'r/f_%05d.png'").status, 0);
  const Files single = files_with_bytes(dir_ + "/r");
  ASSERT_EQ(single.size(), 4u);
  expect_same_files(files_with_bytes(dir_ + "/b"), single, "batch against render");

  const auto old = fs::file_time_type::clock::now() - std::chrono::hours(24);
  fs::last_write_time(dir_ + "/b/walk.mp4", old);
  fs::remove(dir_ + "/b/walk.gif");
  const auto again = batch("jobs.csv", manifest, "--skip-existing");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find("jobs.csv:2: wrote 0 frames"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("jobs.csv:3: wrote 14 frames"), std::string::npos) << again.err;
  EXPECT_EQ(fs::last_write_time(dir_ + "/b/walk.mp4"), old);
  expect_same_files(files_with_bytes(dir_ + "/b"), single, "resumed");

  // What a video cannot hold fails the manifest at its line, before any job runs.
  fs::remove_all(dir_ + "/b");
  const auto odd = batch("odd.csv", "skeleton,motion,output,size\n" + sample_asf + "," +
                                        sample_amc + ",b/a.gif,40x30\n" + sample_asf + "," +
                                        sample_amc + ",b/odd.mp4,41x30\n");
  EXPECT_EQ(odd.status, 2);
  EXPECT_NE(odd.err.find("odd.csv:3: "), std::string::npos) << odd.err;
  EXPECT_NE(odd.err.find("needs an even width and height"), std::string::npos) << odd.err;
  EXPECT_FALSE(fs::exists(dir_ + "/b"));
}

// --look-at is a column as every render option is (issue 23, item 9); a joint the skeleton
// does not have fails its job, as a bad file does (exit 1: the other jobs still run),
// naming the nearest.
TEST_F(BatchCli, LookAtIsAColumn) {
  const std::string row = sample_asf + "," + sample_amc + ",";
  const auto r = batch("look.csv", "skeleton,motion,output,size,frames,look-at,distance\n" + row +
                                       "a/f_%05d.png,64x48,5,head,10\n");
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_EQ(render("--size 64x48 --frames 5 --look-at head --distance 10 -o 'r/f_%05d.png'").status,
            0);
  expect_same_files(files_with_bytes(dir_ + "/a"), files_with_bytes(dir_ + "/r"), "look-at");
  const auto bad = batch("bad.csv", "skeleton,motion,output,size,frames,look-at\n" + row +
                                        "b/f_%05d.png,64x48,5,haed\n");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("bad.csv:2: job failed: --look-at: no joint named 'haed'; the nearest "
                         "names: head"),
            std::string::npos)
      << bad.err;
}

TEST_F(BatchCli, AnInterruptStopsTheWholeBatchCleanly) {
  const std::string row = sample_asf + "," + sample_amc + ",";
  test::write_text(dir_ + "/jobs.csv", "skeleton,motion,output,frames\n" + row +
                                           "out/a/f_%05d.png,1:10\n" + row + "out/b/f_%05d.png,\n" +
                                           row + "out/c/f_%05d.png,\n");
  const std::string err = dir_ + "/err";
  const std::string binary = KINEMA_BINARY;
  // Started directly, not through a shell, which would make a background job ignore SIGINT.
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(dir_.c_str()) != 0) ::_exit(126);
    std::freopen(err.c_str(), "w", stderr);
    ::unsetenv("DISPLAY");
    ::execl(binary.c_str(), binary.c_str(), "batch", "jobs.csv", "--size", "160x120", "-q",
            nullptr);
    ::_exit(127);
  }
  ASSERT_GT(pid, 0);
  // Once the second job has written its first frame (all 396 of the sample take seconds).
  for (int waited_ms = 0; waited_ms < 60000 && !fs::exists(dir_ + "/out/b/f_00001.png");
       waited_ms += 5)
    ::usleep(5000);
  ::usleep(50000);
  ::kill(pid, SIGTERM);
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 128 + SIGTERM);
  int frames = 0, others = 0;
  for (const auto& [name, bytes] : files_with_bytes(dir_ + "/out"))
    (name.ends_with(".png") && name.find("/.") == std::string::npos ? frames : others)++;
  EXPECT_EQ(others, 0) << "no temporary file left";
  EXPECT_GT(frames, 10);
  EXPECT_LT(frames, 10 + 396) << "stopped during the second job";
  EXPECT_EQ(test::read_text(err),
            "kinema: interrupted after 1 of 3 jobs and " + std::to_string(frames) + " frames\n");
  EXPECT_FALSE(fs::exists(dir_ + "/out/c")) << "the third job never started";
}

TEST_F(BatchCli, RealClipsMatchRender) {
  KINEMA_REQUIRE_SHARED();
  const std::string walk_asf = test::shared_path("mocap/cmu/07-walk.asf");
  const std::string walk_amc = test::shared_path("mocap/cmu/07_05-walk.amc");
  const std::string run_asf = test::shared_path("mocap/cmu/09-run.asf");
  const std::string run_amc = test::shared_path("mocap/cmu/09_06-run.amc");
  const auto r = batch("jobs.csv", "skeleton,motion,output,frames,size,fps\n" + walk_asf + "," +
                                       walk_amc + ",b/walk/f_%05d.png,100:102,80x60,\n" + run_asf +
                                       "," + run_amc + ",b/run/f_%05d.png,1:3,80x60,30\n");
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_EQ(test::run_kinema("render -q '" + walk_asf + "' '" + walk_amc +
                                 "' --frames 100:102 --size 80x60 -o r/walk/f_%05d.png",
                             dir_)
                .status,
            0);
  ASSERT_EQ(test::run_kinema("render -q '" + run_asf + "' '" + run_amc +
                                 "' --frames 1:3 --size 80x60 --fps 30 -o r/run/f_%05d.png",
                             dir_)
                .status,
            0);
  expect_same_files(files_with_bytes(dir_ + "/b"), files_with_bytes(dir_ + "/r"), "CMU clips");
}

}  // namespace
}  // namespace kinema
