// kinema/compare.h and compare_report.h: directories of images compared pair by pair, the
// JUnit and HTML reports, and `kinema diff A B` on directories with --update.
#include "kinema/oiio/compare.h"

#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdlib>
#include <filesystem>
#include <regex>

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
  EXPECT_NE(junit_for_files.err.find("--junit is for comparing two directories"), std::string::npos)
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
// The end to end case: frames rendered after turning one bone by 2° fail against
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
