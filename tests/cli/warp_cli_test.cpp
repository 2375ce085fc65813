// `kinema warp` end to end, and the AMC writer it uses (format_amc / write_amc).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "kinema/base/error.h"
#include "kinema/base/number_format.h"
#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/mocap/kinematics.h"
#include "kinema/mocap/timewarp.h"
#include "support/test_support.h"

namespace kinema {
namespace {

constexpr double pi = std::numbers::pi;

const char* const arm_asf = R"(:version 1.10
:name arm
:units
  mass 1.0
  length 1.0
  angle deg
:root
  order TX TY TZ RX RY RZ
  axis XYZ
  position 0 0 0
  orientation 0 0 0
:bonedata
  begin
    id 1
    name shoulder
    direction 0 0 1
    length 0
    axis 0 0 0 XYZ
  end
  begin
    id 2
    name upper
    direction 1 0 0
    length 2
    axis 0 0 30 XYZ
    dof rx ry rz
  end
  begin
    id 3
    name lower
    direction 1 0 0
    length 1
    axis 0 0 0 XYZ
    dof rz
  end
:hierarchy
  begin
    root shoulder
    shoulder upper
    upper lower
  end
)";

// A temporary directory with the arm skeleton and a `frames`-frame motion, numbered from 1.
struct ArmFiles {
  std::string dir, asf, amc;
  Skeleton skeleton;
  Motion motion;
};

ArmFiles arm_files(int frames) {
  ArmFiles files;
  files.dir = test::make_temp_dir();
  files.asf = files.dir + "/arm.asf";
  files.amc = files.dir + "/arm.amc";
  test::write_text(files.asf, arm_asf);
  files.skeleton = read_asf(files.asf);
  files.motion.channel_count = files.skeleton.channel_count;
  files.motion.channels.resize(std::size_t(frames) * files.motion.channel_count);
  // Like real data: decimals with a few digits, angles in degrees converted as the reader does.
  for (int f = 0; f < frames; ++f)
    for (int c = 0; c < files.motion.channel_count; ++c) {
      const double value = std::round(std::sin(0.05 * f * (c + 1) + c) * 1e6) / 1e4;
      files.motion.frame(f)[c] = c < 3 ? value : value * (pi / 180.0);
    }
  write_amc(files.amc, files.motion, files.skeleton);
  return files;
}

std::string quoted(const std::string& path) { return "'" + path + "'"; }

// ---------------------------------------------------------------------------------------------
// The writer

TEST(AmcWriter, WritesHeaderFramesAndBonesInSkeletonOrder) {
  const Skeleton skeleton = parse_asf(arm_asf, "arm.asf");
  Motion motion;
  motion.first_frame = 7;
  motion.channel_count = skeleton.channel_count;
  motion.channels = {1, 2.5, -3, 0, pi / 2, -pi, pi / 4, 0.1, 0.2, 0,
                     0, 0,   0,  0, 0,      0,   0,      0,   -pi, 0};
  const std::string text = format_amc(motion, skeleton);
  EXPECT_EQ(text,
            "# written by kinema\n# kinema: frames-per-second 120\n:FULLY-SPECIFIED\n:DEGREES\n"
            "7\nroot 1 2.5 -3 0 90 -180\nupper 45 5.729577951308232 11.459155902616464\n"
            "lower 0\n"
            "8\nroot 0 0 0 0 0 0\nupper 0 0 -180\nlower 0\n")
      << text;
  // Radians: the values as they are, shortest round-trip digits. The shoulder has no DOFs.
  const std::string radians = format_amc(motion, skeleton, false);
  EXPECT_NE(radians.find(":RADIANS\n7\nroot 1 2.5 -3 0 1.5707963267948966 -3.141592653589793\n"),
            std::string::npos)
      << radians;
  EXPECT_EQ(radians.find("shoulder"), std::string::npos);
}

TEST(AmcWriter, RoundTripsThroughTheReader) {
  const ArmFiles files = arm_files(50);
  // Degrees, on values that came from degrees: bit for bit.
  const Motion again = read_amc(files.amc, files.skeleton);
  ASSERT_EQ(again.frame_count(), 50);
  EXPECT_EQ(again.first_frame, 1);
  EXPECT_EQ(again.channels, files.motion.channels);
  // Degrees, on arbitrary radians: equal up to the unit conversion's rounding.
  Motion arbitrary = files.motion;
  for (std::size_t i = 0; i < arbitrary.channels.size(); ++i)
    arbitrary.channels[i] = std::sin(1.7 * double(i)) * 3.0;
  const Motion arbitrary_again =
      parse_amc(format_amc(arbitrary, files.skeleton), "arbitrary.amc", files.skeleton);
  for (std::size_t i = 0; i < arbitrary.channels.size(); ++i)
    EXPECT_NEAR(arbitrary_again.channels[i], arbitrary.channels[i], 1e-15);
  // Radians: bit for bit.
  const std::string rad = files.dir + "/rad.amc";
  write_amc(rad, files.motion, files.skeleton, false);
  EXPECT_EQ(read_amc(rad, files.skeleton).channels, files.motion.channels);
  std::filesystem::remove_all(files.dir);
}

TEST(AmcWriter, EveryValueTheReaderTakesIsWrittenAndReadBack) {
  // The extremes the reader accepts, in both units: the writer once multiplied by 180 before
  // dividing by pi and wrote 'inf' for angles above about 5.7e307 degrees.
  const Skeleton skeleton = parse_asf(arm_asf, "arm.asf");
  // Angles may reach 1e12 degrees (1.745e10 radians), lengths 1e12 units.
  for (const char* unit : {":DEGREES", ":RADIANS"}) {
    const bool in_degrees = unit[1] == 'D';
    for (const char* value : {in_degrees ? "1e12" : "1.745e10", in_degrees ? "-1e12" : "-1.745e10",
                              in_degrees ? "999999999999.9999" : "17453292519.9", "4.9e-324", "-0",
                              "1e-300", "123456789.123456789"}) {
      const std::string amc = std::string(":FULLY-SPECIFIED\n") + unit + "\n1\nroot " + value +
                              " " + value + " " + value + " " + value + " " + value + " " + value +
                              "\nupper " + value + " " + value + " " + value + "\nlower " + value +
                              "\n";
      SCOPED_TRACE(std::string(unit) + " " + value);
      const Motion motion = parse_amc(amc, "in.amc", skeleton);
      for (bool degrees : {true, false}) {
        const std::string text = format_amc(motion, skeleton, degrees);
        EXPECT_EQ(text.find("inf"), std::string::npos) << text;
        const Motion again = parse_amc(text, "out.amc", skeleton);
        for (std::size_t i = 0; i < motion.channels.size(); ++i)
          EXPECT_NEAR(again.channels[i], motion.channels[i],
                      1e-15 * std::max(1.0, std::abs(motion.channels[i])));
      }
    }
  }
  // Beyond what the reader takes: a clear error, not a file it would then refuse.
  EXPECT_THROW(
      parse_amc(":FULLY-SPECIFIED\n:RADIANS\n1\nroot 0 0 0 1e300 0 0\n", "in.amc", skeleton),
      InputError);
}

TEST(AmcWriter, DegreesKeepTheInputsDigits) {
  const Skeleton skeleton = parse_asf(arm_asf, "arm.asf");
  const std::string amc =
      ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 7.46593 15.9937 -36.7321 7.11356 1.31487 -3.66776\n"
      "upper 6.33626e-015 -38.7688 17.4551\nlower 56.1989\n";
  const Motion motion = parse_amc(amc, "in.amc", skeleton);
  const std::string text = format_amc(motion, skeleton);
  EXPECT_NE(text.find("\nroot 7.46593 15.9937 -36.7321 7.11356 1.31487 -3.66776\n"
                      "upper 6.33626e-15 -38.7688 17.4551\nlower 56.1989\n"),
            std::string::npos)
      << text;
  EXPECT_EQ(parse_amc(text, "out.amc", skeleton).channels, motion.channels);
}

// Digits::computed drops a computation's rounding, and only that (number_format.h).
TEST(NumberFormat, ComputedDigitsDropRoundingNoise) {
  const auto number = [](double value, Digits digits) {
    std::string out;
    append_number(out, value, digits);
    return out;
  };
  const auto degrees = [](double radians, Digits digits) {
    std::string out;
    append_degrees(out, radians, digits);
    return out;
  };
  const double lerped = std::nextafter(23.50285, 100.0);  // one ulp off, as lerp leaves it
  EXPECT_EQ(number(lerped, Digits::exact), "23.502850000000002");
  EXPECT_EQ(number(lerped, Digits::computed), "23.50285");
  EXPECT_EQ(number(0.1 + 0.2, Digits::computed), "0.3");
  EXPECT_EQ(number(std::nextafter(std::nextafter(0.5, 1.0), 1.0), Digits::computed), "0.5");
  // Three ulps off is more than rounding: kept.
  double three = 0.5;
  for (int i = 0; i < 3; ++i) three = std::nextafter(three, 1.0);
  EXPECT_EQ(number(three, Digits::computed), number(three, Digits::exact));
  // Values with no short decimal near them keep their digits.
  for (double value : {pi, 1.0 / 3.0, -2.0 / 7.0, 1e-300, 123456.789012345})
    EXPECT_EQ(std::stod(number(value, Digits::computed)), value) << value;
  // An angle a slerp left 2.8e-16 rad off (the sample walk): the decimal it was.
  const double slerped = 0.2496165 * pi / 180 + 2.8e-16;
  EXPECT_NE(degrees(slerped, Digits::exact), "0.2496165");
  EXPECT_EQ(degrees(slerped, Digits::computed), "0.2496165");
  EXPECT_EQ(degrees(7.11356 * (pi / 180), Digits::computed), "7.11356");
}

// `warp` writes no noise digits: on the sample at --speed 1.5 every value has at most 12
// significant digits (lerped ones 7, slerped angles the rest); before, thousands had 16 or
// 17: 0.5000000000000002, 1.4263795000000004, 2.8100529999992 (for 2.810053 degrees).
TEST(WarpCommand, WritesNoNoiseDigits) {
  const std::string dir = test::make_temp_dir();
  const std::string out = dir + "/out.amc";
  ASSERT_EQ(test::run_kinema("warp " + quoted(test::sample_asf) + " " + quoted(test::sample_amc) +
                             " --speed 1.5 -o " + quoted(out))
                .status,
            0);
  const std::string text = test::read_text(out);
  int noisy = 0;
  std::string example;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t end = std::min(text.find_first_of(" \n", i), text.size());
    const std::string token = text.substr(i, end - i);
    i = end + 1;
    if (token.find_first_not_of("-.0123456789") != std::string::npos) continue;  // not a number
    std::string digits;
    for (char c : token)
      if (c >= '0' && c <= '9' && !(digits.empty() && c == '0')) digits += c;
    if (digits.size() > 13) {
      ++noisy;
      example = token;
    }
  }
  EXPECT_EQ(noisy, 0) << "e.g. " << example;
  // And what is written is the warped motion, to within the rounding dropped.
  const Skeleton skeleton = read_asf(test::sample_asf);
  const Motion motion = read_amc(test::sample_amc, skeleton);
  const Motion written = read_amc(out, skeleton);
  const Motion warped = warp_motion(skeleton, motion, speed_warp(motion, 1.5));
  ASSERT_EQ(written.channels.size(), warped.channels.size());
  for (std::size_t c = 0; c < warped.channels.size(); ++c)
    ASSERT_NEAR(written.channels[c], warped.channels[c], 1e-12) << c;
  std::filesystem::remove_all(dir);
}

