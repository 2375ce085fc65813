// The renderer (kinema/render/): pixels from simple scenes, the figure of a real clip, and
// `kinema render` / `kinema diff` from the command line.
#include <OpenImageIO/imagebuf.h>
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <set>

#include "framebuffer.h"  // src/render: the renderer's own framebuffers
#include "gl.h"
#include "kinema/base/error.h"
#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/oiio/image_oiio.h"
#include "kinema/render/clip_view.h"
#include "kinema/render/renderer.h"
#include "shader.h"  // src/render: the renderer's own shader programs
#include "support/render_support.h"
#include "support/test_support.h"

namespace kinema::render {
namespace {
namespace fs = std::filesystem;

using test::Box;
using test::figure_box;
using test::Hue;
using test::sample_amc;
using test::sample_asf;

using test::renderer;

const std::uint8_t* pixel(const Pixels& p, int x, int y) {
  return p.rgba.data() + (std::size_t(y) * p.width + x) * 4;
}

Scene capsule_scene(Color color, float opacity = 1.0f) {
  Scene scene;
  scene.width = 64;
  scene.height = 48;
  scene.background = parse_color("#808080");
  scene.camera.eye = {0, 0, 5};
  scene.camera.target = {0, 0, 0};
  Figure figure;
  figure.opacity = opacity;
  figure.capsules.push_back({{-1, 0, 0}, {1, 0, 0}, 0.4f, color});
  scene.figures.push_back(figure);
  return scene;
}

TEST(Renderer, UsesLlvmpipeOnTheBackendAskedForAtOneSample) {
  EXPECT_NE(renderer().gl_renderer().find("llvmpipe"), std::string::npos)
      << renderer().gl_renderer();
  const GlBackend asked = test::gl_backend();
  const GlBackend got = renderer().gl_info().backend;
  EXPECT_EQ(got, asked == GlBackend::automatic ? built_gl_backends().front() : asked)
      << renderer().gl_info().summary();
  EXPECT_EQ(renderer().samples(), 1);  // edges are anti-aliased in the shaders
}

TEST(Renderer, ShaderErrorsNameTheFileAndGiveTheDriversLog) {
  Scene tiny;
  tiny.width = tiny.height = 8;
  renderer().render(tiny);  // leaves the renderer's context current
  const char* vertex = "#version 330 core\nvoid main() { gl_Position = vec4(0.0); }\n";
  const char* fragment_ok = "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n";
  try {
    ShaderProgram("broken.vert.glsl", "#version 330 core\nvoid main() { undeclared = 1; }\n",
                  "ok.frag.glsl", fragment_ok);
    ADD_FAILURE() << "a broken shader compiled";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("shaders/broken.vert.glsl: compile error:\n", 0), 0u) << message;
    EXPECT_NE(message.find("undeclared"), std::string::npos) << "no driver log: " << message;
  }
  try {
    // Compiles, but a stage without main() cannot be linked.
    ShaderProgram("a.vert.glsl", vertex, "b.frag.glsl",
                  "#version 330 core\nout vec4 c;\nvoid shade() { c = vec4(1.0); }\n");
    ADD_FAILURE() << "a mismatched program linked";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(
        std::string(e.what()).rfind("shaders/a.vert.glsl + shaders/b.frag.glsl: link error", 0), 0u)
        << e.what();
  }
  EXPECT_NO_THROW(ShaderProgram("a.vert.glsl", vertex, "ok.frag.glsl", fragment_ok));
}

TEST(Renderer, BackgroundRoundTripsThroughSrgb) {
  Scene scene;
  scene.width = 17;
  scene.height = 9;
  scene.background = parse_color("#80c020");
  const Pixels p = renderer().render(scene);
  ASSERT_EQ(p.width, 17);
  ASSERT_EQ(p.height, 9);
  for (int y : {0, 8}) {
    for (int x : {0, 16}) {
      EXPECT_NEAR(pixel(p, x, y)[0], 0x80, 1);
      EXPECT_NEAR(pixel(p, x, y)[1], 0xc0, 1);
      EXPECT_NEAR(pixel(p, x, y)[2], 0x20, 1);
      EXPECT_EQ(pixel(p, x, y)[3], 255);
    }
  }
}

TEST(Renderer, CapsuleCoversTheCentreInItsColour) {
  const Pixels p = renderer().render(capsule_scene(parse_color("#e02020")));
  const std::uint8_t* centre = pixel(p, 32, 24);
  EXPECT_GT(centre[0], 2 * centre[1]);  // red, shaded
  EXPECT_GT(centre[0], 2 * centre[2]);
  const std::uint8_t* corner = pixel(p, 1, 1);
  EXPECT_NEAR(corner[0], 128, 1);  // background
  EXPECT_NEAR(corner[1], 128, 1);
}

// Solid figures are drawn in one pass, each capsule's partly covered pixels blended over what
// is there, so the capsules are sorted back to front: the order they come in must not
// matter. Two bars crossing, the red one in front: its edge is blended over the blue one
// whichever comes first (unsorted, the blue one drawn second left the background showing
// through the red one's edge where they cross).
TEST(Renderer, CapsulesInAnyOrderGiveTheSamePicture) {
  Scene scene = capsule_scene(parse_color("#c03020"));
  scene.width = 96;
  scene.height = 72;
  Figure& figure = scene.figures[0];
  figure.capsules[0] = {{-1.5f, -1, 0.5f}, {1.5f, 1, 0.5f}, 0.25f, parse_color("#c03020")};
  figure.capsules.push_back({{-1.5f, 1, -0.5f}, {1.5f, -1, -0.5f}, 0.25f, parse_color("#2040c0")});
  const Pixels red_first = renderer().render(scene);
  std::reverse(figure.capsules.begin(), figure.capsules.end());
  const Pixels blue_first = renderer().render(scene);
  EXPECT_EQ(red_first.rgba, blue_first.rgba);
  const std::uint8_t* centre = pixel(red_first, 48, 36);
  EXPECT_GT(centre[0], centre[2] + 60) << "the nearer, red bar is in front where they cross";

  // The same for a whole figure of a real clip.
  const Skeleton skeleton = read_asf(sample_asf);
  const Motion motion = read_amc(sample_amc, skeleton);
  ClipOptions options;
  options.width = 320;
  options.height = 240;
  const ClipView clip = ClipView::analyse(skeleton, motion, options);
  for (int f : {0, 150, 300}) {
    Scene frame = clip.scene(f);
    const Pixels as_given = renderer().render(frame);
    for (Figure& each : frame.figures) std::reverse(each.capsules.begin(), each.capsules.end());
    EXPECT_EQ(as_given.rgba, renderer().render(frame).rgba) << "frame " << f;
  }
}

TEST(Renderer, RowsAreTopFirst) {
  // A capsule above the centre shows in the upper half of the image.
  Scene scene = capsule_scene(parse_color("#ffffff"));
  scene.figures[0].capsules[0].start.y() = 1.2f;
  scene.figures[0].capsules[0].end.y() = 1.2f;
  const Pixels p = renderer().render(scene);
  int top = 0, bottom = 0;
  for (int y = 0; y < p.height; ++y) {
    if (pixel(p, 32, y)[0] > 160) (y < p.height / 2 ? top : bottom)++;
  }
  EXPECT_GT(top, 0);
  EXPECT_EQ(bottom, 0);
}

TEST(Renderer, TransparentBackgroundHasZeroAlpha) {
  Scene scene = capsule_scene(parse_color("#2f6fd6"));
  scene.transparent = true;
  const Pixels p = renderer().render(scene);
  EXPECT_EQ(pixel(p, 1, 1)[3], 0);
  EXPECT_EQ(pixel(p, 32, 24)[3], 255);
}

TEST(Renderer, GhostBlendsOverTheBackground) {
  const Pixels solid = renderer().render(capsule_scene(parse_color("#ffffff")));
  const Pixels ghost = renderer().render(capsule_scene(parse_color("#ffffff"), 0.4f));
  const int s = pixel(solid, 32, 24)[0], g = pixel(ghost, 32, 24)[0];
  EXPECT_GT(g, 130);     // lighter than the grey background
  EXPECT_LT(g, s - 10);  // but not as light as the solid figure
}

TEST(Renderer, LinesAreDrawnInPixels) {
  Scene scene;
  scene.width = 40;
  scene.height = 30;
  scene.background = parse_color("#000000");
  scene.lines.push_back({{{5, 10}, {35, 10}}, parse_color("#ffffff"), 2.0f});
  const Pixels p = renderer().render(scene);
  EXPECT_GT(pixel(p, 20, 10)[0], 200);
  EXPECT_LT(pixel(p, 20, 20)[0], 5);
}

TEST(Renderer, FramebuffersReadBackWhatWasDrawn) {
  renderer().render(capsule_scene(parse_color("#e02020")));  // its context is current
  Framebuffers framebuffers;
  framebuffers.begin(300, 200);
  gl::ClearColor(0.0f, 1.0f, 0.0f, 1.0f);
  gl::Clear(GL_COLOR_BUFFER_BIT);
  std::vector<std::uint8_t> rgba;
  framebuffers.read(rgba);
  ASSERT_EQ(rgba.size(), 300u * 200 * 4);
  EXPECT_EQ(std::count(rgba.begin(), rgba.end(), 255), 2 * 300 * 200);  // green, opaque
  // The renderer's own framebuffer is untouched by another one.
  const Pixels p = renderer().render(capsule_scene(parse_color("#e02020")));
  EXPECT_NEAR(pixel(p, 1, 1)[0], 128, 1);
}

TEST(Renderer, RejectsSizesOutOfRange) {
  Scene scene;
  scene.width = 0;
  EXPECT_THROW(renderer().render(scene), InputError);
  scene.width = Renderer::max_size + 1;
  scene.height = 10;
  EXPECT_THROW(renderer().render(scene), InputError);
}

TEST(Colors, NamesAndHex) {
  EXPECT_EQ(parse_color("#ff8000"), (Color{1.0f, 128 / 255.0f, 0.0f}));
  EXPECT_EQ(parse_color("#FFF"), (Color{1, 1, 1}));
  EXPECT_EQ(parse_color("White"), (Color{1, 1, 1}));
  EXPECT_THROW(parse_color("#12345"), InputError);
  EXPECT_THROW(parse_color("not-a-colour"), InputError);
  EXPECT_THROW(parse_color("#gg0000"), InputError);
}

TEST(ClipView, SampleFigureShowsThreeSidesAndStaysInFrame) {
  const Skeleton skeleton = read_asf(sample_asf);
  const Motion motion = read_amc(sample_amc, skeleton);
  for (CameraMode mode : {CameraMode::follow, CameraMode::fixed}) {
    ClipOptions options;
    options.width = 320;
    options.height = 240;
    options.camera.mode = mode;
    const ClipView clip = ClipView::analyse(skeleton, motion, options);
    EXPECT_EQ(clip.up(), Eigen::Vector3d::UnitY());
    for (int f = 0; f < clip.frame_count(); f += 60) {
      const Pixels p = renderer().render(clip.scene(f));
      const Box box = figure_box(p);
      EXPECT_GT(box.of(Hue::blue), 150) << "left side, frame " << f;
      EXPECT_GT(box.of(Hue::orange), 150) << "right side, frame " << f;
      EXPECT_GT(box.of(Hue::grey), 100) << "centre line, frame " << f;
      // Inside the picture, not touching an edge.
      EXPECT_GT(box.x0, 2);
      EXPECT_GT(box.y0, 2);
      EXPECT_LT(box.x1, p.width - 3);
      EXPECT_LT(box.y1, p.height - 3);
      if (mode == CameraMode::follow) {
        // The follow camera keeps the figure near the middle and fills most of the height.
        const double cx = 0.5 * (box.x0 + box.x1) / p.width;
        EXPECT_NEAR(cx, 0.5, 0.15) << "frame " << f;
        EXPECT_GT(box.y1 - box.y0, p.height / 2) << "frame " << f;
      }
    }
  }
}

TEST(ClipView, UpAxisFollowsTheData) {
  EXPECT_EQ(detect_up_axis(read_asf(sample_asf)), Axis::y);
  // A figure that stands along Z: legs down -Z, a spine up +Z.
  const Skeleton z_up = parse_asf(
      ":version 1.10\n:name z\n:units\n  length 1\n  angle deg\n:root\n  order TX TY TZ RX RY RZ\n"
      "  axis XYZ\n  position 0 0 0\n  orientation 0 0 0\n:bonedata\n"
      "  begin\n    id 1\n    name lleg\n    direction 0 0 -1\n    length 9\n    axis 0 0 0 XYZ\n  "
      "end\n"
      "  begin\n    id 2\n    name spine\n    direction 0 0 1\n    length 8\n    axis 0 0 0 XYZ\n  "
      "end\n"
      ":hierarchy\n  begin\n    root lleg spine\n  end\n",
      "z_up.asf");
  EXPECT_EQ(detect_up_axis(z_up), Axis::z);
}

TEST(ClipView, FloorIsUnderTheFeet) {
  const Skeleton skeleton = read_asf(sample_asf);
  const Motion motion = read_amc(sample_amc, skeleton);
  const ClipView clip = ClipView::analyse(skeleton, motion, {});
  // The lowest surface of the figure in any frame touches the floor.
  double lowest = 1e300;
  for (int f = 0; f < clip.frame_count(); ++f) {
    for (const Capsule& c : clip.figure(f, {}).capsules) {
      lowest = std::min({lowest, double(c.start.y() - c.radius), double(c.end.y() - c.radius)});
    }
    EXPECT_LE(clip.ground_height(f), lowest + 1e-6);
  }
  EXPECT_NEAR(clip.ground_height(0), lowest, 0.05 * clip.figure_height());
}

TEST(ClipView, FollowCameraIsSmooth) {
  const Skeleton skeleton = read_asf(sample_asf);
  const Motion motion = read_amc(sample_amc, skeleton);
  const ClipView clip = ClipView::analyse(skeleton, motion, {});
  // Frame-to-frame the target moves smoothly: its acceleration stays far below that of
  // the root, which sways and bobs with every step.
  double target_jerk = 0, root_jerk = 0;
  for (int f = 1; f + 1 < clip.frame_count(); ++f) {
    const auto t = [&](int g) { return clip.camera(g).target; };
    const auto r = [&](int g) { return clip.pose(g).tip[0]; };
    target_jerk = std::max(target_jerk, (t(f + 1) - 2 * t(f) + t(f - 1)).norm());
    root_jerk = std::max(root_jerk, (r(f + 1) - 2 * r(f) + r(f - 1)).norm());
  }
  EXPECT_LT(target_jerk, 0.2 * root_jerk);
}

TEST(ClipView, PoseOfAFrameIsItsForwardKinematics) {
  const Skeleton skeleton = read_asf(sample_asf);
  const Motion motion = read_amc(sample_amc, skeleton);
  const ClipView clip = ClipView::analyse(skeleton, motion, {});
  const Poses all = forward_kinematics(skeleton, motion);
  for (int f : {0, 123, clip.frame_count() - 1}) {
    const Pose pose = clip.pose(f);
    EXPECT_TRUE(std::equal(pose.tip.begin(), pose.tip.end(), all.tips(f).begin())) << f;
    EXPECT_TRUE(std::equal(pose.start.begin(), pose.start.end(), all.starts(f).begin())) << f;
  }
}

// A long motion (issue 11: a 20 MB AMC took 11.5 GB, some 4.2 KB a frame) is analysed in
// bounded time and keeps a few bytes a frame, not every bone's pose.
TEST(ClipView, LongMotionIsQuickAndSmall) {
  const Skeleton skeleton = read_asf(sample_asf);
  const Motion sample = read_amc(sample_amc, skeleton);
  Motion motion = sample;
  // Fewer under sanitizers, which make forward kinematics some 50 times slower.
  const int frames = test::time_limit_scale > 1 ? 20000 : 200000;
  motion.channels.clear();
  motion.channels.reserve(std::size_t(frames) * std::size_t(motion.channel_count));
  for (int f = 0; f < frames; ++f) {
    const auto row = sample.frame(f % 40);  // a stride, repeated: the root jumps back
    motion.channels.insert(motion.channels.end(), row.begin(), row.end());
  }
  for (CameraMode mode : {CameraMode::follow, CameraMode::fixed}) {
    ClipOptions options;
    options.camera.mode = mode;
    // Processor time, not wall time: the machines running the tests are shared.
    const std::clock_t start = std::clock();
    const ClipView clip = ClipView::analyse(skeleton, motion, options);
    const double seconds = double(std::clock() - start) / CLOCKS_PER_SEC;
    ASSERT_EQ(clip.frame_count(), frames);
    std::printf("%d frames, %s camera: analysed in %.2f s of processor time, %zu bytes kept\n",
                frames, mode == CameraMode::follow ? "follow" : "fixed", seconds,
                clip.summary_bytes());
    // Forward kinematics (some 370k frames/s) in three passes for the follow camera, seven
    // for the fixed one (its fit is refined twice); before, 0.75 GB of poses.
    EXPECT_LT(seconds, (mode == CameraMode::follow ? 3.0 : 8.0) * test::time_limit_scale)
        << frames << " frames";
    // The floor's height and the camera's target: 32 bytes a frame.
    EXPECT_LE(clip.summary_bytes(), 32u * frames);
    const Scene scene = clip.scene(frames - 1);
    EXPECT_EQ(scene.figures.size(), 1u);
    EXPECT_TRUE(scene.camera.eye.allFinite());
  }
}

// --- the command line --------------------------------------------------------------------

std::set<std::string> files_in(const std::string& dir) {
  std::set<std::string> names;
  if (!fs::exists(dir)) return names;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    names.insert(fs::relative(entry.path(), dir).string());
  }
  return names;
}

