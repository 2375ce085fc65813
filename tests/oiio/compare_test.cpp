// kinema/compare.h and compare_report.h: directories of images compared pair by pair, the
// JUnit and HTML reports, and `kinema diff A B` on directories with --update.
#include "kinema/oiio/compare.h"

#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>
#include <png.h>
#include <stdlib.h>
#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <regex>
#include <thread>

#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/oiio/compare_report.h"
#include "kinema/oiio/image_oiio.h"
#include "kinema/render/clip_view.h"
#include "support/image_support.h"
#include "support/test_support.h"

namespace kinema {
namespace {
namespace fs = std::filesystem;

using test::flat;
using test::set;

std::string shell_quote(const std::string& text) { return "'" + text + "'"; }

// Whether a program is on the PATH; a test needing it skips without it, or fails on CI,
// where scripts/bootstrap.sh must have installed it.
#define KINEMA_REQUIRE_PROGRAM(program, package)                            \
  do {                                                                      \
    if (std::system("command -v " program " >/dev/null 2>&1") != 0) {       \
      if (std::getenv("CI")) FAIL() << program " is missing and CI is set"; \
      GTEST_SKIP() << program " is absent (Debian package " package ")";    \
    }                                                                       \
  } while (0)

// Two directories: expected and actual, with one of each kind of pair.
class Directories : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = test::make_temp_dir();
    expected_ = root_ + "/golden";
    actual_ = root_ + "/out";
    const OIIO::ImageBuf grey = flat(32, 24, 0.5f);
    OIIO::ImageBuf changed = flat(32, 24, 0.5f);
    for (int x = 0; x < 10; ++x) set(changed, x, 3, 0.9f);
    for (const std::string& dir : {expected_, actual_}) {
      write_image_atomic(dir + "/same.png", grey);
      write_image_atomic(dir + "/walk/deep/nested.png", grey);
      test::write_text(dir + "/notes.txt", "not an image");
      write_image_atomic(dir + "/.hidden.png", grey);  // hidden: left out
    }
    write_image_atomic(expected_ + "/walk/changed.png", grey);
    write_image_atomic(actual_ + "/walk/changed.png", changed);
    write_image_atomic(expected_ + "/resized.png", grey);
    write_image_atomic(actual_ + "/resized.png", flat(16, 24, 0.5f));
    write_image_atomic(expected_ + "/only_expected.png", grey);
    write_image_atomic(actual_ + "/only_actual.png", grey);
    // Re-encoded at another level: different bytes, the same pixels.
    write_image_atomic(expected_ + "/reencoded.png", grey, 1);
    write_image_atomic(actual_ + "/reencoded.png", grey, 9);
    test::write_text(expected_ + "/broken.png", "\x89PNG\r\n\x1a\nnot really");
    write_image_atomic(actual_ + "/broken.png", grey);
  }
  void TearDown() override { fs::remove_all(root_); }

  const PairResult& pair(const DirectoryComparison& c, const std::string& path) {
    for (const PairResult& p : c.pairs)
      if (p.relative_path == path) return p;
    ADD_FAILURE() << path << " not among the pairs";
    static const PairResult none;
    return none;
  }

  std::string root_, expected_, actual_;
};

TEST_F(Directories, PairsByRelativePathAndDecidesEachPair) {
  DirectoryCompareOptions options;
  options.thresholds.fail = 0.02;
  const DirectoryComparison c = compare_directories(expected_, actual_, options);
  std::vector<std::string> paths;
  for (const PairResult& p : c.pairs) paths.push_back(p.relative_path);
  EXPECT_EQ(paths, (std::vector<std::string>{"broken.png", "only_actual.png", "only_expected.png",
                                             "reencoded.png", "resized.png", "same.png",
                                             "walk/changed.png", "walk/deep/nested.png"}));
  EXPECT_EQ(pair(c, "same.png").status, PairStatus::passed);
  EXPECT_TRUE(pair(c, "same.png").identical_bytes);
  EXPECT_EQ(pair(c, "walk/deep/nested.png").status, PairStatus::passed);
  EXPECT_EQ(pair(c, "reencoded.png").status, PairStatus::passed);
  EXPECT_FALSE(pair(c, "reencoded.png").identical_bytes);
  EXPECT_TRUE(pair(c, "reencoded.png").compared);
  EXPECT_EQ(pair(c, "reencoded.png").comparison.max_error, 0.0);
  const PairResult& changed = pair(c, "walk/changed.png");
  EXPECT_EQ(changed.status, PairStatus::failed);
  EXPECT_EQ(changed.comparison.pixels_over, 10);
  EXPECT_EQ(pair(c, "resized.png").status, PairStatus::failed);
  EXPECT_EQ(pair(c, "resized.png").problem,
            "expected 32x24 with 3 channels, got 16x24 with 3 channels");
  EXPECT_EQ(pair(c, "broken.png").status, PairStatus::failed);
  EXPECT_NE(pair(c, "broken.png").problem.find("cannot read image"), std::string::npos)
      << pair(c, "broken.png").problem;
  EXPECT_EQ(pair(c, "only_expected.png").status, PairStatus::missing);
  EXPECT_EQ(pair(c, "only_actual.png").status, PairStatus::added);
  EXPECT_EQ(format_summary(c), "3 passed, 3 failed, 1 missing, 1 new");
  EXPECT_FALSE(c.ok(true));
  EXPECT_EQ(format_pair(changed, options.thresholds).substr(0, 42),
            "FAIL walk/changed.png: 10 pixels (1.3%) ov");
}

TEST_F(Directories, ThresholdsAndWarningsAsInIdiff) {
  DirectoryCompareOptions options;
  options.thresholds.fail = 0.5;  // the changed pixels differ by 0.4: under it
  options.thresholds.warn = 0.1;
  const DirectoryComparison c = compare_directories(expected_, actual_, options);
  EXPECT_EQ(pair(c, "walk/changed.png").status, PairStatus::passed);
  EXPECT_TRUE(pair(c, "walk/changed.png").comparison.warned);
  EXPECT_EQ(c.warned, 1);
  EXPECT_EQ(format_pair(pair(c, "walk/changed.png"), options.thresholds).substr(0, 38),
            "WARN walk/changed.png: 10 pixels (1.3%");
  options.thresholds.warn_percent = 2.0;  // 10 of 768 pixels is 1.3%
  EXPECT_FALSE(
      pair(compare_directories(expected_, actual_, options), "walk/changed.png").comparison.warned);
}

TEST_F(Directories, AMissingDirectoryIsAnInputError) {
  DirectoryCompareOptions options;
  EXPECT_THROW(compare_directories(expected_, root_ + "/nowhere", options), InputError);
}

