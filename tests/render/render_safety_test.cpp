// `kinema render` when the world misbehaves: a full disk, a file size limit, symlinks planted
// in the output directory by someone else, and signals at random moments. Whatever happens,
// every file under a final name is a whole image, no temporary file is left behind, and no
// file outside the output changes.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <random>
#include <regex>
#include <string>

#include "kinema/oiio/image_oiio.h"
#include "support/test_support.h"

namespace kinema {
namespace {
namespace fs = std::filesystem;

using test::sample_amc;
using test::sample_asf;
const std::string binary = KINEMA_BINARY;

struct OutputCheck {
  int frames = 0;       // whole PNGs named f_NNNNN.png
  int other_files = 0;  // anything else: temporary files, truncated images
};

// Counts the frames in `dir` that decode completely, and everything else.
OutputCheck check_output(const std::string& dir) {
  OutputCheck check;
  if (!fs::exists(dir)) return check;
  const std::regex frame_name("f_[0-9]{5}\\.png");
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    bool whole = false;
    if (std::regex_match(name, frame_name) && entry.is_regular_file() && !entry.is_symlink()) {
      // Decoded through ImageInput, which closes the file (an ImageBuf's cache keeps it
      // open, and the tmpfs must be unmounted).
      auto input = OIIO::ImageInput::open(entry.path().string());
      std::vector<std::uint8_t> pixels(160 * 120 * 4);
      whole = input && input->spec().width == 160 && input->spec().height == 120 &&
              input->read_image(0, 0, 0, -1, OIIO::TypeDesc::UINT8, pixels.data());
      if (input) input->close();
      OIIO::geterror();
    }
    (whole ? check.frames : check.other_files) += 1;
  }
  return check;
}

// Runs `script` with sh and returns its exit status.
int shell(const std::string& script) {
  const int raw = std::system(("sh -c '" + script + "'").c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

std::string render_command(const std::string& out_dir, const std::string& frames) {
  return "env -u DISPLAY " + binary + " render " + sample_asf + " " + sample_amc +
         " --size 160x120 --frames " + frames + " -q -o " + out_dir + "/f_%05d.png";
}

class RenderSafety : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::make_temp_dir(); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir_;
};

TEST_F(RenderSafety, FileSizeLimitStopsTheRunWithAnErrorAndNoBrokenFrame) {
  // ulimit -f works unprivileged; a frame of 160x120 is larger than 1 KiB.
  const int status =
      shell("ulimit -f 1; " + render_command(dir_ + "/out", "1:20") + " 2>" + dir_ + "/err");
  EXPECT_EQ(status, 2);
  const std::string err = test::read_text(dir_ + "/err");
  EXPECT_NE(err.find("/out/f_00001.png: cannot write: File too large"), std::string::npos) << err;
  const OutputCheck check = check_output(dir_ + "/out");
  EXPECT_EQ(check.frames, 0);
  EXPECT_EQ(check.other_files, 0);
}

TEST_F(RenderSafety, FullDiskStopsTheRunWithAnErrorAndNoBrokenFrame) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  const std::string out = dir_ + "/out";
  fs::create_directory(out);
  if (::mount("tmpfs", out.c_str(), "tmpfs", 0, "size=96k") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
  const int status = shell(render_command(out, "1:100") + " 2>" + dir_ + "/err");
  const OutputCheck check = check_output(out);
  ::umount(out.c_str());
  EXPECT_EQ(status, 2);
  const std::string err = test::read_text(dir_ + "/err");
  EXPECT_NE(err.find(": cannot write: No space left on device"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_GT(check.frames, 0);       // some fitted,
  EXPECT_LT(check.frames, 100);     // not all,
  EXPECT_EQ(check.other_files, 0);  // and none is broken
}

TEST_F(RenderSafety, SymlinksPlantedInTheOutputDirectoryChangeNothingOutside) {
  const std::string out = dir_ + "/out";
  fs::create_directory(out);
  test::write_text(dir_ + "/victim", "precious");
  // At the final names and at every name the old writer would have used (OUT.tmp<pid>).
  for (int frame = 1; frame <= 5; ++frame) {
    char name[32];
    std::snprintf(name, sizeof name, "/f_%05d.png", frame);
    fs::create_symlink(dir_ + "/victim", out + name);
    for (int pid = ::getpid(); pid < ::getpid() + 200; ++pid)
      fs::create_symlink(dir_ + "/victim", out + name + ".tmp" + std::to_string(pid));
  }
  fs::create_symlink(dir_ + "/victim", out + "/.kinema-probe-" + std::to_string(::getpid() + 1));
  ASSERT_EQ(shell(render_command(out, "1:5")), 0);
  EXPECT_EQ(test::read_text(dir_ + "/victim"), "precious");
  const OutputCheck check = check_output(out);
  EXPECT_EQ(check.frames, 5);
  EXPECT_EQ(check.other_files, 5 * 200 + 1);  // the planted links, untouched
}

// Starts kinema render directly (not through a shell, which would make a background job
// ignore SIGINT) with its stderr in `err_path`; returns its pid.
pid_t start_render(const std::string& out_dir, const std::string& err_path) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(err_path.c_str(), "w", stderr);
    ::unsetenv("DISPLAY");
    ::execl(binary.c_str(), binary.c_str(), "render", sample_asf.c_str(), sample_amc.c_str(),
            "--size", "160x120", "-q", "-o", (out_dir + "/f_%05d.png").c_str(), nullptr);
    ::_exit(127);
  }
  return pid;
}

TEST_F(RenderSafety, SignalsStopCleanlyAtRandomMoments) {
  std::mt19937 random(20261214);
  const int signals[] = {SIGTERM, SIGINT, SIGHUP, SIGTERM, SIGINT, SIGHUP, SIGTERM};
  int mid_render = 0;
  for (std::size_t run = 0; run < std::size(signals); ++run) {
    const int signal_number = signals[run];
    const std::string out = dir_ + "/out" + std::to_string(run);
    const std::string err = out + ".err";
    const pid_t pid = start_render(out, err);
    ASSERT_GT(pid, 0);
    // The first two runs are signalled at once (during start-up or set-up); the others once
    // the first frame is on disk and a random moment later, so that they land between
    // frames and mid-write whatever the machine's load.
    double delay_s = std::uniform_real_distribution<double>(0.0, 0.4)(random);
    if (run >= 2) {
      for (int waited_ms = 0; waited_ms < 60000 && !fs::exists(out + "/f_00001.png");
           waited_ms += 5)
        ::usleep(5000);
    }
    ::usleep(useconds_t(delay_s * 1e6));
    ::kill(pid, signal_number);
    int raw = 0;
    ::waitpid(pid, &raw, 0);
    const OutputCheck check = check_output(out);
    const std::string message = test::read_text(err);
    SCOPED_TRACE("signal " + std::to_string(signal_number) + " after " + std::to_string(delay_s) +
                 " s: " + message);
    EXPECT_EQ(check.other_files, 0);
    if (WIFEXITED(raw) && WEXITSTATUS(raw) == 0) continue;  // it finished first
    if (WIFSIGNALED(raw)) {
      // Only while the dynamic loader was still loading libraries, before main() could
      // take the signals: nothing can have been written.
      EXPECT_EQ(check.frames, 0);
      continue;
    }
    ASSERT_TRUE(WIFEXITED(raw));
    EXPECT_EQ(WEXITSTATUS(raw), 128 + signal_number);
    if (message.find("of 396 frames") != std::string::npos) {
      ++mid_render;
      EXPECT_EQ(message,
                "kinema: interrupted after " + std::to_string(check.frames) + " of 396 frames\n");
    } else {
      EXPECT_EQ(message, "kinema: interrupted\n");  // before the render loop began
      EXPECT_EQ(check.frames, 0);
    }
  }
  EXPECT_GT(mid_render, 0) << "no signal landed while frames were being written";
}

}  // namespace
}  // namespace kinema