// Runs kinema with DISPLAY unset, in `dir`.
test::RunResult render_in(const std::string& dir, const std::string& arguments) {
  return test::run_kinema("render '" + sample_asf + "' '" + sample_amc + "' " + arguments, dir);
}

class RenderCli : public ::testing::Test {
 protected:
  void SetUp() override {
    unsetenv("DISPLAY");  // inherited by the kinema child processes
    dir_ = test::make_temp_dir();
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir_;
};

TEST_F(RenderCli, FrameRangeWithStepGivesExactlyThoseFiles) {
  const auto r = render_in(dir_, "--size 160x120 --frames 10:20:5 -o 'out/walk_%05d.png'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(files_in(dir_), (std::set<std::string>{"out", "out/walk_00010.png",
                                                   "out/walk_00015.png", "out/walk_00020.png"}));
  // Not a terminal: no progress line, just the summary.
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("wrote 3 frames"), std::string::npos) << r.err;
  const OIIO::ImageBuf image = read_image(dir_ + "/out/walk_00015.png");
  EXPECT_EQ(image.spec().width, 160);
  EXPECT_EQ(image.spec().height, 120);
  EXPECT_EQ(image.nchannels(), 3);
}

TEST_F(RenderCli, PatternsSizesAndTransparency) {
  ASSERT_EQ(render_in(dir_, "--size 33x21 --frames 7:9 -o 'f%d.png' -q").status, 0);
  ASSERT_EQ(render_in(dir_, "--size 50x40 --frames 396 -o still.png --transparent -q").status, 0);
  ASSERT_EQ(render_in(dir_, "--size 40x30 --frames 1:3:2 -o 'tif/a_%03d.tif' -q").status, 0);
  EXPECT_EQ(files_in(dir_), (std::set<std::string>{"f7.png", "f8.png", "f9.png", "still.png", "tif",
                                                   "tif/a_001.tif", "tif/a_003.tif"}));
  const OIIO::ImageBuf f8 = read_image(dir_ + "/f8.png");
  EXPECT_EQ(f8.spec().width, 33);
  EXPECT_EQ(f8.spec().height, 21);
  const OIIO::ImageBuf still = read_image(dir_ + "/still.png");
  EXPECT_EQ(still.nchannels(), 4);
  float corner[4];
  still.getpixel(0, 0, corner, 4);
  EXPECT_EQ(corner[3], 0.0f);
}