TEST(CompareImages, TheEightBitLoopGivesOpenImageIOsFigures) {
  // Two different rendered frames: thousands of differing pixels, every kind of difference.
  const std::string golden = KINEMA_GOLDEN_DIR;
  const OIIO::ImageBuf a = decode_image(golden + "/sample_follow_640x480_f0034.png",
                                        read_file(golden + "/sample_follow_640x480_f0034.png"));
  const OIIO::ImageBuf b = decode_image(golden + "/sample_follow_640x480_f0200.png",
                                        read_file(golden + "/sample_follow_640x480_f0200.png"));
  ASSERT_EQ(a.spec().format, OIIO::TypeDesc::UINT8);  // decoded by libspng, the fast path
  OIIO::ImageBuf af, bf;                              // as floats: ImageBufAlgo::compare's path
  af.copy(a, OIIO::TypeDesc::FLOAT);
  bf.copy(b, OIIO::TypeDesc::FLOAT);
  for (const double fail : {1e-6, 0.02, 4.0 / 255.0, 0.3}) {
    CompareThresholds t;
    t.fail = fail;
    t.warn = fail / 2;
    const CompareResult fast = compare_images(a, b, t, "", 1);
    const CompareResult oiio = compare_images(af, bf, t, "", 1);
    EXPECT_GT(fast.pixels_over, 0) << fail;
    EXPECT_EQ(fast.pixels_over, oiio.pixels_over) << fail;
    EXPECT_EQ(fast.pixels_over_warn, oiio.pixels_over_warn) << fail;
    EXPECT_EQ(fast.max_error, oiio.max_error);
    EXPECT_EQ(fast.max_x, oiio.max_x);
    EXPECT_EQ(fast.max_y, oiio.max_y);
    EXPECT_EQ(fast.max_channel, oiio.max_channel);
    EXPECT_NEAR(fast.mean_error, oiio.mean_error, 1e-6 * oiio.mean_error);
    EXPECT_NEAR(fast.rms_error, oiio.rms_error, 1e-6 * oiio.rms_error);
    EXPECT_NEAR(fast.peak_snr_db, oiio.peak_snr_db, 1e-4);
    EXPECT_EQ(fast.passed, oiio.passed);
  }
}

// An opaque picture saved as RGB and as RGBA is the same picture: the colour channels are
// compared (it was "differ in size" before), and a colour difference still fails.
TEST(CompareImages, RgbAgainstRgbaComparesTheColourChannels) {
  const OIIO::ImageBuf rgb = flat(16, 12, 0.5f, 3);
  const OIIO::ImageBuf rgba = flat(16, 12, 0.5f, 4);
  for (const auto& [a, b] : {std::pair{&rgb, &rgba}, std::pair{&rgba, &rgb}}) {
    const CompareResult same = compare_images(*a, *b, CompareThresholds{});
    EXPECT_TRUE(same.passed);
    EXPECT_TRUE(same.alpha_ignored);
    EXPECT_EQ(same.max_error, 0.0);
    EXPECT_NE(format_comparison(same, {}).find("Colour channels only"), std::string::npos);
  }
  OIIO::ImageBuf changed = flat(16, 12, 0.5f, 4);
  set(changed, 3, 4, 0.9f);
  const CompareResult differ = compare_images(rgb, changed, CompareThresholds{});
  EXPECT_FALSE(differ.passed);
  EXPECT_EQ(differ.pixels_over, 1);
  EXPECT_EQ(differ.max_x, 3);
  EXPECT_FALSE(compare_images(rgb, rgb, CompareThresholds{}).alpha_ignored);
  // Anything else is still a mismatch: grey against RGB, other sizes.
  EXPECT_THROW(compare_images(flat(16, 12, 0.5f, 1), rgb, CompareThresholds{}), InputError);
  EXPECT_THROW(compare_images(flat(16, 13, 0.5f, 4), rgb, CompareThresholds{}), InputError);
  EXPECT_EQ(compared_channels(flat(4, 4, 0, 1).spec(), flat(4, 4, 0, 2).spec()), 1);
}

TEST_F(Directories, CliComparesRgbWithRgbaAndRefusesThresholdsOutsideZeroToOne) {
  write_image_atomic(root_ + "/rgb.png", flat(16, 12, 0.5f, 3));
  write_image_atomic(root_ + "/rgba.png", flat(16, 12, 0.5f, 4));
  const auto same = test::run_kinema("diff rgb.png rgba.png", root_);
  EXPECT_EQ(same.status, 0) << same.err;
  EXPECT_NE(same.out.find("PASS"), std::string::npos) << same.out;
  for (const char* bad : {"--fail 2", "--warn -0.1", "--hardfail 1.5", "--hardwarn nan"}) {
    const auto r = test::run_kinema(std::string("diff rgb.png rgba.png ") + bad, root_);
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_TRUE(r.err.find("expected a number from 0 to 1") != std::string::npos ||
                r.err.find("expected a finite number") != std::string::npos)
        << bad << ": " << r.err;
  }
  EXPECT_EQ(test::run_kinema("diff rgb.png rgba.png --fail 1 --warn 0", root_).status, 0);
  const auto help = test::run_kinema("diff --help");
  EXPECT_NE(help.out.find("0 pass (a warning too), 1 fail, 2 bad input"), std::string::npos);
  EXPECT_NE(help.out.find("idiff differs: 0 pass, 1 warning, 2 fail"), std::string::npos);
}

TEST(CompareImages, HighlightedDifferenceShowsOneLevel) {
  auto a = flat(8, 8, 0.5f), b = flat(8, 8, 0.5f);
  const float one_level[3] = {128.0f / 255, 127.0f / 255, 127.0f / 255};
  b.setpixel(3, 3, one_level, 3);
  a.setpixel(3, 3, std::array<float, 3>{127.0f / 255, 127.0f / 255, 127.0f / 255}.data(), 3);
  const OIIO::ImageBuf diff = highlighted_difference_image(a, b, 0.02);
  float p[3], ghost[3];
  diff.getpixel(3, 3, p, 3);
  diff.getpixel(0, 0, ghost, 3);
  EXPECT_GT(p[0], 0.6f);  // one level in 255 is bright red, not a faint trace
  EXPECT_LT(ghost[0], 0.21f);
}

// ---------------------------------------------------------------------------------------
// The command line.