TEST(AmcWriter, ReplacesAtomicallyAndReportsUnwritablePaths) {
  const ArmFiles files = arm_files(3);
  const std::string target = files.dir + "/out.amc";
  test::write_text(target, "old contents");
  write_amc(target, files.motion, files.skeleton);
  EXPECT_EQ(read_amc(target, files.skeleton).frame_count(), 3);
  // Nothing but the three files: no temporary left behind.
  int count = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(files.dir)) ++count;
  EXPECT_EQ(count, 3);
  // A missing directory is made; a path through a regular file cannot be.
  write_amc(files.dir + "/new/dir/out.amc", files.motion, files.skeleton);
  EXPECT_EQ(read_amc(files.dir + "/new/dir/out.amc", files.skeleton).frame_count(), 3);
  EXPECT_THROW(write_amc(target + "/out.amc", files.motion, files.skeleton), InputError);
  std::filesystem::remove_all(files.dir);
}

// ---------------------------------------------------------------------------------------------
// kinema warp

TEST(WarpCommand, FrameCountsOfTheWrittenMotion) {
  const ArmFiles files = arm_files(400);
  const std::string out = files.dir + "/out.amc";
  const std::string base =
      "warp " + quoted(files.asf) + " " + quoted(files.amc) + " -o " + quoted(out);
  struct Case {
    const char* options;
    int frames;
  };
  for (const Case& c : {Case{"--map 328:300", 372}, Case{"--map 150:160", 410},
                        Case{"--map 100:90,328:300", 372}, Case{"--speed 2", 200},
                        Case{"--speed 0.5", 799}, Case{"--fps 60", 200}, Case{"--fps 240", 799},
                        Case{"--fps-in 60 --fps 30", 200}, Case{"--fps 30 --fps-in 240", 50}}) {
    SCOPED_TRACE(c.options);
    std::filesystem::remove(out);
    const test::RunResult run = test::run_kinema(base + " " + c.options);
    ASSERT_EQ(run.status, 0) << run.err;
    const Motion warped = read_amc(out, files.skeleton);
    EXPECT_EQ(warped.frame_count(), c.frames);
    EXPECT_EQ(warped.first_frame, 1);
  }
  std::filesystem::remove_all(files.dir);
}