TEST_F(RenderCli, WarpsRenderTheRetimedMotion) {
  // 396 frames: twice as fast is 198, at 30 fps 99; --map 300:200 ends 100 frames early.
  ASSERT_EQ(render_in(dir_, "--size 32x24 --speed 2 --frames 197: -o 's/%d.png' -q").status, 0);
  ASSERT_EQ(render_in(dir_, "--size 32x24 --fps 30 --frames 98: -o 'f/%d.png' -q").status, 0);
  ASSERT_EQ(render_in(dir_, "--size 32x24 --map 300:200 --frames 296: -o 'm/%d.png' -q").status, 0);
  EXPECT_EQ(files_in(dir_), (std::set<std::string>{"s", "s/197.png", "s/198.png", "f", "f/98.png",
                                                   "f/99.png", "m", "m/296.png"}));
  // The warped frame is the original's pose at the mapped time: frame 198 at double speed
  // shows old frame 395, not old frame 198.
  ASSERT_EQ(render_in(dir_, "--size 64x48 --frames 395 -o old395.png -q").status, 0);
  ASSERT_EQ(render_in(dir_, "--size 64x48 --frames 198 -o old198.png -q").status, 0);
  ASSERT_EQ(render_in(dir_, "--size 64x48 --speed 2 --frames 198 -o new198.png -q").status, 0);
  const auto warped = read_image(dir_ + "/new198.png");
  CompareThresholds exact;
  exact.fail = 0.02;
  exact.fail_percent = 0.05;
  EXPECT_FALSE(compare_images(warped, read_image(dir_ + "/old198.png"), exact).passed);
  // Not bit-identical: the follow camera's path and floor belong to the shorter motion.
  CompareThresholds loose = exact;
  loose.fail_percent = 5;
  EXPECT_TRUE(compare_images(warped, read_image(dir_ + "/old395.png"), loose).passed);
  EXPECT_EQ(render_in(dir_, "--speed 0 -o z.png").status, 2);
  EXPECT_EQ(render_in(dir_, "--speed 2 --fps 30 -o z.png").status, 2);
}