test::RunResult run_in(const std::string& dir, const std::string& arguments,
                       const std::string& environment = "") {
  // run_kinema runs `env -u DISPLAY kinema ...` in `dir`; an environment goes first.
  const std::string command = "cd " + shell_quote(dir) + " && " + environment +
                              " '" KINEMA_BINARY "' " + arguments +
                              " >out.txt 2>err.txt; echo $? >status.txt";
  std::system(("env -u CI sh -c " + shell_quote(command)).c_str());
  test::RunResult r;
  r.status = std::atoi(test::read_text(dir + "/status.txt").c_str());
  r.out = test::read_text(dir + "/out.txt");
  r.err = test::read_text(dir + "/err.txt");
  return r;
}

TEST_F(Directories, CliExitCodesAndSummary) {
  const auto all = run_in(root_, "diff golden out --fail 0.02");
  EXPECT_EQ(all.status, 1) << all.err;
  EXPECT_NE(all.out.find("\n3 passed, 3 failed, 1 missing, 1 new\n"), std::string::npos) << all.out;
  EXPECT_NE(all.out.find("MISSING only_expected.png"), std::string::npos);
  EXPECT_NE(all.out.find("NEW only_actual.png"), std::string::npos);
  EXPECT_EQ(all.out.find("PASS same.png"), std::string::npos);  // passes only with -v
  EXPECT_NE(run_in(root_, "diff golden out --fail 0.02 -v").out.find("PASS same.png"),
            std::string::npos);

  // Only what passes left: exit 0; a new file fails unless --allow-new.
  fs::remove(expected_ + "/broken.png");
  fs::remove(actual_ + "/broken.png");
  fs::remove(expected_ + "/resized.png");
  fs::remove(actual_ + "/resized.png");
  fs::remove(expected_ + "/only_expected.png");
  fs::remove(actual_ + "/walk/changed.png");
  fs::copy_file(expected_ + "/walk/changed.png", actual_ + "/walk/changed.png");
  const auto only_new = run_in(root_, "diff golden out");
  EXPECT_EQ(only_new.status, 1) << only_new.out;
  EXPECT_NE(only_new.out.find("4 passed, 0 failed, 0 missing, 1 new"), std::string::npos);
  EXPECT_EQ(run_in(root_, "diff golden out --allow-new").status, 0);
  fs::remove(actual_ + "/only_actual.png");
  EXPECT_EQ(run_in(root_, "diff golden out").status, 0);

  // Bad usage: 2, nothing written.
  EXPECT_EQ(run_in(root_, "diff golden out/same.png").status, 2);
  EXPECT_EQ(run_in(root_, "diff golden nowhere").status, 2);
  const auto junit_for_files = run_in(root_, "diff golden/same.png out/same.png --junit r.xml");
  EXPECT_EQ(junit_for_files.status, 2);
  EXPECT_NE(junit_for_files.err.find("--junit: is for comparing two directories"),
            std::string::npos)
      << junit_for_files.err;
  EXPECT_EQ(run_in(root_, "diff golden out -o d.png").status, 2);
  EXPECT_FALSE(fs::exists(root_ + "/r.xml"));
}

TEST_F(Directories, UpdateCopiesWhatDiffersAndNewFilesButNotOnCi) {
  const std::string before = test::read_text(expected_ + "/walk/changed.png");
  // CI set: refused, exit 2, nothing changed.
  const auto refused = run_in(root_, "diff golden out --fail 0.02 --update", "CI=true");
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("CI is set"), std::string::npos) << refused.err;
  EXPECT_EQ(test::read_text(expected_ + "/walk/changed.png"), before);
  EXPECT_FALSE(fs::exists(expected_ + "/only_actual.png"));

  const auto updated = run_in(root_, "diff golden out --fail 0.02 --update");
  EXPECT_EQ(updated.status, 1) << updated.out;  // only_expected.png is still missing
  for (const char* file : {"walk/changed.png", "resized.png", "broken.png", "only_actual.png"}) {
    EXPECT_NE(updated.out.find("updated golden/" + std::string(file)), std::string::npos)
        << file << "\n"
        << updated.out;
    EXPECT_EQ(test::read_text(expected_ + "/" + file), test::read_text(actual_ + "/" + file))
        << file;
  }
  EXPECT_EQ(updated.out.find("updated golden/same.png"), std::string::npos);
  EXPECT_EQ(updated.out.find("updated golden/reencoded.png"), std::string::npos);  // passed
  EXPECT_TRUE(fs::exists(expected_ + "/only_expected.png"));                       // never deleted
  for (const auto& entry : fs::recursive_directory_iterator(expected_))
    EXPECT_EQ(entry.path().filename().string().find(".kinema-"), std::string::npos);
  const auto again = run_in(root_, "diff golden out --fail 0.02");
  EXPECT_NE(again.out.find("7 passed, 0 failed, 1 missing, 0 new"), std::string::npos) << again.out;

  // --force overrides CI.
  write_image_atomic(actual_ + "/same.png", flat(32, 24, 0.9f));
  const auto forced = run_in(root_, "diff golden out --update --force", "CI=true");
  EXPECT_NE(forced.out.find("updated golden/same.png"), std::string::npos) << forced.err;
}

TEST_F(Directories, JUnitReportIsValidAndReadByAJUnitConsumer) {
  KINEMA_REQUIRE_PROGRAM("xmllint", "libxml2-utils");
  const auto r = run_in(root_, "diff golden out --fail 0.02 --junit reports/junit.xml");
  EXPECT_EQ(r.status, 1);
  const std::string report = root_ + "/reports/junit.xml";
  ASSERT_TRUE(fs::exists(report)) << r.err;
  const std::string schema = std::string(KINEMA_SOURCE_DIR) + "/tests/junit/junit.xsd";
  EXPECT_EQ(std::system(("xmllint --noout --schema " + shell_quote(schema) + " " +
                         shell_quote(report) + " 2>" + shell_quote(root_ + "/xmllint.txt"))
                            .c_str()),
            0)
      << test::read_text(root_ + "/xmllint.txt");
  // The schema bites: a test case without a name is refused.
  std::string broken = test::read_text(report);
  broken = std::regex_replace(broken, std::regex("<testcase name=\"same.png\""), "<testcase");
  test::write_text(root_ + "/broken.xml", broken);
  EXPECT_NE(std::system(("xmllint --noout --schema " + shell_quote(schema) + " " +
                         shell_quote(root_ + "/broken.xml") + " 2>/dev/null")
                            .c_str()),
            0);

  // python3-junitparser, as CI report readers do: counts, and the figures in the message.
  if (std::system("/usr/bin/python3 -c 'import junitparser' 2>/dev/null") != 0) {
    if (std::getenv("CI")) FAIL() << "python3-junitparser is missing and CI is set";
    GTEST_SKIP() << "python3-junitparser is absent";
  }
  const std::string script = root_ + "/read.py";
  test::write_text(script,
                   "import sys, junitparser\n"
                   "xml = junitparser.JUnitXml.fromfile(sys.argv[1])\n"
                   "for suite in xml:\n"
                   "    print('suite', suite.tests, suite.failures, suite.errors, suite.skipped)\n"
                   "    for case in suite:\n"
                   "        for result in case.result:\n"
                   "            print(type(result).__name__, case.name, result.message)\n");
  ASSERT_EQ(std::system(("/usr/bin/python3 " + shell_quote(script) + " " + shell_quote(report) +
                         " >" + shell_quote(root_ + "/read.txt"))
                            .c_str()),
            0);
  const std::string read = test::read_text(root_ + "/read.txt");
  EXPECT_NE(read.find("suite 8 5 0 0\n"), std::string::npos) << read;
  EXPECT_NE(read.find("Failure walk/changed.png 10 pixels (1.3%) over 0.02, max error 0.4"),
            std::string::npos)
      << read;
  EXPECT_NE(read.find("Failure only_actual.png new: in out but not in golden"), std::string::npos)
      << read;
  EXPECT_NE(read.find("Failure resized.png expected 32x24"), std::string::npos) << read;
  // With --allow-new the new file is skipped, not failed.
  run_in(root_, "diff golden out --fail 0.02 --allow-new --junit reports/junit.xml");
  std::system(("/usr/bin/python3 " + shell_quote(script) + " " + shell_quote(report) + " >" +
               shell_quote(root_ + "/read.txt"))
                  .c_str());
  EXPECT_NE(test::read_text(root_ + "/read.txt").find("suite 8 4 0 1\n"), std::string::npos)
      << test::read_text(root_ + "/read.txt");
}

