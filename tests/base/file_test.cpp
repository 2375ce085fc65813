// Reading and writing files (file.h) where it is easy to get wrong: inputs that are not
// regular files, limits, full disks, planted symlinks, permissions, interrupted writes.
#include "kinema/base/file.h"

#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>

#include "kinema/base/error.h"
#include "support/test_support.h"

namespace kinema {
namespace {
namespace fs = std::filesystem;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

int entries(const std::string& dir) {
  return int(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}));
}

TEST(ReadFile, RefusesWhatIsNotARegularFileWithoutBlocking) {
  const std::string dir = test::make_temp_dir();
  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Without O_NONBLOCK this would wait for a writer forever.
  EXPECT_EQ(error_of([&] { read_file(fifo); }), fifo + ": is a FIFO, not a regular file");
  EXPECT_EQ(error_of([&] { read_file("/dev/zero"); }),
            "/dev/zero: is a device, not a regular file");
  EXPECT_EQ(error_of([&] { read_file(dir); }), dir + ": is a directory, not a file");
  EXPECT_EQ(error_of([&] { read_file(dir + "/none"); }),
            dir + "/none: cannot open file: No such file or directory");
  fs::remove_all(dir);
}

TEST(ReadFile, SizeLimit) {
  const std::string dir = test::make_temp_dir();
  test::write_text(dir + "/a", std::string(1000, 'x'));
  set_max_input_bytes(999);
  const std::string message = error_of([&] { read_file(dir + "/a"); });
  set_max_input_bytes(1000);
  EXPECT_EQ(read_file(dir + "/a").size(), 1000u);
  set_max_input_bytes(default_max_input_bytes);
  // The library's words name no option; the command line adds --max-input-size
  // (cli_test.cpp).
  EXPECT_EQ(message, dir + "/a: larger than the input limit of 999 bytes");
  fs::remove_all(dir);
}

TEST(WriteFileAtomic, WritesAndLeavesNoTemporaryFile) {
  const std::string dir = test::make_temp_dir();
  write_file_atomic(dir + "/sub/a.txt", "hello");
  EXPECT_EQ(test::read_text(dir + "/sub/a.txt"), "hello");
  write_file_atomic(dir + "/sub/a.txt", "again");
  EXPECT_EQ(test::read_text(dir + "/sub/a.txt"), "again");
  EXPECT_EQ(entries(dir + "/sub"), 1);
  fs::remove_all(dir);
}

TEST(WriteFileAtomic, ModeFollowsTheUmask) {
  const std::string dir = test::make_temp_dir();
  const mode_t old = ::umask(027);
  write_file_atomic(dir + "/a", "x");
  ::umask(old);
  struct stat status {};
  ASSERT_EQ(::stat((dir + "/a").c_str(), &status), 0);
  EXPECT_EQ(status.st_mode & 0777, 0640u);
  fs::remove_all(dir);
}

TEST(WriteFileAtomic, ReplacesAPlantedSymlinkInsteadOfFollowingIt) {
  const std::string dir = test::make_temp_dir();
  test::write_text(dir + "/victim", "precious");
  fs::create_symlink(dir + "/victim", dir + "/out.txt");
  // Links at the names the old writer used for its temporary files (OUT.tmp<pid>).
  for (int pid = ::getpid(); pid < ::getpid() + 50; ++pid)
    fs::create_symlink(dir + "/victim", dir + "/out.txt.tmp" + std::to_string(pid));
  write_file_atomic(dir + "/out.txt", "new");
  EXPECT_EQ(test::read_text(dir + "/victim"), "precious");
  EXPECT_FALSE(fs::is_symlink(dir + "/out.txt"));
  EXPECT_EQ(test::read_text(dir + "/out.txt"), "new");
  EXPECT_EQ(entries(dir), 52);  // victim, out.txt and the 50 links, nothing else
  fs::remove_all(dir);
}

TEST(WriteFileAtomic, FileSizeLimitIsAnErrorAndLeavesNothing) {
  const std::string dir = test::make_temp_dir();
  test::write_text(dir + "/a.bin", "old");
  // RLIMIT_FSIZE works unprivileged; with SIGXFSZ ignored the write fails with EFBIG.
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit old_limit{};
  ::getrlimit(RLIMIT_FSIZE, &old_limit);
  rlimit limit = old_limit;
  limit.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
  const std::string message =
      error_of([&] { write_file_atomic(dir + "/a.bin", std::string(100000, 'x')); });
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(message, dir + "/a.bin: cannot write: File too large");
  EXPECT_EQ(test::read_text(dir + "/a.bin"), "old");
  EXPECT_EQ(entries(dir), 1);
  fs::remove_all(dir);
}