TEST_F(RenderCli, HugeStepGivesTheFirstFrameOnly) {
  ASSERT_EQ(render_in(dir_, "--size 32x24 --frames 1:396:2147483647 -o '%d.png' -q").status, 0);
  EXPECT_EQ(files_in(dir_), (std::set<std::string>{"1.png"}));
}

// Issue 11: the camera's and the floor's smoothing cost frames × frame rate, so that a
// high rate never finished (--fps 1e6) or took seconds for one frame (--fps-in 1e6).
TEST_F(RenderCli, HighFrameRatesRenderOneFrameQuickly) {
  // Processor time of the child, not wall time: the machines running the tests are shared.
  const auto children_seconds = [] {
    rusage usage{};
    getrusage(RUSAGE_CHILDREN, &usage);
    const auto seconds = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * t.tv_usec; };
    return seconds(usage.ru_utime) + seconds(usage.ru_stime);
  };
  // Before: 17.8 s for --fps 10000 (33,000 frames), 12 s for --fps-in 1e6. Rates above
  // 10000 are refused now (BadRequestsFailWithOneLineAndWriteNothing); these are the highest.
  for (const char* rate : {"--fps-in 10000", "--fps 10000", "--fps-in 10000 --fps 10000"}) {
    const double before = children_seconds();
    const auto r = render_in(dir_, std::string(rate) + " --size 64x48 --frames 1 -o x.png -q");
    const double seconds = children_seconds() - before;
    EXPECT_EQ(r.status, 0) << rate << ": " << r.err;
    // Mostly the process's start-up (some 260 shared libraries) and the one frame.
    EXPECT_LT(seconds, 4.0 * test::time_limit_scale) << rate;
    std::printf("%s: %.2f s of processor time\n", rate, seconds);
  }
}