TEST(EscapeXml, MarkupQuotesAndControlCharacters) {
  EXPECT_EQ(escape_xml("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
  EXPECT_EQ(escape_xml("bell\x07 line\nnext"), "bell\\x07 line\nnext");
}

// ---------------------------------------------------------------------------------------
// Issue 22: bounded decoding, one decoding convention for both modes, safe updates and
// reports. PNGs of every colour type are written with libpng; headers are made by hand.

// The CRC-32 of PNG chunks (PNG spec, annex D), so that a hand-made header is not refused
// for its checksum before its size is looked at.
std::uint32_t png_crc(const std::string& bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const char ch : bytes) {
    crc ^= static_cast<unsigned char>(ch);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xFFFFFFFFu;
}

std::string big_endian(std::uint32_t value) {
  return {char(value >> 24), char(value >> 16), char(value >> 8), char(value)};
}

std::string png_chunk(const std::string& type, const std::string& data) {
  return big_endian(std::uint32_t(data.size())) + type + data + big_endian(png_crc(type + data));
}

// A PNG that claims `width` x `height` of this depth and colour type, with a few bytes of
// image data that do not decode: only a reader that decodes before it looks at the header
// notices the data.
std::string png_header_only(std::uint32_t width, std::uint32_t height, int depth, int colour) {
  std::string ihdr = big_endian(width) + big_endian(height);
  ihdr += {char(depth), char(colour), 0, 0, 0};
  std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", ihdr);
  if (colour == 3) png += png_chunk("PLTE", std::string(3, '\x7f'));
  return png + png_chunk("IDAT", "\x78\x01not deflate") + png_chunk("IEND", "");
}

// A PNG written by libpng: `row(y, bytes)` fills each row of width * channels samples of
// `depth` bits (16: big-endian pairs, as PNG stores them).
void write_png(const std::string& path, int width, int height, int depth, int colour,
               const std::function<void(int, std::vector<unsigned char>&)>& row,
               const std::vector<png_color>& palette = {}) {
  FILE* file = std::fopen(path.c_str(), "wb");
  ASSERT_NE(file, nullptr) << path;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(file);
    FAIL() << "libpng could not write " << path;
  }
  png_init_io(png, file);
  png_set_compression_level(png, 1);
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), depth, colour,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (!palette.empty()) png_set_PLTE(png, info, palette.data(), int(palette.size()));
  png_write_info(png, info);
  const int channels = colour == PNG_COLOR_TYPE_RGB          ? 3
                       : colour == PNG_COLOR_TYPE_RGBA       ? 4
                       : colour == PNG_COLOR_TYPE_GRAY_ALPHA ? 2
                                                             : 1;
  std::vector<unsigned char> bytes((std::size_t(width) * channels * depth + 7) / 8);
  for (int y = 0; y < height; ++y) {
    row(y, bytes);
    png_write_row(png, bytes.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  ASSERT_EQ(std::fclose(file), 0);
}

class Issue22 : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = test::make_temp_dir();
    fs::create_directories(root_ + "/e");
    fs::create_directories(root_ + "/a");
  }
  void TearDown() override { fs::remove_all(root_); }
  std::string root_;
};

// An address-space limit that a reader allocating the claimed pixels cannot meet; none
// under the sanitizers, whose shadow memory needs far more address space than that (the
// refusals are still checked there, without the limit).
#ifdef KINEMA_SANITIZED
const std::string address_space_limit = "";
#else
const std::string address_space_limit = "prlimit --as=3000000000 ";
#endif

// The largest image compared (image.h), and what a claim of 60000 x 60000 would cost.
TEST_F(Issue22, AHeaderClaimingTooManyPixelsIsRefusedInBothModesForEveryColourType) {
  // (depth, colour type): grey 8 and 16, RGB 8 and 16, palette, grey and alpha, RGBA 8, 16.
  const std::pair<int, int> kinds[] = {{8, 0}, {16, 0}, {8, 2}, {16, 2},
                                       {8, 3}, {8, 4},  {8, 6}, {16, 6}};
  for (const auto& [depth, colour] : kinds) {
    const std::string name = "huge_" + std::to_string(depth) + "_" + std::to_string(colour);
    test::write_text(root_ + "/e/" + name + ".png", png_header_only(60000, 60000, depth, colour));
    test::write_text(root_ + "/a/" + name + ".png",
                     png_header_only(60000, 60000, depth, colour) + " ");
    // Files: exit 2 at once with the limit, under an address-space limit that a reader
    // trying to allocate the claimed pixels cannot meet.
    const auto files = run_in(root_, "diff e/" + name + ".png a/" + name + ".png",
                              "timeout 60 " + address_space_limit);
    EXPECT_EQ(files.status, 2) << name << ": " << files.err;
    EXPECT_NE(files.err.find("e/" + name + ".png: 60000x60000 pixels is more than"),
              std::string::npos)
        << name << ": " << files.err;
  }
  // Directories: each such pair fails with the same reason, and nothing crashes.
  const auto dirs = run_in(root_, "diff e a", "timeout 120 " + address_space_limit);
  EXPECT_EQ(dirs.status, 1) << dirs.err;
  EXPECT_NE(dirs.out.find("0 passed, 8 failed"), std::string::npos) << dirs.out << dirs.err;
  for (const auto& [depth, colour] : kinds) {
    const std::string name = "huge_" + std::to_string(depth) + "_" + std::to_string(colour);
    EXPECT_NE(dirs.out.find("FAIL " + name + ".png: e/" + name + ".png: 60000x60000 pixels"),
              std::string::npos)
        << dirs.out;
  }
}