TEST(WriteFileAtomic, FullDiskIsAnErrorAndLeavesNothing) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  const std::string dir = test::make_temp_dir();
  if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=64k") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
  const std::string message =
      error_of([&] { write_file_atomic(dir + "/big", std::string(1 << 20, 'x')); });
  const int left = entries(dir);
  ::umount(dir.c_str());
  EXPECT_EQ(message, dir + "/big: cannot write: No space left on device");
  EXPECT_EQ(left, 0);
  fs::remove_all(dir);
}

TEST(WriteFileAtomic, DirectoryInTheWayIsAnError) {
  const std::string dir = test::make_temp_dir();
  fs::create_directory(dir + "/d");
  EXPECT_EQ(error_of([&] { write_file_atomic(dir + "/d", "x"); }),
            dir + "/d: is a directory, not a file");
  fs::remove_all(dir);
}

TEST(WriteFileAtomic, AbandonedWritesFailAndRemoveTheirTemporaryFiles) {
  // In a child process: abandoning is for good.
  const std::string dir = test::make_temp_dir();
  EXPECT_EXIT(
      {
        abandon_temporary_files();
        try {
          write_file_atomic(dir + "/a", "x");
        } catch (const InputError& e) {
          _exit(std::string(e.what()) == dir + "/a: cannot write: Interrupted system call" ? 7 : 8);
        }
        _exit(9);
      },
      ::testing::ExitedWithCode(7), "");
  EXPECT_EQ(entries(dir), 0);
  fs::remove_all(dir);
}

TEST(EnsureWritableDirectory, CreatesAndProbesWithoutFollowingLinks) {
  const std::string dir = test::make_temp_dir();
  ensure_writable_directory(dir + "/new/sub");
  EXPECT_TRUE(fs::is_directory(dir + "/new/sub"));
  EXPECT_EQ(entries(dir + "/new/sub"), 0);
  test::write_text(dir + "/file", "x");
  EXPECT_THROW(ensure_writable_directory(dir + "/file/sub"), InputError);
  fs::remove_all(dir);
}

// Any name the file system takes can be written: the temporary name (".NAME.kinema-" and
// 12 characters, 21 bytes more) is cut to fit instead of failing with "File name too long".
TEST(WriteFileAtomic, NamesUpToTheFileSystemsLongestAreWritten) {
  const std::string dir = test::make_temp_dir();
  for (const std::size_t length : {200, 234, 235, 250, 255}) {
    const std::string name = std::string(length - 4, 'n') + ".png";
    EXPECT_EQ(error_of([&] { write_file_atomic(dir + "/" + name, "bytes"); }), "") << length;
    EXPECT_EQ(test::read_text(dir + "/" + name), "bytes") << length;
    {
      AtomicFile video(dir + "/v" + name.substr(1));
      EXPECT_EQ(::write(video.descriptor(), "v", 1), 1);
      video.commit();
    }
    EXPECT_EQ(test::read_text(dir + "/v" + name.substr(1)), "v") << length;
  }
  // Cut at a whole character: 2-byte letters, 127 of them (254 bytes) and the suffix.
  std::string utf8;
  for (int i = 0; i < 125; ++i) utf8 += "\xC3\xA9";
  utf8 += ".png";
  EXPECT_EQ(error_of([&] { write_file_atomic(dir + "/" + utf8, "e"); }), "");
  EXPECT_EQ(test::read_text(dir + "/" + utf8), "e");
  EXPECT_EQ(entries(dir), 2 * 5 + 1) << "no temporary file left";
  // What the file system does not take fails as before, naming the file.
  const std::string too_long = dir + "/" + std::string(256, 'x');
  EXPECT_NE(error_of([&] { write_file_atomic(too_long, "x"); }).find("cannot write"),
            std::string::npos);
  fs::remove_all(dir);
}

// An empty path and one holding a NUL byte (which a system call would cut) are refused by
// every entry point, naming the problem.
TEST(CheckPath, EmptyAndNulPathsAreRefused) {
  const std::string nul = std::string("victim") + '\0' + ".png";
  EXPECT_EQ(error_of([&] { read_file(""); }), "a file name is empty (give the path of a file)");
  EXPECT_EQ(error_of([&] { write_file_atomic("", "x"); }),
            "a file name is empty (give the path of a file)");
  EXPECT_EQ(error_of([&] { write_file_atomic(nul, "x"); }),
            "victim\\x00.png: a file name cannot hold a NUL byte");
  EXPECT_EQ(error_of([&] { AtomicFile file(nul); }),
            "victim\\x00.png: a file name cannot hold a NUL byte");
  EXPECT_EQ(error_of([&] { read_file(nul); }),
            "victim\\x00.png: a file name cannot hold a NUL byte");
  EXPECT_FALSE(fs::exists("victim"));
}