// `warp --fps 30` records the rate in the AMC it writes (a comment), so that info and
// render take that file at 30 frames per second; --fps-in still overrides it.
TEST(WarpCommand, WrittenRateIsReadBackByInfoAndRender) {
  const ArmFiles files = arm_files(400);  // at 120 frames/s: 399 / 120 = 3.325 s
  const std::string out = files.dir + "/at30.amc";
  const std::string clip = quoted(files.asf) + " " + quoted(out);
  ASSERT_EQ(test::run_kinema("warp " + quoted(files.asf) + " " + quoted(files.amc) +
                             " --fps 30 -o " + quoted(out))
                .status,
            0);
  EXPECT_NE(test::read_text(out).find("\n# kinema: frames-per-second 30\n"), std::string::npos);
  const test::RunResult info = test::run_kinema("info " + clip);
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_NE(info.out.find("frames   100 (1 to 100)"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("fps      30\n"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("duration 3.300 s"), std::string::npos) << info.out;
  EXPECT_NE(test::run_kinema("info " + clip + " --fps-in 60").out.find("fps      60\n"),
            std::string::npos);
  // render --fps 15 of the 30 fps file: floor(99 · 15 / 30) + 1 = 50 frames (13 if it were
  // taken at 120); with --fps-in 60, floor(99 · 15 / 60) + 1 = 25.
  for (const auto& [options, frames] :
       {std::pair<std::string, int>{"--fps 15", 50}, {"--fps-in 60 --fps 15", 25}}) {
    SCOPED_TRACE(options);
    const std::string dir = files.dir + "/r" + std::to_string(frames);
    const test::RunResult render =
        test::run_kinema("render " + clip + " " + options + " --size 16x12 --no-ground -q -o " +
                         quoted(dir + "/f_%03d.png"));
    ASSERT_EQ(render.status, 0) << render.err;
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), frames);
  }
  // Written again (a speed warp keeps the rate), the rate stays recorded.
  ASSERT_EQ(
      test::run_kinema("warp " + clip + " --speed 2 -o " + quoted(files.dir + "/fast.amc")).status,
      0);
  EXPECT_EQ(read_amc(files.dir + "/fast.amc", files.skeleton).frames_per_second, 30.0);
  std::filesystem::remove_all(files.dir);
}