TEST_F(Issue22, SizesAreComparedBeforeAnythingIsDecoded) {
  // Headers of 16000 x 16000 and 16000 x 15999 grey pixels whose data do not decode: the
  // sizes alone decide.
  test::write_text(root_ + "/e/g.png", png_header_only(16000, 16000, 8, 0));
  test::write_text(root_ + "/a/g.png", png_header_only(16000, 15999, 8, 0));
  const auto files = run_in(root_, "diff e/g.png a/g.png", address_space_limit);
  EXPECT_EQ(files.status, 2);
  EXPECT_NE(files.err.find("differ in size: 16000x16000 with 1 channel against 16000x15999"),
            std::string::npos)
      << files.err;
  const auto dirs = run_in(root_, "diff e a", address_space_limit);
  EXPECT_EQ(dirs.status, 1);
  EXPECT_NE(dirs.out.find("FAIL g.png: expected 16000x16000 with 1 channel, got 16000x15999"),
            std::string::npos)
      << dirs.out;
}

// The issue's 30000 x 30000 grey PNG, at the largest size compared: 16384 x 16384 grey is
// 256 MiB as 8-bit values (1 GiB as floats, as it was read). Both modes fit under an
// address-space limit that leaves room for two of them and OpenImageIO's libraries.
TEST_F(Issue22, BigGreyPairsAreComparedAsEightBitInBoundedMemory) {
#ifdef KINEMA_SANITIZED
  GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit";
#endif
  const int side = 16384;
  for (const char* dir : {"e", "a"}) {
    const bool changed = std::string(dir) == "a";
    write_png(root_ + "/" + dir + "/big.png", side, side, 8, PNG_COLOR_TYPE_GRAY,
              [&](int y, std::vector<unsigned char>& row) {
                std::fill(row.begin(), row.end(), 100);
                if (changed && y == 7) std::fill(row.begin(), row.begin() + 5, 140);
              });
  }
  const std::string limit = "prlimit --as=1800000000";
  const auto files = run_in(root_, "diff e/big.png a/big.png", limit);
  EXPECT_EQ(files.status, 1) << files.err;
  EXPECT_NE(files.out.find("5 pixels"), std::string::npos) << files.out << files.err;
  EXPECT_NE(files.out.find("Max error = 0.156863 @ (0, 7, R)"), std::string::npos) << files.out;
  const auto dirs = run_in(root_, "diff e a", limit);
  EXPECT_EQ(dirs.status, 1) << dirs.err;
  EXPECT_NE(dirs.out.find("FAIL big.png: 5 pixels"), std::string::npos) << dirs.out << dirs.err;
}

