// Golden images: the renderer's output for fixed scenes, compared with references in
// golden/ through the same comparison as `kinema diff`.
//
// llvmpipe gives the same bytes for the same scene on the same machine, through EGL or
// OSMesa alike (gl_backend_test.cpp); the thresholds (render_support.h) leave room for
// rasterisation details along a few edges and no more. A bone turned by 2°, the camera
// turned by 1° or a colour changed by 4% fails, as the Perturbation tests show. On failure
// the actual and difference images are written to KINEMA_GOLDEN_OUTPUT_DIR and named in
// the message, with the OpenGL backend, renderer and Mesa version that drew them: a
// failure on another machine or Mesa is then told from a regression at a glance.
//
// KINEMA_UPDATE_GOLDEN=1 (e.g. `KINEMA_UPDATE_GOLDEN=1 scripts/test.sh`) rewrites the
// references instead of comparing; nothing else writes to golden/.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>

#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/mocap/bvh/bvh.h"
#include "kinema/mocap/io/read_clip.h"
#include "kinema/mocap/joint_positions.h"
#include "kinema/mocap/timewarp.h"
#include "kinema/oiio/image_oiio.h"
#include "kinema/render/clip_view.h"
#include "kinema/render/scene_view.h"
#include "kinema/render/still.h"
#include "kinema/render/strip.h"
#include "support/positions_support.h"
#include "support/render_support.h"
#include "support/test_support.h"
#include "support/walker_support.h"

