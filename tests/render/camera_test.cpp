// The camera (kinema/render/camera.h): the fixed camera's one target, views from any
// elevation including straight down, the view presets, the fit at any field of view, the
// orthographic projection, and the defaults the CLI shows.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "kinema/base/error.h"
#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/mocap/bvh/bvh.h"
#include "kinema/mocap/io/read_clip.h"
#include "kinema/render/clip_view.h"
#include "kinema/render/renderer.h"
#include "support/render_support.h"
#include "support/test_support.h"

namespace kinema::render {
namespace {

using test::Box;
using test::figure_box;
using test::Hue;

Renderer& renderer() {
  static Renderer instance(test::gl_backend());
  return instance;
}

const test::SampleClip& sample() { return test::sample_clip(); }

ClipView view_of(const CameraOptions& camera, int width = 320, int height = 240) {
  ClipOptions options;
  options.width = width;
  options.height = height;
  options.camera = camera;
  return ClipView::analyse(sample().skeleton, sample().motion, options);
}

// How much of the picture the figure fills: the larger of its box's width and height as a
// fraction of the picture's.
double fill(const Box& box, int width, int height) {
  return std::max(double(box.width()) / width, double(box.height()) / height);
}

// The figure is drawn, with both sides, inside the picture without touching an edge, and
// (the follow camera, which frames one instant, not the whole path) fills a good part of it.
void expect_framed(const ClipView& clip, int frame, const std::string& what) {
  const Pixels p = renderer().render(clip.scene(frame));
  const Box box = figure_box(p);
  EXPECT_GT(box.of(Hue::blue), 50) << what << ", frame " << frame;
  EXPECT_GT(box.of(Hue::orange), 50) << what << ", frame " << frame;
  EXPECT_GT(box.x0, 2) << what << ", frame " << frame;
  EXPECT_GT(box.y0, 2) << what << ", frame " << frame;
  EXPECT_LT(box.x1, p.width - 3) << what << ", frame " << frame;
  EXPECT_LT(box.y1, p.height - 3) << what << ", frame " << frame;
  if (clip.options().camera.mode == CameraMode::follow) {
    EXPECT_GT(fill(box, p.width, p.height), 0.35) << what << ", frame " << frame;
  }
}

TEST(Camera, FixedCameraHasOneTargetForEveryFrame) {
  CameraOptions camera;
  camera.mode = CameraMode::fixed;
  const ClipView clip = view_of(camera);
  const Camera first = clip.camera(0);
  for (int f = 1; f < clip.frame_count(); f += 37) {
    EXPECT_EQ(clip.camera(f).target, first.target) << "frame " << f;
    EXPECT_EQ(clip.camera(f).eye, first.eye) << "frame " << f;
  }
}

// Before, the shift that centres the fixed view was applied twice to every frame but the
// first: the figure sat off centre. Now the middle of its box over the clip is the middle
// of the picture.
TEST(Camera, FixedCameraCentresTheWholeMotion) {
  CameraOptions camera;
  camera.mode = CameraMode::fixed;
  const ClipView clip = view_of(camera);
  Box all;
  for (int f = 0; f < clip.frame_count(); f += 10) {
    const Box box = figure_box(renderer().render(clip.scene(f)));
    all.x0 = std::min(all.x0, box.x0), all.x1 = std::max(all.x1, box.x1);
    all.y0 = std::min(all.y0, box.y0), all.y1 = std::max(all.y1, box.y1);
  }
  EXPECT_NEAR(0.5 * (all.x0 + all.x1), 160.0, 8.0);
  EXPECT_NEAR(0.5 * (all.y0 + all.y1), 120.0, 8.0);
}

TEST(Camera, ScreenUpIsContinuousUpToStraightDown) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  for (double azimuth : {0.0, 30.0, 90.0, -135.0}) {
    const Eigen::Vector3d near_top = screen_up(up, azimuth, view_direction(up, azimuth, 89.9));
    const Eigen::Vector3d top = screen_up(up, azimuth, view_direction(up, azimuth, 90.0));
    const Eigen::Vector3d bottom = screen_up(up, azimuth, view_direction(up, azimuth, -90.0));
    EXPECT_TRUE(top.allFinite());
    EXPECT_NEAR(top.norm(), 1.0, 1e-12);
    EXPECT_GT(near_top.dot(top), 0.9999) << azimuth;
    // From above, the far side of the azimuth is up on screen; from below, the near side.
    const Eigen::Vector3d towards_eye = view_direction(up, azimuth, 0.0);
    EXPECT_NEAR(top.dot(towards_eye), -1.0, 1e-9) << azimuth;
    EXPECT_NEAR(bottom.dot(towards_eye), 1.0, 1e-9) << azimuth;
  }
}

TEST(Camera, StraightDownAndUpFrameTheFigure) {
  for (double elevation : {90.0, 89.9, -90.0}) {
    for (CameraMode mode : {CameraMode::follow, CameraMode::fixed}) {
      CameraOptions camera;
      camera.mode = mode;
      camera.elevation_deg = elevation;
      const ClipView clip = view_of(camera);
      const Camera c = clip.camera(0);
      ASSERT_TRUE(c.eye.allFinite()) << elevation;
      const std::string what = "elevation " + std::to_string(elevation) +
                               (mode == CameraMode::fixed ? ", fixed" : ", follow");
      for (int f : {0, clip.frame_count() / 2, clip.frame_count() - 1}) {
        // From below, the floor is left out (it would lie over the figure).
        expect_framed(clip, f, what);
      }
    }
  }
}

// The travel's direction on screen: + is left to right.
double travel_on_screen(const ClipView& clip) {
  const Camera c = clip.camera(0);
  const Eigen::Vector3d right = (c.target - c.eye).cross(*c.screen_up).normalized();
  return right.dot(clip.pose(clip.frame_count() - 1).tip[0] - clip.pose(0).tip[0]);
}

TEST(Camera, TopViewOfAWalkRunsLeftToRightWithItsRightSideFar) {
  CameraOptions camera;
  camera.mode = CameraMode::fixed;
  camera.view = CameraView::top;
  const ClipView clip = view_of(camera);
  const Camera c = clip.camera(0);
  EXPECT_NEAR((c.eye - c.target).normalized().dot(clip.up()), 1.0, 1e-9);
  const Eigen::Vector3d travel = clip.pose(clip.frame_count() - 1).tip[0] - clip.pose(0).tip[0];
  EXPECT_GT(travel_on_screen(clip), 0.95 * (travel - clip.up() * clip.up().dot(travel)).norm());
  // Seen from above with the travel to the right, the figure's left side is up on screen,
  // its right side (the one a strip looks from) towards the bottom.
  for (int f : {0, clip.frame_count() / 2}) {
    const Pixels p = renderer().render(clip.scene(f));
    double blue_y = 0, orange_y = 0;
    int blue = 0, orange = 0;
    for (int y = 0; y < p.height; ++y) {
      for (int x = 0; x < p.width; ++x) {
        const Hue h = test::hue(p.rgba.data() + (std::size_t(y) * p.width + x) * 4);
        if (h == Hue::blue) blue_y += y, ++blue;
        if (h == Hue::orange) orange_y += y, ++orange;
      }
    }
    ASSERT_GT(blue, 50);
    ASSERT_GT(orange, 50);
    EXPECT_LT(blue_y / blue + 3.0, orange_y / orange) << "frame " << f;
  }
  expect_framed(clip, clip.frame_count() / 2, "top view");
}

// A walk faces where it goes: its views are the travel's.
TEST(Camera, ViewsOfAWalkAreRelativeToItsTravel) {
  const Eigen::Vector3d travel = [] {
    const ClipView clip = view_of({});
    Eigen::Vector3d t = clip.pose(clip.frame_count() - 1).tip[0] - clip.pose(0).tip[0];
    return Eigen::Vector3d(t - clip.up() * clip.up().dot(t)).normalized();
  }();
  for (CameraView view : {CameraView::side, CameraView::front, CameraView::top}) {
    CameraOptions camera;
    camera.view = view;
    const ClipView clip = view_of(camera);
    const Camera c = clip.camera(clip.frame_count() / 2);
    const Eigen::Vector3d to_eye = (c.eye - c.target).normalized();
    const double elevation_deg = std::asin(to_eye.dot(clip.up())) * 180.0 / 3.14159265358979;
    if (view == CameraView::front) {
      // Ahead of the figure: it walks towards the eye.
      EXPECT_GT(to_eye.dot(travel), 0.95);
      EXPECT_NEAR(elevation_deg, CameraOptions::default_elevation_deg, 1e-9);
    } else if (view == CameraView::side) {
      // Today's default: three-quarters from the front of the left side, 30° forward (of the
      // body's facing, which this walk's travel follows to 0.05°).
      EXPECT_NEAR(to_eye.dot(travel) / std::cos(elevation_deg * 3.14159265358979 / 180.0), 0.5,
                  1e-3);
      EXPECT_LT(travel_on_screen(clip), 0.0);  // right to left
    } else {
      EXPECT_NEAR(elevation_deg, 90.0, 1e-6);
    }
    expect_framed(clip, clip.frame_count() / 2, "view " + std::to_string(int(view)));
  }
}

// The default distance fits the figure at any field of view: a narrow and a wide lens
// frame it to much the same size (the wide one's perspective swells what is near).
TEST(Camera, FitFillsTheFrameAtAnyFieldOfView) {
  double fills[2];
  int i = 0;
  for (double fov : {20.0, 80.0}) {
    CameraOptions camera;
    camera.fov_deg = fov;
    const ClipView clip = view_of(camera);
    const Box box = figure_box(renderer().render(clip.scene(100)));
    fills[i++] = fill(box, 320, 240);
    expect_framed(clip, 100, "fov " + std::to_string(fov));
  }
  std::printf("fill at fov 20: %.3f, at fov 80: %.3f\n", fills[0], fills[1]);
  EXPECT_NEAR(fills[0], fills[1], 0.1);
}

// Two equal capsules, one twice as far as the other: the same size in an orthographic
// view, the far one smaller in perspective.
TEST(Camera, OrthographicSizesDoNotChangeWithDepth) {
  const auto widths = [](bool orthographic) {
    Scene scene;
    scene.width = 200;
    scene.height = 100;
    scene.background = parse_color("#808080");
    scene.camera.eye = {0, 0, 10};
    scene.camera.target = {0, 0, 0};
    scene.camera.fov_y_deg = 40.0;
    if (orthographic) scene.camera.ortho_height = 6.0;
    Figure figure;
    figure.capsules.push_back({{-2, -1, 3}, {-2, 1, 3}, 0.4f, parse_color("#2f6fd6")});
    figure.capsules.push_back({{2, -1, -4}, {2, 1, -4}, 0.4f, parse_color("#2f6fd6")});
    scene.figures.push_back(figure);
    const Pixels p = renderer().render(scene);
    // Each capsule's width along the middle row, left half and right half.
    int left = 0, right = 0;
    for (int x = 0; x < p.width; ++x) {
      if (test::hue(p.rgba.data() + (std::size_t(p.height / 2) * p.width + x) * 4) == Hue::blue) {
        (x < p.width / 2 ? left : right)++;
      }
    }
    return std::pair{left, right};
  };
  const auto [ortho_near, ortho_far] = widths(true);
  const auto [perspective_near, perspective_far] = widths(false);
  std::printf("orthographic: %d and %d px; perspective: %d and %d px\n", ortho_near, ortho_far,
              perspective_near, perspective_far);
  // 0.8 units in a 6-unit-high view of 100 rows: 13.3 px.
  EXPECT_NEAR(ortho_near, 13.3, 1.5);
  EXPECT_LE(std::abs(ortho_near - ortho_far), 1);
  EXPECT_GT(perspective_near, perspective_far + 5);
}

TEST(Camera, OrthographicFramesTheFigure) {
  for (CameraView view : {CameraView::side, CameraView::top}) {
    for (CameraMode mode : {CameraMode::follow, CameraMode::fixed}) {
      CameraOptions camera;
      camera.mode = mode;
      camera.view = view;
      camera.orthographic = true;
      const ClipView clip = view_of(camera);
      EXPECT_GT(clip.camera(0).ortho_height, 0.0);
      for (int f : {0, clip.frame_count() / 2, clip.frame_count() - 1}) {
        expect_framed(clip, f,
                      std::string("orthographic ") + (view == CameraView::top ? "top" : "side"));
      }
    }
  }
}

// One definition of each default: the scene, the clip and the CLI's --help agree.
TEST(Camera, DefaultsLiveInTheOptionStructs) {
  EXPECT_EQ(Scene{}.background, ClipOptions{}.background);
  EXPECT_EQ(ClipOptions{}.background, parse_color("#f3f2ee"));
  EXPECT_EQ(to_hex(ClipOptions{}.background), "#f3f2ee");
  EXPECT_EQ(to_hex(parse_color("#2F6FD6")), "#2f6fd6");
  for (const char* command : {"render", "strip"}) {
    const test::RunResult r = test::run_kinema(std::string(command) + " --help");
    EXPECT_EQ(r.status, 0) << command;
    EXPECT_NE(r.out.find("=#f3f2ee"), std::string::npos) << command << ":\n" << r.out;
    EXPECT_NE(r.out.find("=12"), std::string::npos) << command << ":\n" << r.out;
  }
  const test::RunResult render = test::run_kinema("render --help");
  EXPECT_NE(render.out.find("=35"), std::string::npos) << render.out;
  EXPECT_NE(render.out.find("--ortho"), std::string::npos) << render.out;
  EXPECT_NE(render.out.find("--view"), std::string::npos) << render.out;
}

TEST(Camera, CommandLineTakesViewsElevationsToNinetyAndOrtho) {
  const std::string dir = test::make_temp_dir();
  const std::string clip =
      "render '" + test::sample_asf + "' '" + test::sample_amc + "' --size 64x48 --frames 100 -q ";
  for (const char* args : {"--elevation 90", "--elevation -90", "--view top", "--view front",
                           "--ortho", "--view top --ortho --camera fixed"}) {
    const test::RunResult r = test::run_kinema(clip + args + " -o view.png", dir);
    EXPECT_EQ(r.status, 0) << args << ": " << r.err;
  }
  for (const char* args : {"--elevation 90.5", "--view sideways"}) {
    const test::RunResult r = test::run_kinema(clip + args + " -o bad.png", dir);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/bad.png")) << args;
  }
  std::filesystem::remove_all(dir);
}

// --- figures in other exporters' styles (tests/data/camera, make_camera_bvh.py) ----------

const std::string camera_data = std::string(KINEMA_SOURCE_DIR) + "/tests/data/camera/";

const Clip& exporter_clip(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Clip>> clips;
  auto& clip = clips[name];
  if (!clip) clip = std::make_unique<Clip>(read_clip(camera_data + name, ""));
  return *clip;
}

ClipView view_of(const Clip& clip, const CameraOptions& camera, int width = 320, int height = 240) {
  ClipOptions options;
  options.width = width;
  options.height = height;
  options.camera = camera;
  return ClipView::analyse(clip.skeleton, clip.motion, options);
}

Eigen::Vector3d to_eye_flat(const ClipView& clip, int frame) {
  const Camera c = clip.camera(frame);
  const Eigen::Vector3d d = c.eye - c.target;
  return Eigen::Vector3d(d - clip.up() * clip.up().dot(d)).normalized();
}

// The front view looks at the face, whichever way the figure travels: stepping backwards
// (travel -Z, facing +Z), standing in a T-pose and sitting (no travel, facing +X and -X).
// Taken from the travel, the first was seen from behind, the others from the side.
TEST(Camera, FrontViewLooksAtTheBodysFace) {
  for (const auto& [file, facing] :
       {std::pair{"mixamo_walking_backwards.bvh", Eigen::Vector3d(0, 0, 1)},
        std::pair{"mixamo_t_pose_facing_x.bvh", Eigen::Vector3d(1, 0, 0)},
        std::pair{"mixamo_sitting_facing_minus_x.bvh", Eigen::Vector3d(-1, 0, 0)}}) {
    for (CameraMode mode : {CameraMode::follow, CameraMode::fixed}) {
      CameraOptions camera;
      camera.view = CameraView::front;
      camera.mode = mode;
      const ClipView clip = view_of(exporter_clip(file), camera);
      EXPECT_GT(to_eye_flat(clip, 0).dot(facing), 0.99) << file;
      expect_framed(clip, clip.frame_count() / 2, file);
    }
  }
}

// The side view is three-quarters from the front of the body's left side: 30° from it
// towards the face.
TEST(Camera, SideViewIsFromTheBodysLeft) {
  const ClipView clip = view_of(exporter_clip("mixamo_t_pose_facing_x.bvh"), {});
  const Eigen::Vector3d forward(1, 0, 0), left = clip.up().cross(forward);
  const Eigen::Vector3d d = to_eye_flat(clip, 0);
  EXPECT_NEAR(d.dot(left), std::cos(30 * 3.14159265358979 / 180), 1e-3);
  EXPECT_NEAR(d.dot(forward), 0.5, 1e-3);
}

// Without joints named for a side the body says nothing: its travel decides (the figure
// stepping backwards is then seen from where it goes).
TEST(Camera, FacingFallsBackToTheTravelWithoutSides) {
  std::string text = test::read_text(camera_data + "mixamo_walking_backwards.bvh");
  for (const auto& [from, to] : {std::pair{"Left", "Port"}, std::pair{"Right", "Star"}})
    for (std::size_t at; (at = text.find(from)) != std::string::npos;)
      text.replace(at, std::string(from).size(), to);
  const Clip clip = parse_bvh(text, "nameless.bvh");
  CameraOptions camera;
  camera.view = CameraView::front;
  EXPECT_GT(to_eye_flat(view_of(clip, camera), 0).dot(Eigen::Vector3d(0, 0, -1)), 0.99);
}

// Bandai Namco's layout: joint_Root stays at the origin, the hips walk below it. The follow
// camera follows the hips (it stayed at the origin while the figure crossed the frame), and
// frames the figure, not the root it left behind.
TEST(Camera, FollowsTheHipsPastARootThatNeverMoves) {
  const Clip& clip = exporter_clip("bandai_static_root.bvh");
  const int hips = clip.skeleton.find_bone("Hips");
  ASSERT_EQ(hips, 1);
  const ClipView view = view_of(clip, {});
  for (int f : {0, view.frame_count() / 2, view.frame_count() - 1}) {
    const Eigen::Vector3d gap = view.camera(f).target - view.pose(f).tip[std::size_t(hips)];
    EXPECT_LT((gap - view.up() * view.up().dot(gap)).norm(), 0.1 * view.figure_height())
        << "frame " << f;
    expect_framed(view, f, "bandai");
  }
}

// --look-at aims at a joint, at its own height, from --distance; in either camera mode.
TEST(Camera, LooksAtAJointFromTheDistanceGiven) {
  const Clip& clip = exporter_clip("axis_neuron_hands.bvh");
  const int hand = clip.skeleton.find_bone("RightHand");
  for (CameraMode mode : {CameraMode::follow, CameraMode::fixed}) {
    for (const char* name : {"RightHand", "righthand"}) {
      CameraOptions camera;
      camera.mode = mode;
      camera.look_at = name;
      camera.distance = 60.0;
      const ClipView view = view_of(clip, camera);
      const Camera c = view.camera(10);
      EXPECT_LT((c.target - view.pose(10).tip[std::size_t(hand)]).norm(), 1.0) << name;
      EXPECT_NEAR((c.eye - c.target).norm(), 60.0, 1e-9);
    }
  }
}

TEST(Camera, LookAtAJointThatIsNotThereNamesTheNearest) {
  CameraOptions camera;
  camera.look_at = "RightHnd";
  try {
    view_of(exporter_clip("axis_neuron_hands.bvh"), camera);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.subject(), "look_at");
    const std::string what = e.what();
    EXPECT_NE(what.find("no joint named 'RightHnd'"), std::string::npos) << what;
    EXPECT_NE(what.find("RightHand"), std::string::npos) << what;
    EXPECT_NE(what.find("kinema info"), std::string::npos) << what;
  }
}