// Pairs hold their decoded pixels, and what the reports make of them, from a budget: with
// room for one pair at a time, two threads never hold two.
TEST_F(Issue22, ConcurrentPairsStayWithinTheMemoryBudget) {
  for (int i = 0; i < 6; ++i) {
    write_image_atomic(root_ + "/e/p" + std::to_string(i) + ".png", flat(64, 64, 0.5f));
    write_image_atomic(root_ + "/a/p" + std::to_string(i) + ".png", flat(64, 64, 0.6f));
  }
  const auto largest_in_flight = [&](std::uint64_t budget) {
    std::atomic<int> in_flight{0}, largest{0};
    DirectoryCompareOptions options;
    options.threads = 2;
    options.max_memory_bytes = budget;
    options.on_pair = [&](std::size_t, const PairResult&, const OIIO::ImageBuf*,
                          const OIIO::ImageBuf*) {
      const int now = ++in_flight;
      int seen = largest.load();
      while (now > seen && !largest.compare_exchange_weak(seen, now)) {
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      --in_flight;
    };
    const DirectoryComparison c = compare_directories(root_ + "/e", root_ + "/a", options);
    EXPECT_EQ(c.failed, 6);
    return largest.load();
  };
  EXPECT_EQ(largest_in_flight(64 * 64 * 3 * 2), 1);  // one pair's pixels
  EXPECT_EQ(largest_in_flight(std::uint64_t(1) << 30), 2);
}

// One convention for both modes: values as stored (8- and 16-bit integers as integers,
// alpha straight, not premultiplied), the decoder the file name says. Each case gives the
// same verdict and the same max error as two files and as two directories.
struct ModeResults {
  int file_status, dir_status;
  std::string file_out, dir_out, file_err;
};

class DiffModes : public Issue22 {
 protected:
  ModeResults both(const std::string& name) {
    const auto files = run_in(root_, "diff e/" + name + " a/" + name);
    const auto dirs = run_in(root_, "diff e a -v");
    return {files.status, dirs.status, files.out, dirs.out, files.err};
  }
};

TEST_F(DiffModes, ColourUnderZeroAlphaCountsInBoth) {
  // Straight alpha, as PNG stores it and kinema renders it: a transparent pixel's colour
  // is part of the file (it shows when the alpha is edited or ignored), so red under
  // alpha 0 against green under alpha 0 differs.
  for (const char* dir : {"e", "a"}) {
    const bool green = std::string(dir) == "a";
    write_png(root_ + "/" + dir + "/t.png", 4, 4, 8, PNG_COLOR_TYPE_RGBA,
              [&](int y, std::vector<unsigned char>& row) {
                for (int x = 0; x < 4; ++x) {
                  unsigned char* p = &row[std::size_t(x) * 4];
                  p[0] = 200, p[1] = 200, p[2] = 200, p[3] = 255;
                  if (x == 1 && y == 2) p[0] = green ? 0 : 255, p[1] = green ? 255 : 0, p[3] = 0;
                }
              });
  }
  const ModeResults r = both("t.png");
  EXPECT_EQ(r.file_status, 1) << r.file_out << r.file_err;
  EXPECT_EQ(r.dir_status, 1) << r.dir_out;
  EXPECT_NE(r.file_out.find("Max error = 1 @ (1, 2, R)"), std::string::npos) << r.file_out;
  EXPECT_NE(r.dir_out.find("FAIL t.png: 1 pixels (6.25%) over 1e-06, max error 1 at (1, 2, R)"),
            std::string::npos)
      << r.dir_out;
}

TEST_F(DiffModes, TheSamePictureAtEightAndSixteenBitsIsTheSame) {
  const auto value = [](int x, int y) { return (x * 37 + y * 11) % 256; };
  write_png(root_ + "/e/d.png", 16, 16, 8, PNG_COLOR_TYPE_RGB,
            [&](int y, std::vector<unsigned char>& row) {
              for (int i = 0; i < 16 * 3; ++i) row[std::size_t(i)] = (unsigned char)value(i, y);
            });
  write_png(root_ + "/a/d.png", 16, 16, 16, PNG_COLOR_TYPE_RGB,
            [&](int y, std::vector<unsigned char>& row) {
              for (int i = 0; i < 16 * 3; ++i) {  // v * 257: the same fraction of full scale
                row[std::size_t(i) * 2] = row[std::size_t(i) * 2 + 1] = (unsigned char)value(i, y);
              }
            });
  const ModeResults r = both("d.png");
  EXPECT_EQ(r.file_status, 0) << r.file_out << r.file_err;
  EXPECT_EQ(r.dir_status, 0) << r.dir_out;
  // v / 255 and 257 v / 65535 are the same number; as floats they may differ by one
  // rounding (6e-8), far below one 16-bit level (1.5e-5). The same figure in both modes.
  std::smatch found;
  ASSERT_TRUE(std::regex_search(r.file_out, found,
                                std::regex(R"(Max error = ([0-9.e+-]+) @ \((\d+), (\d+), (\w)\))")))
      << r.file_out;
  EXPECT_LT(std::stod(found[1]), 1e-7) << r.file_out;
  EXPECT_NE(
      r.dir_out.find("PASS d.png: 0 pixels (0%) over 1e-06, max error " + found[1].str() + " at (" +
                     found[2].str() + ", " + found[3].str() + ", " + found[4].str() + ")"),
      std::string::npos)
      << r.file_out << r.dir_out;
  // And a grey 16-bit against its 8-bit self, a palette picture against its RGB self.
  write_png(root_ + "/e/g.png", 8, 8, 8, PNG_COLOR_TYPE_GRAY,
            [&](int y, std::vector<unsigned char>& row) {
              for (int x = 0; x < 8; ++x) row[std::size_t(x)] = (unsigned char)value(x, y);
            });
  write_png(root_ + "/a/g.png", 8, 8, 16, PNG_COLOR_TYPE_GRAY,
            [&](int y, std::vector<unsigned char>& row) {
              for (int x = 0; x < 8; ++x)
                row[std::size_t(x) * 2] = row[std::size_t(x) * 2 + 1] = (unsigned char)value(x, y);
            });
  const std::vector<png_color> palette = {{10, 20, 30}, {200, 100, 50}};
  write_png(root_ + "/e/p.png", 8, 8, 8, PNG_COLOR_TYPE_RGB,
            [&](int y, std::vector<unsigned char>& row) {
              for (int x = 0; x < 8; ++x) {
                const png_color& c = palette[std::size_t((x + y) % 2)];
                row[std::size_t(x) * 3] = c.red, row[std::size_t(x) * 3 + 1] = c.green;
                row[std::size_t(x) * 3 + 2] = c.blue;
              }
            });
  write_png(
      root_ + "/a/p.png", 8, 8, 8, PNG_COLOR_TYPE_PALETTE,
      [&](int y, std::vector<unsigned char>& row) {
        for (int x = 0; x < 8; ++x) row[std::size_t(x)] = (unsigned char)((x + y) % 2);
      },
      palette);
  for (const char* name : {"g.png", "p.png"}) {
    const auto files = run_in(root_, std::string("diff e/") + name + " a/" + name);
    EXPECT_EQ(files.status, 0) << name << files.out << files.err;
    std::smatch error;
    ASSERT_TRUE(std::regex_search(files.out, error, std::regex(R"(Max error = ([0-9.e+-]+) @)")))
        << files.out;
    EXPECT_LT(std::stod(error[1]), 1e-7) << files.out;
  }
  const auto dirs = run_in(root_, "diff e a -v");
  EXPECT_NE(dirs.out.find("3 passed, 0 failed"), std::string::npos) << dirs.out;
}

TEST_F(DiffModes, AJpegNamedPngIsRefusedInBoth) {
  write_image_atomic(root_ + "/e/j.jpg", flat(8, 8, 0.5f));
  fs::rename(root_ + "/e/j.jpg", root_ + "/e/j.png");
  write_image_atomic(root_ + "/a/j.png", flat(8, 8, 0.5f));
  const ModeResults r = both("j.png");
  EXPECT_EQ(r.file_status, 2) << r.file_out;
  EXPECT_NE(r.file_err.find("e/j.png: cannot read image: not a PNG file"), std::string::npos)
      << r.file_err;
  EXPECT_EQ(r.dir_status, 1);
  EXPECT_NE(r.dir_out.find("FAIL j.png: e/j.png: cannot read image: not a PNG file"),
            std::string::npos)
      << r.dir_out;
}

// A FIFO, or a symlink to a device, is refused at once rather than read for ever.
TEST_F(Issue22, FilesModeRefusesFifosAndDevices) {
  write_image_atomic(root_ + "/b.png", flat(8, 8, 0.5f));
  ASSERT_EQ(::mkfifo((root_ + "/fifo.png").c_str(), 0600), 0);
  fs::create_symlink("/dev/zero", root_ + "/zero.png");
  for (const char* name : {"fifo.png", "zero.png"}) {
    const auto started = std::chrono::steady_clock::now();
    const auto r = run_in(root_, std::string("diff ") + name + " b.png", "timeout 20");
    EXPECT_EQ(r.status, 2) << name << ": " << r.err;
    EXPECT_NE(r.err.find(std::string(name) + ": is a"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
    EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(15));
  }
}

TEST_F(Issue22, FilesModePrintsNamesEscaped) {
  const std::string name = "t\x1b]0;owned\x07\x1b[2J.png";
  write_image_atomic(root_ + "/" + name, flat(8, 8, 0.5f));
  write_image_atomic(root_ + "/b.png", flat(8, 8, 0.5f));
  // Double quotes: run_in puts the whole command in single quotes.
  const auto r = run_in(root_, "diff \"" + name + "\" b.png");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Comparing \"t\\x1b]0;owned\\x07\\x1b[2J.png\" and \"b.png\""),
            std::string::npos)
      << r.out;
}

