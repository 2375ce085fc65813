// Libraries on demand (module.h): the common commands load neither libOpenImageIO (0.6 s
// to load; oiio_module.h) nor FFmpeg's libraries (0.13 s; video/video_module.h). A format
// other than PNG and `kinema diff` load the first, a video the second, and work.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/test_support.h"

namespace kinema {
namespace {
namespace fs = std::filesystem;
using test::sample_amc;
using test::sample_asf;

struct Traced {
  test::RunResult run;
  bool loaded_oiio = false;    // some process of the run loaded libOpenImageIO
  bool loaded_ffmpeg = false;  // ... libavcodec
};

// Runs kinema with the dynamic loader reporting every library it loads (LD_DEBUG=files),
// into files of its own (LD_DEBUG_OUTPUT, one per process), so that the output is not mixed
// with kinema's.
Traced traced(const std::string& arguments, const std::string& dir) {
  const std::string trace_dir = dir + "/ld-trace";
  fs::create_directories(trace_dir);
  setenv("LD_DEBUG", "files", 1);
  setenv("LD_DEBUG_OUTPUT", (trace_dir + "/ld").c_str(), 1);
  Traced t;
  t.run = test::run_kinema(arguments, dir);
  unsetenv("LD_DEBUG");
  unsetenv("LD_DEBUG_OUTPUT");
  int traces = 0;
  for (const auto& entry : fs::directory_iterator(trace_dir)) {
    ++traces;
    const std::string trace = test::read_text(entry.path().string());
    if (trace.find("libOpenImageIO.so") != std::string::npos) t.loaded_oiio = true;
    if (trace.find("libavcodec.so") != std::string::npos) t.loaded_ffmpeg = true;
  }
  EXPECT_GT(traces, 0) << "the dynamic loader wrote no trace";
  fs::remove_all(trace_dir);
  return t;
}

class LazyModules : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::make_temp_dir(); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string clip() const { return "'" + sample_asf + "' '" + sample_amc + "'"; }
  std::string dir_;
};

TEST_F(LazyModules, CommonCommandsDoNotLoadIt) {
  test::write_text(dir_ + "/jobs.csv", "skeleton,motion,output,size,frames,label\n" + sample_asf +
                                           "," + sample_amc + ",b/f_%05d.png,64x48,1:2,true\n");
  for (const std::string& arguments :
       {std::string("--version"), std::string("--help"), "info " + clip(),
        "positions " + clip() + " -o pos.csv",
        "render -q " + clip() + " --size 64x48 --frames 1:3 --label -o 'f/f_%04d.png'",
        "strip " + clip() + " --speed 2 --columns 2 -o strip.png", std::string("batch jobs.csv")}) {
    const Traced t = traced(arguments, dir_);
    EXPECT_EQ(t.run.status, 0) << arguments << "\n" << t.run.err;
    EXPECT_FALSE(t.loaded_oiio) << arguments;
    EXPECT_FALSE(t.loaded_ffmpeg) << arguments;
  }
  EXPECT_TRUE(fs::exists(dir_ + "/f/f_0003.png"));
  EXPECT_TRUE(fs::exists(dir_ + "/strip.png"));
  EXPECT_TRUE(fs::exists(dir_ + "/b/f_00002.png"));
}

TEST_F(LazyModules, VideosLoadFfmpegAndWork) {
  // The trace sees FFmpeg when it is loaded: the test above would notice.
  test::write_text(dir_ + "/jobs.csv", "skeleton,motion,output,size,frames\n" + sample_asf + "," +
                                           sample_amc + ",b.gif,64x48,1:60\n");
  for (const std::string& arguments :
       {"render -q " + clip() + " --size 64x48 --frames 1:4 -o walk.mp4",
        "strip " + clip() + " --speed 2 --columns 2 -o strip.gif", std::string("batch jobs.csv")}) {
    const Traced t = traced(arguments, dir_);
    EXPECT_EQ(t.run.status, 0) << arguments << "\n" << t.run.err;
    EXPECT_TRUE(t.loaded_ffmpeg) << arguments;
    EXPECT_FALSE(t.loaded_oiio) << arguments;
  }
  for (const char* file : {"/walk.mp4", "/strip.gif", "/b.gif"}) {
    std::error_code missing;
    EXPECT_GT(fs::file_size(dir_ + file, missing), 100u) << file;
  }
}

TEST_F(LazyModules, OtherFormatsAndDiffLoadItAndWork) {
  // The trace sees OpenImageIO when it is loaded: the test above would notice.
  const Traced exr =
      traced("render -q " + clip() + " --size 64x48 --frames 1:2 -o 'e/f_%04d.exr'", dir_);
  EXPECT_EQ(exr.run.status, 0) << exr.run.err;
  EXPECT_TRUE(exr.loaded_oiio);
  EXPECT_TRUE(fs::exists(dir_ + "/e/f_0002.exr"));

  ASSERT_EQ(
      test::run_kinema("render -q " + clip() + " --size 64x48 --frames 1:2 -o 'p/f_%04d.png'", dir_)
          .status,
      0);
  const Traced diff = traced("diff p/f_0001.png p/f_0002.png --fail 1 --warn 1 -o d.tif", dir_);
  EXPECT_EQ(diff.run.status, 0) << diff.run.err;
  EXPECT_NE(diff.run.out.find("PASS"), std::string::npos) << diff.run.out;
  EXPECT_TRUE(diff.loaded_oiio);
  EXPECT_TRUE(fs::exists(dir_ + "/d.tif"));
  EXPECT_EQ(test::run_kinema("diff p p", dir_).status, 0);
}

TEST_F(LazyModules, UnknownFormatsFailEarlyWithTheSameMessage) {
  const auto r = test::run_kinema("render -q " + clip() + " --size 64x48 -o 'f/f_%04d.xyz'", dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("f/f_0001.xyz: unknown image format '.xyz' (use .png, .jpg, .tif, .exr)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ + "/f"));
}

TEST_F(LazyModules, AMissingModuleIsNamed) {
  // A copy of the program without its modules beside it: PNG still works, EXR and MP4 say
  // which file is missing, with status 2, and write nothing.
  const std::string program = dir_ + "/kinema";
  fs::copy_file(KINEMA_BINARY, program);
  const std::string run = "env -u KINEMA_OIIO_MODULE -u KINEMA_VIDEO_MODULE '" + program +
                          "' render -q " + clip() + " --size 64x48 --frames 1:4 -o ";
  EXPECT_EQ(std::system((run + "'" + dir_ + "/f_%04d.png' 2>/dev/null").c_str()), 0);
  const std::string err = dir_ + "/err";
  const struct {
    const char* output;
    const char* message;
  } cases[] = {
      {"/f_%04d.exr", "/kinema_oiio.so: cannot load kinema's OpenImageIO module"},
      {"/walk.mp4",
       "/kinema_video.so: cannot load kinema's FFmpeg module, needed for video and "
       "GIF output: no such file"},
  };
  for (const auto& c : cases) {
    const int status = std::system((run + "'" + dir_ + c.output + "' 2>'" + err + "'").c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << c.output;
    EXPECT_NE(test::read_text(err).find(dir_ + c.message), std::string::npos)
        << test::read_text(err);
  }
  EXPECT_FALSE(fs::exists(dir_ + "/f_0001.exr"));
  EXPECT_FALSE(fs::exists(dir_ + "/walk.mp4"));
}

}  // namespace
}  // namespace kinema