TEST(Camera, CommandLineLooksAtAJoint) {
  const std::string dir = test::make_temp_dir();
  const std::string file = "'" + camera_data + "axis_neuron_hands.bvh' --frames 5 ";
  const test::RunResult good = test::run_kinema(
      "render " + file + "--size 64x48 -q --look-at Head --distance 50 -o a.png", dir);
  EXPECT_EQ(good.status, 0) << good.err;
  const test::RunResult strip =
      test::run_kinema("strip '" + camera_data +
                           "axis_neuron_hands.bvh' --speed 2 --columns 2 --cell 80x60 "
                           "--look-at Head -o s.png",
                       dir);
  EXPECT_EQ(strip.status, 0) << strip.err;
  for (const char* command : {"render", "strip"}) {
    const std::string args = std::string(command) + " '" + camera_data +
                             "axis_neuron_hands.bvh' --look-at Haed -o bad.png" +
                             (std::string(command) == "strip" ? " --speed 2" : " -q --frames 5");
    const test::RunResult bad = test::run_kinema(args, dir);
    EXPECT_EQ(bad.status, 2) << command << ": " << bad.err;
    EXPECT_NE(bad.err.find("--look-at: no joint named 'Haed'; the nearest names: Head"),
              std::string::npos)
        << bad.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/bad.png")) << command;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace kinema::render