// --update copies only what decoded, and nothing that a symlink brings from outside B.
TEST_F(Issue22, UpdateBlessesOnlyReadableImagesFromInsideB) {
  const OIIO::ImageBuf grey = flat(8, 8, 0.5f);
  const OIIO::ImageBuf other = flat(8, 8, 0.7f);
  for (const char* name : {"empty.png", "text.png", "truncated.png", "link_out.png", "link_in.png",
                           "good.png", "new_text.png"}) {
    if (std::string(name) != "new_text.png") write_image_atomic(root_ + "/e/" + name, grey);
  }
  test::write_text(root_ + "/a/empty.png", "");
  test::write_text(root_ + "/a/text.png", "not an image at all");
  const std::string whole =
      encode_png(static_cast<const std::uint8_t*>(other.localpixels()), 8, 8, 3, 8 * 3);
  test::write_text(root_ + "/a/truncated.png", whole.substr(0, whole.size() - 20));
  test::write_text(root_ + "/a/new_text.png", "still not an image");
  write_image_atomic(root_ + "/secret.png", other);  // outside B
  fs::create_symlink(root_ + "/secret.png", root_ + "/a/link_out.png");
  write_image_atomic(root_ + "/a/good.png", other);
  fs::create_symlink("good.png", root_ + "/a/link_in.png");

  const auto r = run_in(root_, "diff e a --update");
  EXPECT_EQ(r.status, 1) << r.out << r.err;  // what was not updated still fails
  const std::string expected_grey = test::read_text(root_ + "/e/empty.png");
  for (const char* name : {"empty.png", "text.png", "truncated.png", "link_out.png"}) {
    EXPECT_EQ(test::read_text(root_ + "/e/" + name), expected_grey) << name << "\n" << r.out;
    EXPECT_NE(r.out.find(std::string("not updated e/") + name), std::string::npos) << r.out;
  }
  EXPECT_FALSE(fs::exists(root_ + "/e/new_text.png")) << r.out;
  EXPECT_NE(r.out.find("symlink leads out of a"), std::string::npos) << r.out;
  EXPECT_EQ(test::read_text(root_ + "/e/good.png"), test::read_text(root_ + "/a/good.png"));
  EXPECT_EQ(test::read_text(root_ + "/e/link_in.png"), test::read_text(root_ + "/a/good.png"));
  EXPECT_NE(r.out.find("updated 2 files in e"), std::string::npos) << r.out;
}

TEST_F(Issue22, IdenticalBytesPassOnlyWhenTheyAreAnImage) {
  for (const char* dir : {"e", "a"}) {
    test::write_text(root_ + "/" + dir + "/junk.png", "the same bytes, not an image");
    test::write_text(root_ + "/" + dir + "/empty.png", "");
    write_image_atomic(root_ + "/" + dir + "/fine.png", flat(8, 8, 0.5f));
  }
  DirectoryCompareOptions options;
  const DirectoryComparison c = compare_directories(root_ + "/e", root_ + "/a", options);
  EXPECT_EQ(c.passed, 1);
  EXPECT_EQ(c.failed, 2);
  for (const PairResult& pair : c.pairs) {
    if (pair.relative_path == "fine.png") {
      EXPECT_TRUE(pair.identical_bytes);
    } else {
      EXPECT_EQ(pair.status, PairStatus::failed) << pair.relative_path;
      EXPECT_NE(pair.problem.find("cannot read image"), std::string::npos) << pair.problem;
    }
  }
}

// Whether `xml` holds only characters XML 1.0 allows (its production Char) as UTF-8.
bool only_xml_characters(const std::string& xml, std::string& bad) {
  for (std::size_t i = 0; i < xml.size();) {
    const auto byte = [&](std::size_t k) {
      return std::uint32_t(static_cast<unsigned char>(xml[k]));
    };
    std::uint32_t c = byte(i);
    std::size_t n = c < 0x80 ? 1 : c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 0;
    if (n == 0 || i + n > xml.size()) return bad = xml.substr(i, 8), false;
    if (n > 1) c &= 0x7Fu >> n;
    for (std::size_t k = 1; k < n; ++k) {
      if ((byte(i + k) & 0xC0) != 0x80) return bad = xml.substr(i, 8), false;
      c = (c << 6) | (byte(i + k) & 0x3F);
    }
    const bool allowed = c == 0x9 || c == 0xA || c == 0xD || (c >= 0x20 && c <= 0xD7FF) ||
                         (c >= 0xE000 && c <= 0xFFFD) || (c >= 0x10000 && c <= 0x10FFFF);
    if (!allowed) return bad = xml.substr(i, n), false;
    i += n;
  }
  return true;
}

TEST(EscapeXml, LeavesNoCharacterThatXmlForbids) {
  for (const std::string& text :
       {std::string("a\xEF\xBF\xBE"
                    "b"),
        std::string("\xEF\xBF\xBF"), std::string("\x01\x1f\x7f"),
        std::string("\xED\xA0\x80 lone surrogate"), std::string("bad \xff\xfe utf-8"),
        std::string("cut \xEF\xBF"), std::string("\xF4\x90\x80\x80 over U+10FFFF")}) {
    std::string bad;
    const std::string escaped = escape_xml(text);
    EXPECT_TRUE(only_xml_characters(escaped, bad)) << escaped << ": " << bad;
  }
  EXPECT_EQ(escape_xml("a\xEF\xBF\xBE"
                       "b"),
            "a\\xef\\xbf\\xbeb");
  EXPECT_EQ(escape_xml("\xEF\xBF\xBD"), "\xEF\xBF\xBD");  // U+FFFD is allowed
}

TEST_F(Issue22, JUnitReportOfHostileNamesParses) {
  const std::vector<std::string> names = {"fffe_\xEF\xBF\xBE.png", "ffff_\xEF\xBF\xBF.png",
                                          "bad_\xff.png", "ctl_\x01\x1b.png"};
  for (const std::string& name : names) {
    write_image_atomic(root_ + "/e/" + name, flat(8, 8, 0.5f));
    write_image_atomic(root_ + "/a/" + name, flat(8, 8, 0.7f));
  }
  const auto r = run_in(root_, "diff e a --junit junit.xml");
  EXPECT_EQ(r.status, 1) << r.err;
  const std::string xml = test::read_text(root_ + "/junit.xml");
  std::string bad;
  EXPECT_TRUE(only_xml_characters(xml, bad)) << "forbidden: " << bad;
  if (std::system("command -v xmllint >/dev/null 2>&1") == 0) {
    EXPECT_EQ(std::system(("xmllint --noout " + shell_quote(root_ + "/junit.xml")).c_str()), 0);
  }
}

// ---------------------------------------------------------------------------------------
// The issue's end to end case: frames rendered after turning one bone by 2° fail against
// the golden directory, with a JUnit report and an HTML report that a real browser shows
// with the failing pair first.

