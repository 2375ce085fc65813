// Signals other than SIGINT, SIGTERM and SIGHUP (render_safety_test.cpp tries those at
// random moments): every signal whose default action ends the process stops kinema cleanly,
// with no temporary file left, exit status 128 + the signal, and a message that says how
// far the run got (for a video, the frames encoded into it, not the files renamed).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace kinema {
namespace {
namespace fs = std::filesystem;

using test::sample_amc;
using test::sample_asf;

// Waits up to a minute for a file whose name starts with `prefix` in `dir`.
bool wait_for_file(const std::string& dir, const std::string& prefix) {
  for (int waited_ms = 0; waited_ms < 60000; waited_ms += 2) {
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(dir, error))
      if (entry.path().filename().string().rfind(prefix, 0) == 0) return true;
    ::usleep(2000);
  }
  return false;
}

class Signals : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::make_temp_dir(); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir_;
};

TEST_F(Signals, EveryTerminatingSignalRemovesTheTemporaryFiles) {
  const int signals[] = {SIGUSR1, SIGUSR2,   SIGALRM, SIGQUIT,     SIGPIPE,
                         SIGXCPU, SIGVTALRM, SIGPROF, SIGRTMIN + 2};
  for (const int signal_number : signals) {
    SCOPED_TRACE("signal " + std::to_string(signal_number));
    const std::string out = dir_ + "/out" + std::to_string(signal_number);
    const std::string err = out + ".err";
    fs::create_directories(out);
    const pid_t pid = test::start_kinema({"render", sample_asf, sample_amc, "--size", "160x120",
                                          "-q", "--threads", "2", "-o", out + "/f_%05d.png"},
                                         err);
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(wait_for_file(out, "f_00002.png"));
    ::kill(pid, signal_number);
    int raw = 0;
    ::waitpid(pid, &raw, 0);
    ASSERT_TRUE(WIFEXITED(raw)) << "killed by the signal, not stopped by kinema";
    EXPECT_EQ(WEXITSTATUS(raw), 128 + signal_number);
    int frames = 0;
    for (const std::string& name : test::directory_entries(out)) {
      EXPECT_EQ(name.rfind("f_", 0), 0u) << name << " left behind";
      ++frames;
    }
    EXPECT_EQ(test::read_text(err),
              "kinema: interrupted after " + std::to_string(frames) + " of 396 frames\n");
  }
}

// A video is one file, renamed into place at its end: the message counts the frames encoded.
TEST_F(Signals, AnInterruptedVideoSaysHowManyFramesWereEncoded) {
  const std::string err = dir_ + "/err";
  const std::string video = dir_ + "/out/walk.mp4";
  fs::create_directories(dir_ + "/out");
  const pid_t pid = test::start_kinema({"render", sample_asf, sample_amc, "--size", "160x120", "-q",
                                        "--fps-out", "240", "-o", video},
                                       err);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(wait_for_file(dir_ + "/out", ".walk.mp4.kinema-"));
  ::usleep(300000);
  ::kill(pid, SIGTERM);
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  ASSERT_TRUE(WIFEXITED(raw));
  ASSERT_EQ(WEXITSTATUS(raw), 128 + SIGTERM) << "it finished before the signal";
  EXPECT_TRUE(test::directory_entries(dir_ + "/out").empty());
  const std::string message = test::read_text(err);
  long long encoded = -1, total = -1;
  ASSERT_EQ(std::sscanf(message.c_str(), "kinema: interrupted after %lld of %lld frames", &encoded,
                        &total),
            2)
      << message;
  EXPECT_GT(encoded, 0) << message;
  EXPECT_LT(encoded, total) << message;
  EXPECT_NE(message.find("the unfinished video is removed"), std::string::npos) << message;
}

}  // namespace
}  // namespace kinema