// --skip-existing trusts only a file that looks whole: the signature, and where the format
// has one, its end.
TEST(LooksWhole, SignaturesAndEnds) {
  const std::string dir = test::make_temp_dir();
  const std::string png(
      "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x01\x00\x00"
      "\x00\x01\x08\x00\x00\x00\x00\x3a\x7e\x9b\x55\x00\x00\x00\x0a\x49\x44\x41\x54\x78\x9c"
      "\x63\x68\x00\x00\x00\x82\x00\x81\x77\xcd\x72\xb6\x00\x00\x00\x00\x49\x45\x4e\x44\xae"
      "\x42\x60\x82",
      67);
  const auto whole = [&](const std::string& name, const std::string& bytes) {
    test::write_text(dir + "/" + name, bytes);
    return looks_whole(dir + "/" + name);
  };
  EXPECT_TRUE(whole("a.png", png));
  EXPECT_TRUE(whole("a.PNG", png));
  EXPECT_FALSE(whole("a.png", ""));
  EXPECT_FALSE(whole("a.png", png.substr(0, 60)));  // cut short
  EXPECT_FALSE(whole("a.png", "garbage garbage garbage garbage"));
  EXPECT_FALSE(whole("a.png", "\xFF\xD8\xFF\xE0 a JPEG named .png \xFF\xD9"));
  EXPECT_TRUE(whole("a.jpg", "\xFF\xD8\xFF\xE0 data \xFF\xD9"));
  EXPECT_FALSE(whole("a.jpg", "\xFF\xD8\xFF\xE0 cut"));
  EXPECT_TRUE(whole("a.gif", "GIF89a data;"));
  EXPECT_FALSE(whole("a.gif", "GIF89a cut"));
  EXPECT_TRUE(whole("a.mp4", std::string("\0\0\0\x20"
                                         "ftypisom",
                                         12) +
                                 "rest"));
  EXPECT_FALSE(whole("a.mp4", ""));
  EXPECT_FALSE(whole("a.mp4", "not a video at all"));
  EXPECT_TRUE(whole("a.mkv", "\x1A\x45\xDF\xA3 rest"));
  EXPECT_TRUE(whole("a.webm", "\x1A\x45\xDF\xA3 rest"));
  EXPECT_FALSE(whole("a.webm", ""));
  EXPECT_FALSE(whole("a.mkv", "rest"));
  EXPECT_TRUE(whole("a.exr", "\x76\x2F\x31\x01 rest"));
  EXPECT_FALSE(whole("a.tif", "rest"));
  EXPECT_TRUE(whole("a.tif", std::string("II*\0 rest", 9)));
  EXPECT_TRUE(whole("a.csv", "x"));
  EXPECT_FALSE(whole("b.csv", ""));
  EXPECT_FALSE(looks_whole(dir + "/missing.png"));
  // A symlink is not a frame kinema wrote, even to a whole file.
  test::write_text(dir + "/real.png", png);
  fs::create_symlink(dir + "/real.png", dir + "/link.png");
  EXPECT_FALSE(looks_whole(dir + "/link.png"));
  EXPECT_FALSE(looks_whole(dir));
  fs::remove_all(dir);
}

TEST(FramePath, FieldsAndEscapes) {
  EXPECT_EQ(format_frame_path("out/walk_%05d.png", 7), "out/walk_00007.png");
  EXPECT_EQ(format_frame_path("f%d.png", 123), "f123.png");
  EXPECT_EQ(format_frame_path("f%4d.png", 12), "f  12.png");
  EXPECT_EQ(format_frame_path("100%%_%03d.png", 5), "100%_005.png");
  EXPECT_EQ(format_frame_path("still.png", 5), "still.png");
  EXPECT_TRUE(has_frame_field("a_%05d.png"));
  EXPECT_FALSE(has_frame_field("a_%%05d.png"));
  EXPECT_THROW(format_frame_path("a_%s.png", 1), InputError);
  EXPECT_THROW(format_frame_path("a_%d_%d.png", 1), InputError);
  EXPECT_THROW(format_frame_path("a_%.png", 1), InputError);
}

}  // namespace
}  // namespace kinema