// Issue 11: coordinates that single precision cannot draw rendered blank frames, exit 0.
TEST_F(RenderCli, FigureTooFarFromTheOriginIsAnError) {
  std::string amc = test::read_text(sample_amc);
  const std::size_t root = amc.find("\nroot ");
  ASSERT_NE(root, std::string::npos);
  amc.replace(root + 6, 8, "1e9");  // the first frame's tx, 0.000000, becomes 1e9
  test::write_text(dir_ + "/far.amc", amc);
  const auto r = test::run_kinema(
      "render '" + sample_asf + "' far.amc --size 64x48 --frames 1 -o x.png", dir_);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("too far to draw in single precision"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ + "/x.png"));
}

TEST_F(RenderCli, QuietPrintsNothing) {
  const auto r = render_in(dir_, "--size 32x32 --frames 1 -o a.png --quiet");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out, "");
}

TEST_F(RenderCli, BadRequestsFailWithOneLineAndWriteNothing) {
  test::write_text(dir_ + "/blocker", "a file where a directory should be");
  const char* cases[] = {
      "--frames 0:5",
      "--frames 390:400",
      "--frames 20:10",
      "--frames 1:10:0",
      "--frames abc",
      "--size 0x480",
      "--size 640x0",
      "--size 16385x480",
      "--size 640",
      "-o 'out/a_%05d.xyz'",
      "-o 'blocker/a_%05d.png'",
      "-o 'out/a_%s.png'",
      "-o out/no_field.png",
      "--background nocolour",
      "--camera orbit",
      "--azimuth nan",
      "--elevation nan",
      "--distance 0",
      "--fov inf",
      "--bone-radius nan",
      "--fps-in 1e300",
      "--speed 1e-6",
      // Numbers that used to wrap or imply unbounded work (issue 11).
      "--size 4294967376x60",
      "--size 64x4294967344",
      "-o 'out/a_%4294967298d.png'",
      "--frames 1:4294967297",
      "--frames 1:10:99999999999999999999",
      "--fps 1e6",
      "--fps-in 100001",
      "--speed 1e6",
      "--max-input-size 10K",
      "--max-input-size 0",
      "--max-input-size -1G",
  };
  for (const char* args : cases) {
    const std::string a = args;
    const auto r = render_in(dir_, a.find("--size") == std::string::npos ? a + " --size 64x48" : a);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    // "kinema: " for what is wrong in a file or with the output, "kinema render: " for an
    // option's value (cli/usage.h).
    EXPECT_TRUE(r.err.rfind("kinema: ", 0) == 0 || r.err.rfind("kinema render: ", 0) == 0)
        << args << ": " << r.err;
    EXPECT_EQ(files_in(dir_), (std::set<std::string>{"blocker"})) << args;
  }
}