// The golden tests' thresholds (tests/golden_test.cpp, golden_thresholds): kinema diff
// --fail 0.02 --failpercent 0.05.
constexpr const char* golden_options = "--fail 0.02 --failpercent 0.05";

class GoldenDirectory : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new std::string(test::make_temp_dir());
    const Skeleton skeleton = read_asf(test::sample_asf);
    const Motion motion = read_amc(test::sample_amc, skeleton);
    Motion turned = motion;
    // The left thigh turned by 2° at frame 34, as the golden tests' Perturbation cases do.
    const int bone = skeleton.find_bone("lfemur");
    const std::size_t channel = std::size_t(skeleton.bones[std::size_t(bone)].channel_offset);
    turned.frame(34 - motion.first_frame)[channel] += 2.0 * 3.14159265358979 / 180.0;
    render::ClipOptions options;  // golden/sample_follow_640x480_f*.png
    options.width = 640;
    options.height = 480;
    options.camera.mode = render::CameraMode::follow;
    render::Renderer renderer;
    const render::ClipView view = render::ClipView::analyse(skeleton, motion, options);
    const render::ClipView turned_view = render::ClipView::analyse(skeleton, turned, options);
    for (const int frame : {1, 34, 200}) {
      const std::string name = "sample_follow_640x480_f" +
                               std::string(frame < 10    ? "000"
                                           : frame < 100 ? "00"
                                                         : "0") +
                               std::to_string(frame) + ".png";
      fs::create_directories(*root_ + "/golden/sample");
      fs::copy_file(std::string(KINEMA_GOLDEN_DIR) + "/" + name, *root_ + "/golden/sample/" + name);
      // The frames whose poses did not change render as before; frame 34 is rendered as
      // the golden tests' Perturbation cases render theirs, from the changed motion.
      write_image_atomic(*root_ + "/out/sample/" + name,
                         to_image_buf(render_frame(renderer, frame == 34 ? turned_view : view,
                                                   frame - motion.first_frame)));
    }
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  static std::string* root_;
};
std::string* GoldenDirectory::root_ = nullptr;

TEST_F(GoldenDirectory, TwoDegreesOfOneBoneFailsWithReports) {
  const auto r = run_in(*root_, std::string("diff golden out ") + golden_options +
                                    " --junit junit.xml --html report");
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  std::printf("%s", r.out.c_str());
  EXPECT_NE(r.out.find("\nFAIL sample/sample_follow_640x480_f0034.png: "), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("2 passed, 1 failed, 0 missing, 0 new"), std::string::npos) << r.out;
  EXPECT_NE(
      test::read_text(*root_ + "/junit.xml").find("<failure type=\"ImageDiffers\" message=\""),
      std::string::npos);
  EXPECT_TRUE(fs::exists(*root_ + "/report/index.html"));
}

TEST_F(GoldenDirectory, HtmlReportLoadsInChromiumWithTheFailureFirst) {
  KINEMA_REQUIRE_PROGRAM("chromium", "chromium");
  run_in(*root_, std::string("diff golden out ") + golden_options + " --html report");
  const std::string index = *root_ + "/report/index.html";
  ASSERT_TRUE(fs::exists(index));
  // Headless Chromium with console messages on stderr: the page's script marks the document
  // data-ready when it ran to the end, and records any error in data-errors.
  const auto chromium = [&](const std::string& page, const std::string& what) {
    const std::string out = *root_ + "/" + what + ".dom", err = *root_ + "/" + what + ".err";
    const std::string command =
        "timeout 120 chromium --headless --disable-gpu --no-sandbox --no-first-run "
        "--user-data-dir=" +
        shell_quote(*root_ + "/profile-" + what) +
        " --enable-logging=stderr --v=0 --window-size=1280,1100 "
        "--virtual-time-budget=10000 --screenshot=" +
        shell_quote(*root_ + "/" + what + ".png") + " --dump-dom " + shell_quote("file://" + page) +
        " >" + shell_quote(out) + " 2>" + shell_quote(err);
    EXPECT_EQ(std::system(command.c_str()), 0) << test::read_text(err);
    return std::pair{test::read_text(out), test::read_text(err)};
  };
  const auto [dom, log] = chromium(index, "report");
  EXPECT_NE(dom.find("data-ready=\"1\""), std::string::npos) << dom.substr(0, 400);
  EXPECT_EQ(dom.find("data-errors"), std::string::npos);
  EXPECT_EQ(log.find(":CONSOLE"), std::string::npos) << log;
  // The first pair on the page is the failing one; the passing ones are collapsed.
  const std::size_t first_article = dom.find("<article");
  ASSERT_NE(first_article, std::string::npos);
  EXPECT_NE(dom.find("sample_follow_640x480_f0034.png", first_article), std::string::npos);
  EXPECT_LT(dom.find("FAIL", first_article), dom.find("<details"));
  EXPECT_GT(dom.find("sample_follow_640x480_f0001.png"), dom.find("<details"));
  // The screenshot shows the failing pair's images (not blank frames still loading): the
  // figure's orange limbs, in the expected, actual and slider images at the top of the page.
  ASSERT_TRUE(fs::exists(*root_ + "/report.png"));
  const OIIO::ImageBuf shot = read_image(*root_ + "/report.png");
  long long orange = 0;
  for (int y = 0; y < shot.spec().height; ++y) {
    for (int x = 0; x < shot.spec().width; ++x) {
      float p[4];
      shot.getpixel(x, y, p, 4);
      orange += p[0] > 0.7f && p[1] > 0.3f && p[1] < 0.6f && p[2] < 0.3f;
    }
  }
  EXPECT_GT(orange, 2000) << "the screenshot " << *root_ << "/report.png shows no figure";
  // For a person to look at, beside the golden tests' failure images.
  fs::create_directories(KINEMA_GOLDEN_OUTPUT_DIR);
  fs::copy_file(*root_ + "/report.png", std::string(KINEMA_GOLDEN_OUTPUT_DIR) + "/diff-report.png",
                fs::copy_options::overwrite_existing);

  // The check bites: a page whose script fails is caught.
  test::write_text(*root_ + "/broken.html",
                   "<!DOCTYPE html><html><body><script>undefined_function();"
                   "document.documentElement.dataset.ready = '1';</script></body></html>");
  const auto [broken_dom, broken_log] = chromium(*root_ + "/broken.html", "broken");
  EXPECT_EQ(broken_dom.find("data-ready=\"1\""), std::string::npos);
  EXPECT_NE(broken_log.find(":CONSOLE"), std::string::npos) << broken_log;
}

}  // namespace
}  // namespace kinema