TEST(WarpCommand, BadWarpsExitWithStatus2AndOneLine) {
  const ArmFiles files = arm_files(400);
  const std::string out = files.dir + "/out.amc";
  const std::string base =
      "warp " + quoted(files.asf) + " " + quoted(files.amc) + " -o " + quoted(out);
  for (const char* options :
       {"--map 200:150,100:180", "--map 100:180,200:150", "--map 1:5", "--map 500:480", "--map abc",
        "--map 10", "--speed 0", "--speed=-1", "--speed -2", "--speed nan", "--speed abc",
        "--fps 0", "--fps=-30", "--fps-in 0 --fps 30", "", "--speed 2 --map 328:300",
        "--speed 2 --fps 60"}) {
    SCOPED_TRACE(options);
    const test::RunResult run = test::run_kinema(base + " " + options);
    EXPECT_EQ(run.status, 2) << run.err;
    EXPECT_FALSE(run.err.empty());
    EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;  // exactly one line
    EXPECT_FALSE(std::filesystem::exists(out));
  }
  // Missing -o, and a missing input file.
  EXPECT_EQ(
      test::run_kinema("warp " + quoted(files.asf) + " " + quoted(files.amc) + " --speed 2").status,
      2);
  EXPECT_EQ(test::run_kinema("warp " + quoted(files.asf) + " " + quoted(files.dir + "/none.amc") +
                             " -o " + quoted(out) + " --speed 2")
                .status,
            2);
  std::filesystem::remove_all(files.dir);
}