namespace kinema::render {
namespace {
namespace fs = std::filesystem;

using test::golden_thresholds;

bool updating() {
  const char* update = std::getenv("KINEMA_UPDATE_GOLDEN");
  return update && std::string(update) == "1";
}

using test::renderer;

// What drew golden/ (`kinema info --gl` on Debian 12). A failure drawn by anything else
// may be that difference rather than a regression.
constexpr const char* references_renderer = "llvmpipe (LLVM 15.0.6, 256 bits)";
constexpr const char* references_mesa = "22.3.6";

std::string drawn_with() {
  const GlInfo& gl = renderer().gl_info();
  std::string text = "drawn with " + gl.summary() + "; the references with " + references_renderer +
                     ", Mesa " + references_mesa;
  if (gl.renderer != references_renderer || gl.mesa_version != references_mesa) {
    text +=
        ": another renderer or Mesa, which may be the difference (see "
        "docs/regression-testing.md)";
  }
  return text;
}

struct Clip {
  Skeleton skeleton;
  Motion motion;
};

const Clip& sample() {
  static const Clip clip = [] {
    Clip c;
    c.skeleton = read_asf(std::string(KINEMA_SOURCE_DIR) + "/data/sample.asf");
    c.motion = read_amc(std::string(KINEMA_SOURCE_DIR) + "/data/sample.amc", c.skeleton);
    return c;
  }();
  return clip;
}

const Clip& cmu(const std::string& asf, const std::string& amc) {
  static std::map<std::string, std::unique_ptr<Clip>> clips;
  auto& clip = clips[amc];
  if (!clip) {
    clip = std::make_unique<Clip>();
    clip->skeleton = read_asf(test::shared_path("mocap/cmu/" + asf));
    clip->motion = read_amc(test::shared_path("mocap/cmu/" + amc), clip->skeleton);
  }
  return *clip;
}

struct GoldenCase {
  std::string name;  // golden/<name>.png
  int frame_number;  // AMC numbering
  ClipOptions options;
};

// Names the case in test output (instead of dumping its bytes).
void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.name; }

ClipOptions options(int width, int height, CameraMode mode, bool label) {
  ClipOptions o;
  o.width = width;
  o.height = height;
  o.camera.mode = mode;
  o.label = label;
  return o;
}

OIIO::ImageBuf render(const Clip& clip, const ClipOptions& options, int frame_number) {
  const ClipView view = ClipView::analyse(clip.skeleton, clip.motion, options);
  return to_image_buf(render_frame(renderer(), view, frame_number - clip.motion.first_frame));
}

// Compares with golden/<name>.png (or rewrites it when updating). On failure the images
// go to KINEMA_GOLDEN_OUTPUT_DIR/<output_name, default name>.{actual,diff}.png.
void check_golden(const std::string& name, const OIIO::ImageBuf& actual,
                  const std::string& output_name = "") {
  const std::string reference = std::string(KINEMA_GOLDEN_DIR) + "/" + name + ".png";
  if (updating()) {
    write_image_atomic(reference, actual);
    std::printf("updated %s\n", reference.c_str());
    return;
  }
  const std::string out_dir = KINEMA_GOLDEN_OUTPUT_DIR;
  const std::string out_name = output_name.empty() ? name : output_name;
  const std::string actual_path = out_dir + "/" + out_name + ".actual.png";
  const std::string diff_path = out_dir + "/" + out_name + ".diff.png";
  if (!fs::exists(reference)) {
    write_image_atomic(actual_path, actual);
    FAIL() << reference << " is missing; the image rendered now is " << actual_path
           << ". Run KINEMA_UPDATE_GOLDEN=1 scripts/test.sh to create the references.";
  }
  const OIIO::ImageBuf expected = read_image(reference);
  const CompareThresholds t = golden_thresholds();
  const CompareResult r = compare_images(actual, expected, t, name);
  if (!r.passed) {
    write_image_atomic(actual_path, actual);
    write_image_atomic(diff_path, difference_image(actual, expected, t.fail));
  }
  EXPECT_TRUE(r.passed) << name << " differs from " << reference << ":\n"
                        << format_comparison(r, t) << "actual: " << actual_path
                        << "\ndifference: " << diff_path << "\n"
                        << drawn_with();
}

class SampleGolden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(SampleGolden, MatchesReference) {
  const GoldenCase& c = GetParam();
  check_golden(c.name, render(sample(), c.options, c.frame_number));
}

INSTANTIATE_TEST_SUITE_P(
    Sample, SampleGolden,
    ::testing::Values(
        GoldenCase{"sample_follow_640x480_f0001", 1, options(640, 480, CameraMode::follow, false)},
        GoldenCase{"sample_follow_640x480_f0034", 34, options(640, 480, CameraMode::follow, false)},
        GoldenCase{"sample_follow_640x480_f0200", 200,
                   options(640, 480, CameraMode::follow, false)},
        GoldenCase{"sample_fixed_640x480_f0060", 60, options(640, 480, CameraMode::fixed, false)},
        GoldenCase{"sample_fixed_640x480_f0330", 330, options(640, 480, CameraMode::fixed, false)},
        GoldenCase{"sample_follow_320x240_label_f0100", 100,
                   options(320, 240, CameraMode::follow, true)},
        GoldenCase{"sample_fixed_320x240_label_f0396", 396,
                   options(320, 240, CameraMode::fixed, true)}),
    [](const auto& info) { return info.param.name; });

TEST(CmuGolden, WalkFollowWithLabel) {
  KINEMA_REQUIRE_SHARED();
  const Clip& walk = cmu("07-walk.asf", "07_05-walk.amc");
  check_golden("cmu_07_05_walk_follow_640x480_label_f0250",
               render(walk, options(640, 480, CameraMode::follow, true), 250));
}

TEST(CmuGolden, RunFixed) {
  KINEMA_REQUIRE_SHARED();
  const Clip& run = cmu("09-run.asf", "09_06-run.amc");
  check_golden("cmu_09_06_run_fixed_320x240_f0070",
               render(run, options(320, 240, CameraMode::fixed, false), 70));
}

// Figures in other exporters' styles (tests/data/camera, written by make_camera_bvh.py),
// each looked at before it was stored: a Rokoko-like dance whose rest pose is a tenth of
// its size, drawn with bones and floor at the size of the dance (issue 23, item 3); a
// Mixamo-named figure stepping backwards, seen from the front, that is its face (item 5);
// Bandai Namco's static joint_Root, the camera following the hips across the floor (item
// 6); Axis Neuron's hand, its fingers thin and their joints no wider, seen through
// --look-at (items 8 and 9).
const Clip& exporter(const std::string& file) {
  static std::map<std::string, std::unique_ptr<Clip>> clips;
  auto& clip = clips[file];
  if (!clip) {
    kinema::Clip read =
        read_clip(std::string(KINEMA_SOURCE_DIR) + "/tests/data/camera/" + file, "");
    clip = std::make_unique<Clip>(Clip{std::move(read.skeleton), std::move(read.motion)});
  }
  return *clip;
}

TEST(ExporterGolden, TinyRestPoseIsDrawnAtTheMotionsSize) {
  check_golden(
      "rokoko_tiny_rest_follow_320x240_f0015",
      render(exporter("rokoko_tiny_rest.bvh"), options(320, 240, CameraMode::follow, false), 15));
}

TEST(ExporterGolden, FrontViewOfAFigureSteppingBackwardsShowsItsFace) {
  ClipOptions o = options(320, 240, CameraMode::follow, false);
  o.camera.view = CameraView::front;
  check_golden("mixamo_walking_backwards_front_320x240_f0045",
               render(exporter("mixamo_walking_backwards.bvh"), o, 45));
}

TEST(ExporterGolden, FollowCameraFollowsTheHipsPastAStaticRoot) {
  check_golden(
      "bandai_static_root_follow_320x240_f0080",
      render(exporter("bandai_static_root.bvh"), options(320, 240, CameraMode::follow, false), 80));
}

TEST(ExporterGolden, HandOfFingersLookedAtClosely) {
  ClipOptions o = options(320, 240, CameraMode::follow, false);
  o.camera.look_at = "RightHand";
  o.camera.distance = 60.0;
  check_golden("axis_neuron_hand_look_at_320x240_f0015",
               render(exporter("axis_neuron_hands.bvh"), o, 15));
}

// A failure says what drew the picture, so that another machine's renderer or Mesa is told
// from a regression at a glance.
TEST(GoldenFailure, NamesTheBackendRendererAndMesaVersion) {
  if (updating()) GTEST_SKIP() << "updating the references";
  static OIIO::ImageBuf wrong;  // static: EXPECT_NONFATAL_FAILURE's statement sees no locals
  wrong = render(sample(), options(640, 480, CameraMode::follow, false), 34);
  const std::string expected = "drawn with " + renderer().gl_info().summary() +
                               "; the references with " + references_renderer;
  EXPECT_NONFATAL_FAILURE(
      check_golden("sample_follow_640x480_f0001", wrong, "failure_message_test"), expected);
}

// --- the comparison catches small changes ------------------------------------------------

// The golden comparison of `changed` against the unchanged render of the same scene.
CompareResult against_unchanged(const OIIO::ImageBuf& unchanged, const OIIO::ImageBuf& changed) {
  return compare_images(changed, unchanged, golden_thresholds(), "perturbed");
}

const int perturbed_frame = 133;

OIIO::ImageBuf unchanged_render() {
  return render(sample(), options(640, 480, CameraMode::follow, false), perturbed_frame);
}

// Strips of a --map warp: rows (original over warped, with the curve) and the overlay.
OIIO::ImageBuf map_strip(const Clip& clip, std::vector<WarpPin> pins, bool overlay) {
  const WarpCurve curve = map_warp(clip.motion, pins);
  const Motion warped = warp_motion(clip.skeleton, clip.motion, curve);
  StripOptions options;
  options.columns = 5;
  options.cell_width = 240;
  options.cell_height = 180;
  options.overlay = overlay;
  options.title = "golden";
  return to_image_buf(
      render_strip(renderer(), clip.skeleton, clip.motion, warped, &curve, options));
}

TEST(StripGolden, SampleMapRows) {
  check_golden("strip_sample_map_130_190", map_strip(sample(), {{130, 190}}, false));
}

TEST(StripGolden, SampleMapOverlay) {
  check_golden("overlay_sample_map_130_190", map_strip(sample(), {{130, 190}}, true));
}

TEST(StripGolden, CmuWalkMapRows) {
  KINEMA_REQUIRE_SHARED();
  check_golden("strip_cmu_07_05_walk_map_300_350",
               map_strip(cmu("07-walk.asf", "07_05-walk.amc"), {{300, 350}}, false));
}

// A strip of three motions (issue 25), a row each in the scene's colours: the walker at 120
// frames/s (ground truth), a wider-swinging, lagging one at 30, and a faster one at 60 that
// ends at 1.25 s, whose skeleton is another's (its head named otherwise): each row its own
// skeleton and rate, each column one instant, one camera per column framing all three.
TEST(StripGolden, ThreeMotionsOfTwoSkeletonsAndThreeRates) {
  test::Walker gt, wide, fast;
  gt.frames_per_second = 120;
  wide.frames_per_second = 30, wide.swing_deg = 40, wide.phase_s = 0.1;
  fast.frames_per_second = 60, fast.seconds = 1.25, fast.speed = 100;
  std::string other = test::walker_bvh(fast);
  other.replace(other.find("JOINT Head"), 10, "JOINT Skull");
  const kinema::Clip clips[] = {parse_bvh(test::walker_bvh(gt), "gt.bvh"),
                                parse_bvh(test::walker_bvh(wide), "wide.bvh"),
                                parse_bvh(other, "fast.bvh")};
  const char* names[] = {"ground truth", "wide", "fast"};
  std::vector<StripRow> rows;
  for (int k = 0; k < 3; ++k) rows.push_back({&clips[k].skeleton, &clips[k].motion, names[k], {}});
  StripOptions options;
  options.columns = 6;  // 0.4 s apart: a stride lasts 1 s
  options.cell_width = 160;
  options.cell_height = 120;
  options.title = "golden";
  check_golden("strip_3_rows_walkers_mixed_rates",
               to_image_buf(render_strip(renderer(), rows, nullptr, options)));
}

// Trails (issue 25): the sample walk's hands and its root's path on the ground, each hand's
// line in the colour of its side, the last second of each fading towards the background.
TEST(TrailGolden, HandsAndRootOfTheSample) {
  ClipOptions o = options(320, 240, CameraMode::follow, true);
  o.trail = {"lhand", "rhand", "root"};
  check_golden("sample_trails_follow_320x240_label_f0200", render(sample(), o, 200));
}

// Several motions in one picture (issue 25): a walk at 120 frames/s (ground truth), a
// wider-swinging, lagging one at 30 and a faster, shorter one at 60 (it ends at 1.25 s),
// 1.5 s in, resampled to 120 frames/s as a scene's motions are.
struct SceneClips {
  std::vector<kinema::Clip> clips;
  std::vector<SceneMember> members;
};

const SceneClips& scene_clips() {
  static const SceneClips scene = [] {
    test::Walker gt, wide, fast;
    gt.frames_per_second = 120;
    wide.frames_per_second = 30, wide.swing_deg = 40, wide.phase_s = 0.1;
    fast.frames_per_second = 60, fast.seconds = 1.25, fast.speed = 100;
    SceneClips s;
    for (const test::Walker& w : {gt, wide, fast}) {
      kinema::Clip clip = parse_bvh(test::walker_bvh(w), "walker.bvh");
      if (w.frames_per_second != 120)
        clip.motion = warp_motion(clip.skeleton, clip.motion, fps_warp(clip.motion, 120));
      s.clips.push_back(std::move(clip));
    }
    const char* names[] = {"ground truth", "wide", "fast"};
    for (std::size_t m = 0; m < 3; ++m)
      s.members.push_back({&s.clips[m].skeleton, &s.clips[m].motion, names[m], {}});
    return s;
  }();
  return scene;
}

OIIO::ImageBuf render_scene(const SceneOptions& scene, int width, int height) {
  ClipOptions clip = options(width, height, CameraMode::follow, true);
  const auto view = SceneView::analyse(scene_clips().members, clip, scene);
  return to_image_buf(view->render_image(renderer(), 180));
}

TEST(SceneGolden, OverlayOfThreeMotions) {
  check_golden("scene_overlay_320x240_label_f0180", render_scene({}, 320, 240));
}

TEST(SceneGolden, SideBySideInTwoColumns) {
  SceneOptions scene;
  scene.layout = SceneLayout::side;
  scene.columns = 2;
  check_golden("scene_side_2_columns_320x240_label_f0180", render_scene(scene, 320, 240));
}

TEST(SceneGolden, OverlayWithTrails) {
  ClipOptions clip = options(320, 240, CameraMode::follow, true);
  clip.trail = {"LeftForeArm", "root"};
  const auto view = SceneView::analyse(scene_clips().members, clip, {});
  check_golden("scene_overlay_trails_320x240_label_f0180",
               to_image_buf(view->render_image(renderer(), 180)));
}

TEST(SceneGolden, OffsetAlongTheCamerasRight) {
  SceneOptions scene;
  scene.offset = 70;
  check_golden("scene_offset_70_320x240_label_f0180", render_scene(scene, 320, 240));
}

// Stills of a whole motion (issue 25): the ground-truth walker strobed with its root's and
// left hand's trails; the ground truth over the short, fast walker (60 frames/s) as
// filmstrips, a row each at one scale.
TEST(StillGolden, StrobeWithTrails) {
  StillOptions still;
  still.clip = options(320, 160, CameraMode::fixed, true);
  still.poses = 5;
  still.clip.trail = {"root", "LeftForeArm"};
  check_golden("still_strobe_trails_320x160_label",
               to_image_buf(render_still(renderer(), {&scene_clips().clips[0]}, {"gt"}, still)));
}

TEST(StillGolden, FilmstripOfTwoMotions) {
  StillOptions still;
  still.style = StillStyle::filmstrip;
  still.clip = options(320, 240, CameraMode::fixed, true);
  still.every_seconds = 0.5;
  const std::vector<const kinema::Clip*> clips{&scene_clips().clips[0], &scene_clips().clips[2]};
  check_golden("still_filmstrip_2_rows_320x240_label",
               to_image_buf(render_still(renderer(), clips, {"ground truth", "fast"}, still)));
}

// Joints placed by translation channels (issue 23): every bone of a BVH whose OFFSETs are
// all zero; Bandai Namco's static joint_Root with no pole to the walking hips.
// A BVH file of tests/data/ (`path` under it), read by the default rules.
OIIO::ImageBuf render_bvh(const std::string& path, const ClipOptions& options, int frame) {
  const kinema::Clip clip = read_clip(std::string(KINEMA_SOURCE_DIR) + "/tests/data/" + path, "");
  const ClipView view = ClipView::analyse(clip.skeleton, clip.motion, options);
  return to_image_buf(render_frame(renderer(), view, frame));
}

TEST(TranslationGolden, ZeroOffsetsFollow) {
  check_golden(
      "bvh_zero_offsets_follow_320x240_f0008",
      render_bvh("positions/zero_offsets.bvh", options(320, 240, CameraMode::follow, false), 8));
}

TEST(TranslationGolden, StaticRootFixed) {
  check_golden(
      "bvh_static_root_fixed_320x240_f0040",
      render_bvh("positions/static_root.bvh", options(320, 240, CameraMode::fixed, false), 40));
}

// Bandai Namco's position channels hold each joint's whole local position: read by `auto`
// as replacing the OFFSETs, the figure stands its own height with its feet on the floor
// (adding them drew every bone twice as long, the feet off the floor; issue 23 item 2).
TEST(DialectGolden, BandaiNamcoChannelsReplaceTheOffsets) {
  check_golden(
      "bvh_bandai_namco_fixed_320x240_f0001",
      render_bvh("bvh_dialects/bandai_namco.bvh", options(320, 240, CameraMode::fixed, false), 1));
}

// MakeHuman's names end in .L and .R: its sides are coloured (issue 23 item 4; they were
// all grey).
TEST(DialectGolden, MakeHumanNamesGiveTheSides) {
  check_golden(
      "bvh_makehuman_fixed_320x240_f0001",
      render_bvh("bvh_dialects/makehuman.bvh", options(320, 240, CameraMode::fixed, false), 1));
}

// A HumanML3D-style walk given as joint positions (issue 24).
TEST(PositionsGolden, T2mWalkFollow) {
  const Chain& t2m = *find_chain("t2m");
  const kinema::Clip clip =
      clip_from_positions(test::t2m_walk(40, 20.0), 40, t2m.parents, t2m.joints, 20.0);
  const ClipView view =
      ClipView::analyse(clip.skeleton, clip.motion, options(320, 240, CameraMode::follow, false));
  check_golden("positions_t2m_walk_follow_320x240_f0020",
               to_image_buf(render_frame(renderer(), view, 20)));
}

TEST(Perturbation, RenderingTwiceGivesTheSameImage) {
  const CompareResult r = against_unchanged(unchanged_render(), unchanged_render());
  EXPECT_TRUE(r.passed);
  EXPECT_EQ(r.max_error, 0.0);
}

// Turns one channel of one bone at one frame by `degrees`.
Clip turn_bone(const std::string& bone_name, int dof_index, double degrees) {
  Clip clip = sample();
  const int bone = clip.skeleton.find_bone(bone_name);
  EXPECT_GE(bone, 0) << bone_name;
  const int channel = clip.skeleton.bones[std::size_t(bone)].channel_offset + dof_index;
  clip.motion.frame(perturbed_frame - clip.motion.first_frame)[std::size_t(channel)] +=
      degrees * 3.14159265358979 / 180.0;
  return clip;
}

TEST(Perturbation, TwoDegreesOfOneBoneFails) {
  const OIIO::ImageBuf unchanged = unchanged_render();
  for (const char* bone : {"lfemur", "rhumerus", "lradius"}) {
    const Clip clip = turn_bone(bone, 0, 2.0);
    const CompareResult r = against_unchanged(
        unchanged, render(clip, options(640, 480, CameraMode::follow, false), perturbed_frame));
    EXPECT_FALSE(r.passed) << bone << " turned by 2°:\n"
                           << format_comparison(r, golden_thresholds());
    std::printf("%s turned by 2 degrees: %lld pixels (%.3f%%) over %g\n", bone, r.pixels_over,
                r.percent_over(), golden_thresholds().fail);
  }
}

TEST(Perturbation, OneDegreeOfCameraFails) {
  const OIIO::ImageBuf unchanged = unchanged_render();
  // The default azimuth, plus one degree.
  ClipOptions o = options(640, 480, CameraMode::follow, false);
  const ClipView view = ClipView::analyse(sample().skeleton, sample().motion, o);
  const Eigen::Vector3d eye = view.camera(0).eye - view.camera(0).target;
  o.camera.azimuth_deg = std::atan2(eye.x(), eye.z()) * 180.0 / 3.14159265358979 + 1.0;
  const CompareResult r = against_unchanged(unchanged, render(sample(), o, perturbed_frame));
  EXPECT_FALSE(r.passed) << format_comparison(r, golden_thresholds());
  o.camera.azimuth_deg = *o.camera.azimuth_deg - 1.0;  // and back: the same picture
  EXPECT_TRUE(against_unchanged(unchanged, render(sample(), o, perturbed_frame)).passed);
}

TEST(Perturbation, SlightlyDifferentColourFails) {
  const OIIO::ImageBuf unchanged = unchanged_render();
  ClipOptions o = options(640, 480, CameraMode::follow, false);
  o.figure.left.b -= 0.04f;  // #2f6fd6 → #2f6fcc
  const CompareResult r = against_unchanged(unchanged, render(sample(), o, perturbed_frame));
  EXPECT_FALSE(r.passed) << format_comparison(r, golden_thresholds());
}

}  // namespace
}  // namespace kinema::render