TEST_F(RenderCli, RendersTheCmuWalkFromAnotherDirectory) {
  KINEMA_REQUIRE_SHARED();
  const std::string asf = test::shared_path("mocap/cmu/07-walk.asf");
  const std::string amc = test::shared_path("mocap/cmu/07_05-walk.amc");
  const auto r = test::run_kinema(
      "render '" + asf + "' '" + amc + "' --size 96x72 --frames 100:102 --label -o 'w_%04d.png'",
      dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(files_in(dir_), (std::set<std::string>{"w_0100.png", "w_0101.png", "w_0102.png"}));
}

TEST_F(RenderCli, DiffPassesFailsAndRejects) {
  ASSERT_EQ(render_in(dir_, "--size 80x60 --frames 1:2 -o 'f_%d.png' -q").status, 0);
  ASSERT_EQ(render_in(dir_, "--size 80x61 --frames 1 -o 'tall.png' -q").status, 0);
  const auto same = test::run_kinema("diff f_1.png f_1.png", dir_);
  EXPECT_EQ(same.status, 0) << same.err;
  EXPECT_NE(same.out.find("PASS"), std::string::npos);
  EXPECT_NE(same.out.find("Mean error"), std::string::npos);
  EXPECT_NE(same.out.find("RMS error"), std::string::npos);
  EXPECT_NE(same.out.find("Max error"), std::string::npos);
  const auto differ = test::run_kinema("diff f_1.png f_2.png --fail 0.02 -o d/diff.png", dir_);
  EXPECT_EQ(differ.status, 1) << differ.err;
  EXPECT_NE(differ.out.find("FAIL"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ + "/d/diff.png"));
  const auto lenient = test::run_kinema("diff f_1.png f_2.png --fail 0.02 --failpercent 50", dir_);
  EXPECT_EQ(lenient.status, 0) << lenient.out;
  EXPECT_EQ(test::run_kinema("diff f_1.png f_2.png --hardfail 0.01 --failpercent 50", dir_).status,
            1);
  const auto sizes = test::run_kinema("diff f_1.png tall.png", dir_);
  EXPECT_EQ(sizes.status, 2);
  EXPECT_NE(sizes.err.find("differ in size"), std::string::npos) << sizes.err;
  EXPECT_EQ(test::run_kinema("diff f_1.png missing.png", dir_).status, 2);
}

}  // namespace
}  // namespace kinema::render