TEST(WarpCommand, IdentityWarpsReproduceTheInput) {
  const ArmFiles files = arm_files(120);
  const Motion input = read_amc(files.amc, files.skeleton);
  const std::string out = files.dir + "/out.amc";
  const std::string base =
      "warp " + quoted(files.asf) + " " + quoted(files.amc) + " -o " + quoted(out);
  for (const char* options :
       {"--speed 1 --radians", "--map 1:1,50:50,100:100 --radians", "--fps 120 --radians"}) {
    SCOPED_TRACE(options);
    const test::RunResult run = test::run_kinema(base + " " + options);
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(read_amc(out, files.skeleton).channels, input.channels);  // bit for bit
  }
  // In degrees too: the writer picks the decimals that read back to the same radians.
  ASSERT_EQ(test::run_kinema(base + " --speed 1").status, 0);
  EXPECT_EQ(read_amc(out, files.skeleton).channels, input.channels);
  std::filesystem::remove_all(files.dir);
}

TEST(WarpCommand, HelpDescribesTheOptions) {
  const test::RunResult run = test::run_kinema("warp --help");
  EXPECT_EQ(run.status, 0);
  for (const char* option : {"--map", "--speed", "--fps", "--fps-in", "--output", "--radians"})
    EXPECT_NE(run.out.find(option), std::string::npos) << option << "\n" << run.out;
}

// Round trip on real data made sparse (every 20th frame of a CMU walk, so neighbours are far
// apart): the file `kinema warp` writes, read back, gives the library's in-memory poses.
TEST(WarpCommand, WrittenMotionReReadGivesTheInMemoryPoses) {
  KINEMA_REQUIRE_SHARED();
  const Skeleton skeleton = read_asf(test::shared_path("mocap/cmu/07-walk.asf"));
  const Motion dense = read_amc(test::shared_path("mocap/cmu/07_05-walk.amc"), skeleton);
  Motion sparse;
  sparse.channel_count = dense.channel_count;
  sparse.first_frame = dense.first_frame;
  for (int f = 0; f < dense.frame_count(); f += 20)
    sparse.channels.insert(sparse.channels.end(), dense.frame(f).begin(), dense.frame(f).end());

  const std::string dir = test::make_temp_dir();
  const std::string sparse_path = dir + "/sparse.amc", out = dir + "/warped.amc";
  write_amc(sparse_path, sparse, skeleton, /*degrees=*/false);
  const Motion sparse_read = read_amc(sparse_path, skeleton);
  ASSERT_EQ(sparse_read.channels, sparse.channels);

  const std::vector<WarpPin> pins{{5, 12}, {15, 20}};
  struct Case {
    std::string options;
    WarpCurve curve;
  };
  for (const Case& c : {Case{"--speed 0.15", speed_warp(sparse, 0.15)},
                        Case{"--map 5:12,15:20", map_warp(sparse, pins)}}) {
    SCOPED_TRACE(c.options);
    const test::RunResult run =
        test::run_kinema("warp " + quoted(test::shared_path("mocap/cmu/07-walk.asf")) + " " +
                         quoted(sparse_path) + " -o " + quoted(out) + " " + c.options);
    ASSERT_EQ(run.status, 0) << run.err;
    const Motion in_memory = warp_motion(skeleton, sparse, c.curve);
    const Motion from_file = read_amc(out, skeleton);
    ASSERT_EQ(from_file.frame_count(), in_memory.frame_count());
    const Poses expected = forward_kinematics(skeleton, in_memory);
    const Poses got = forward_kinematics(skeleton, from_file);
    double worst = 0;
    for (std::size_t n = 0; n < expected.tip.size(); ++n)
      worst = std::max(worst, (got.tip[n] - expected.tip[n]).norm());
    EXPECT_LT(worst, 1e-6);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace kinema
