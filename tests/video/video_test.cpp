// Video and animated GIF output (render/video.h, `kinema render -o NAME.mp4`): what ffprobe
// says of the files, frames decoded back against the PNGs of the same instants, the GIF in
// OpenImageIO and Pillow, atomic writes under interruptions and full disks, odd sizes.
// ffprobe and ffmpeg (Debian's ffmpeg, scripts/bootstrap.sh) read the files back here only.
#include "kinema/video/video.h"

#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/mocap/timewarp.h"
#include "kinema/oiio/image_oiio.h"
#include "kinema/render/clip_view.h"
#include "support/test_support.h"

namespace kinema::render {
namespace {
namespace fs = std::filesystem;
using test::sample_amc;
using test::sample_asf;

// The sample: 396 frames at 120 frames/s, lasting 395 / 120 = 3.292 s from first to last
// frame (Motion::duration_seconds); at 30 frames/s, fps_warp makes 99 frames, at 15 (a
// GIF's default) 50.
constexpr int sample_frames_at_30 = 99;
constexpr int sample_frames_at_15 = 50;

// ffprobe's key=value lines for the first video stream and the container.
std::map<std::string, std::string> probe(const std::string& path) {
  const auto [out, status] = test::shell(
      "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
      "stream=codec_name,pix_fmt,width,height,r_frame_rate,avg_frame_rate,nb_read_frames,"
      "color_space:format=duration -of default=noprint_wrappers=1 '" +
      path + "'");
  EXPECT_EQ(status, 0) << "ffprobe failed (Debian's ffmpeg; scripts/bootstrap.sh): " << out;
  std::map<std::string, std::string> values;
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    const std::size_t equals = line.find('=');
    if (equals != std::string::npos) values[line.substr(0, equals)] = line.substr(equals + 1);
  }
  return values;
}

std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  return names;
}

class Video : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::make_temp_dir(); }
  void TearDown() override { fs::remove_all(dir_); }
  test::RunResult render(const std::string& output, const std::string& options = "") {
    return test::run_kinema("render '" + sample_asf + "' '" + sample_amc + "' -q -o '" + output +
                            "' " + options);
  }
  std::string dir_;
};

TEST_F(Video, Mp4IsH264Yuv420pAtTheFrameRateAndLastsAsLongAsTheMotion) {
  const std::string path = dir_ + "/walk.mp4";
  const test::RunResult result = render(path, "--size 320x240");
  ASSERT_EQ(result.status, 0) << result.err;
  auto values = probe(path);
  EXPECT_EQ(values["codec_name"], "h264");
  EXPECT_EQ(values["pix_fmt"], "yuv420p");
  EXPECT_EQ(values["width"], "320");
  EXPECT_EQ(values["height"], "240");
  EXPECT_EQ(values["r_frame_rate"], "30/1");
  EXPECT_EQ(values["avg_frame_rate"], "30/1");
  EXPECT_EQ(values["color_space"], "bt709");
  EXPECT_EQ(values["nb_read_frames"], std::to_string(sample_frames_at_30));
  // The video's last frame is shown at 98 / 30 = 3.267 s, within one frame of the motion's
  // last (3.292 s), and the file lasts one frame more, 99 / 30 = 3.3 s, to MP4's millisecond.
  EXPECT_NEAR(std::stod(values["duration"]), 3.3, 0.002);
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"walk.mp4"});  // no temporary left

  // Another rate: 25 frames/s makes floor(395 * 25 / 120) + 1 = 83 frames, a file of 3.32 s,
  // within one frame (0.04 s) of the 396 frames' 3.3 s.
  const std::string mkv = dir_ + "/walk.mkv";
  ASSERT_EQ(render(mkv, "--size 160x120 --fps-out 25").status, 0);
  values = probe(mkv);
  EXPECT_EQ(values["codec_name"], "h264");
  EXPECT_EQ(values["r_frame_rate"], "25/1");
  EXPECT_EQ(values["nb_read_frames"], "83");
  EXPECT_NEAR(std::stod(values["duration"]), 83 / 25.0, 0.002);
  EXPECT_LT(std::abs(std::stod(values["duration"]) - 3.3), 1 / 25.0);
}

TEST_F(Video, WebmIsVp9) {
  const std::string path = dir_ + "/walk.webm";
  ASSERT_EQ(render(path, "--size 160x120").status, 0);
  auto values = probe(path);
  EXPECT_EQ(values["codec_name"], "vp9");
  EXPECT_EQ(values["pix_fmt"], "yuv420p");
  EXPECT_EQ(values["r_frame_rate"], "30/1");
  EXPECT_EQ(values["nb_read_frames"], std::to_string(sample_frames_at_30));
  EXPECT_NEAR(std::stod(values["duration"]), 3.3, 0.002);
}

// The same video made twice is the same bytes, so that a batch split into shards writes
// exactly the files of one run (Matroska and WebM drew random segment and track IDs
// before). x264's frame threads change its choices, so H.264 is the same bytes for the same
// --threads; VP9 and GIF for any.
TEST_F(Video, TheSameVideoTwiceIsTheSameBytes) {
  for (const char* extension : {"mp4", "mkv", "webm", "gif"}) {
    SCOPED_TRACE(extension);
    const bool h264 = extension == std::string("mp4") || extension == std::string("mkv");
    const std::string a = dir_ + "/a." + extension, b = dir_ + "/b." + extension;
    ASSERT_EQ(render(a, "--size 64x48 --frames 1:120 --threads 2").status, 0);
    ASSERT_EQ(render(b, std::string("--size 64x48 --frames 1:120 --threads ") + (h264 ? "2" : "1"))
                  .status,
              0);
    EXPECT_TRUE(test::read_text(a) == test::read_text(b));
  }
}

// The PSNR of each decoded frame against the PNG of the same instant, and against the PNG
// one frame later (which a video off by a frame would match instead).
TEST_F(Video, DecodedFramesMatchThePngsOfTheSameInstants) {
  const std::string video = dir_ + "/walk.mp4";
  // No labels: the PNGs' would count the resampled frames, the video's the motion's own.
  ASSERT_EQ(render(video).status, 0);
  // The same instants as PNGs: --fps 30 resamples the motion as the video does.
  ASSERT_EQ(render(dir_ + "/png/p_%05d.png", "--fps 30").status, 0);
  fs::create_directory(dir_ + "/decoded");
  // BT.709 in limited range, as the stream is tagged; chroma interpolated, as a good player
  // does (swscale's default bicubic without full_chroma_int: about 0.8 dB less).
  const auto [out, status] = test::shell(
      "ffmpeg -v error -i '" + video +
      "' -vf scale=in_color_matrix=bt709:in_range=tv:flags=lanczos+accurate_rnd+full_chroma_int,"
      "format=rgb24 '" +
      dir_ + "/decoded/d_%05d.png'");
  ASSERT_EQ(status, 0) << out;
  ASSERT_EQ(entries(dir_ + "/decoded").size(), std::size_t(sample_frames_at_30));
  ASSERT_EQ(entries(dir_ + "/png").size(), std::size_t(sample_frames_at_30));
  const CompareThresholds loose{1.0, 100.0, 1.0};
  double worst_db = 1e9, worst_shifted_db = 0;
  for (int frame = 1; frame <= sample_frames_at_30; frame += 7) {
    const OIIO::ImageBuf decoded =
        read_image(format_frame_path(dir_ + "/decoded/d_%05d.png", frame));
    const OIIO::ImageBuf same = read_image(format_frame_path(dir_ + "/png/p_%05d.png", frame));
    const double db = compare_images(decoded, same, loose).peak_snr_db;
    worst_db = std::min(worst_db, db);
    if (frame < sample_frames_at_30) {
      const OIIO::ImageBuf next =
          read_image(format_frame_path(dir_ + "/png/p_%05d.png", frame + 1));
      worst_shifted_db =
          std::max(worst_shifted_db, compare_images(decoded, next, loose).peak_snr_db);
    }
  }
  EXPECT_GE(worst_db, 35.0);
  // The threshold bites: one frame off in time is below it.
  EXPECT_LT(worst_shifted_db, 35.0);
  RecordProperty("worst_psnr_db", std::to_string(worst_db));
  RecordProperty("best_shifted_psnr_db", std::to_string(worst_shifted_db));
}

// GIF delays are in hundredths of a second: at 25 frames/s every delay is 4; at 30 they
// are 3 or 4, adding up to the exact time at every frame (to half a hundredth).
TEST_F(Video, GifDecodesInOpenImageIoAndPillowWithItsFramesAndDelays) {
  for (const int rate : {25, 30}) {
    SCOPED_TRACE("--fps-out " + std::to_string(rate));
    const std::string path = dir_ + "/walk" + std::to_string(rate) + ".gif";
    const test::RunResult result = render(path, "--size 160x120 --fps-out " + std::to_string(rate));
    ASSERT_EQ(result.status, 0) << result.err;
    const int frames = int((395LL * rate) / 120) + 1;

    // OpenImageIO: one subimage per frame, 100/delay as its FramesPerSecond, loop forever.
    auto input = OIIO::ImageInput::open(path);
    ASSERT_TRUE(input) << OIIO::geterror();
    EXPECT_EQ(input->spec().get_int_attribute("gif:LoopCount", -1), 0);
    int count = 0;
    long long elapsed_cs = 0;
    while (input->seek_subimage(count, 0)) {
      const OIIO::ImageSpec& spec = input->spec();
      EXPECT_EQ(spec.width, 160);
      const OIIO::ParamValue* rate_attribute = spec.find_attribute("FramesPerSecond");
      ASSERT_NE(rate_attribute, nullptr);
      const int* fps = static_cast<const int*>(rate_attribute->data());  // a rational
      ASSERT_EQ(fps[0], 100);
      const int delay_cs = fps[1];
      elapsed_cs += delay_cs;
      EXPECT_LE(std::abs(elapsed_cs - 100.0 * (count + 1) / rate), 0.5 + 1e-9)
          << "frame " << count << " delay " << delay_cs;
      ++count;
    }
    EXPECT_EQ(count, frames);
    input->close();

    // Pillow: the same count, loop 0 (forever), durations in milliseconds.
    const auto [out, status] = test::shell(
        "/usr/bin/python3 -c \"import sys; from PIL import Image; im = Image.open(sys.argv[1]); "
        "d = []\nfor i in range(im.n_frames):\n im.seek(i); d.append(im.info['duration'])\n"
        "print(im.n_frames, im.info.get('loop'), sum(d), min(d), max(d))\" '" +
        path + "'");
    ASSERT_EQ(status, 0) << "Pillow failed (python3-pil): " << out;
    std::istringstream fields(out);
    int n = 0, loop = -1, total_ms = 0, shortest_ms = 0, longest_ms = 0;
    fields >> n >> loop >> total_ms >> shortest_ms >> longest_ms;
    EXPECT_EQ(n, frames);
    EXPECT_EQ(loop, 0);
    EXPECT_NEAR(total_ms, 1000.0 * frames / rate, 5.0);
    EXPECT_GE(shortest_ms, 10 * int(100 / rate));
    EXPECT_LE(longest_ms, 10 * (int(100 / rate) + 1));
  }
}

// The GIF's frames, composed as a decoder shows them (each frame paints only what changed,
// the rest transparent), look like the PNGs of the same instants. Pillow composes them (as
// ffmpeg and browsers do; OpenImageIO 2.4's GIF reader does not compose transparent pixels
// over the previous frame correctly, and is left to the frame count and delays above).
TEST_F(Video, GifFramesLookLikeThePngs) {
  const std::string path = dir_ + "/walk.gif";
  ASSERT_EQ(render(path, "--size 320x240").status, 0);  // 15 frames/s, a GIF's default
  ASSERT_EQ(render(dir_ + "/png/p_%05d.png", "--size 320x240 --fps 15").status, 0);
  const auto [out, status] = test::shell(
      "/usr/bin/python3 -c \"import sys; from PIL import Image; im = Image.open(sys.argv[1])\n"
      "for i in range(im.n_frames):\n im.seek(i); "
      "im.convert('RGBA').convert('RGB').save(sys.argv[2] % (i + "
      "1))\" '" +
      path + "' '" + dir_ + "/g_%05d.png'");
  ASSERT_EQ(status, 0) << out;
  const CompareThresholds loose{1.0, 100.0, 1.0};
  double worst_db = 1e9, best_shifted_db = 0;
  ASSERT_TRUE(fs::exists(format_frame_path(dir_ + "/g_%05d.png", sample_frames_at_15)));
  ASSERT_FALSE(fs::exists(format_frame_path(dir_ + "/g_%05d.png", sample_frames_at_15 + 1)));
  for (int frame = 1; frame <= sample_frames_at_15; frame += 4) {
    const OIIO::ImageBuf gif = read_image(format_frame_path(dir_ + "/g_%05d.png", frame));
    const OIIO::ImageBuf png = read_image(format_frame_path(dir_ + "/png/p_%05d.png", frame));
    worst_db = std::min(worst_db, compare_images(gif, png, loose).peak_snr_db);
    if (frame > 1) {
      const OIIO::ImageBuf before =
          read_image(format_frame_path(dir_ + "/png/p_%05d.png", frame - 1));
      best_shifted_db = std::max(best_shifted_db, compare_images(gif, before, loose).peak_snr_db);
    }
  }
  // 128 colours and no dithering: about 32 dB at 320x240. (Pillow's first frame, a palette
  // image with a transparent entry, converts to RGBA, hence the two steps above.)
  EXPECT_GE(worst_db, 30.0);
  EXPECT_LT(best_shifted_db, 30.0);
  RecordProperty("worst_psnr_db", std::to_string(worst_db));
}

// Issue 8: a 640x480, 4-second walk as a GIF is under 2 MB with the default settings. With
// the following camera the floor's grid moves under the figure and changes some 16% of the
// pixels in every frame; at 30 frames/s and 256 colours this GIF was 4.2 MB.
TEST_F(Video, FourSecondWalkGifIsUnderTwoMegabytes) {
  KINEMA_REQUIRE_SHARED();
  const std::string path = dir_ + "/walk.gif";
  const test::RunResult result =
      test::run_kinema("render '" + test::shared_path("mocap/cmu/07-walk.asf") + "' '" +
                       test::shared_path("mocap/cmu/07_05-walk.amc") + "' -q --frames 1:480 -o '" +
                       path + "'");  // 480 frames at 120/s: 4 s
  ASSERT_EQ(result.status, 0) << result.err;
  const auto bytes = fs::file_size(path);
  EXPECT_LT(bytes, 2'000'000u);
  RecordProperty("gif_bytes", std::to_string(bytes));
  auto values = probe(path);
  EXPECT_EQ(values["width"], "640");
  EXPECT_EQ(values["height"], "480");
  EXPECT_EQ(values["nb_read_frames"], "60");  // 15 frames/s
}

TEST_F(Video, OddSizesAreRefusedForYuvAndTakenForGif) {
  const test::RunResult odd = render(dir_ + "/odd.mp4", "--size 161x120");
  EXPECT_EQ(odd.status, 2);
  EXPECT_EQ(odd.err, "kinema render: --size: " + dir_ +
                         "/odd.mp4: MP4 in yuv420p needs an even width and height, not 161x120 "
                         "(e.g. 162x120; a .gif takes any size) (see 'kinema render --help')\n");
  const test::RunResult webm = render(dir_ + "/odd.webm", "--size 160x121");
  EXPECT_EQ(webm.status, 2);
  EXPECT_NE(webm.err.find("not 160x121 (e.g. 160x122"), std::string::npos) << webm.err;
  EXPECT_TRUE(entries(dir_).empty());
  const test::RunResult gif = render(dir_ + "/odd.gif", "--size 161x121 --frames 1:40");
  ASSERT_EQ(gif.status, 0) << gif.err;
  auto values = probe(dir_ + "/odd.gif");
  EXPECT_EQ(values["width"], "161");
  EXPECT_EQ(values["height"], "121");
}

TEST_F(Video, OptionsThatDoNotFitAreRefusedBeforeAnythingIsWritten) {
  const std::string path = dir_ + "/v.mp4";
  EXPECT_EQ(render(path, "--transparent").status, 2);
  EXPECT_EQ(render(path, "--shard 0/2").status, 2);
  EXPECT_EQ(render(path, "--frames 1:100:2").status, 2);
  EXPECT_EQ(render(path, "--preset fastest").status, 2);
  EXPECT_EQ(render(dir_ + "/v.gif", "--fps-out 60").status, 2);
  EXPECT_EQ(render(dir_ + "/v_%03d.mp4").status, 2);
  EXPECT_EQ(render(dir_ + "/f_%03d.png", "--fps-out 24").status, 2);
  EXPECT_TRUE(entries(dir_).empty());
}

// A signal in the middle of writing removes the temporary file: nothing is left, and an
// older file under the final name stays as it was.
TEST_F(Video, InterruptedWriteLeavesNoFileUnderTheFinalName) {
  const std::string path = dir_ + "/walk.mp4";
  test::write_text(path, "old");
  for (const int signal_number : {SIGTERM, SIGINT}) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      std::freopen((dir_ + "/../err").c_str(), "w", stderr);
      ::execl(KINEMA_BINARY, KINEMA_BINARY, "render", sample_asf.c_str(), sample_amc.c_str(), "-q",
              "--fps-out", "120", "-o", path.c_str(), nullptr);
      ::_exit(127);
    }
    ASSERT_GT(pid, 0);
    // Wait for the temporary file: the header is written, frames are being encoded.
    bool writing = false;
    for (int waited_ms = 0; waited_ms < 60000 && !writing; waited_ms += 2) {
      for (const std::string& name : entries(dir_))
        if (name.rfind(".walk.mp4.kinema-", 0) == 0) writing = true;
      if (!writing) ::usleep(2000);
    }
    ::usleep(100000);
    ::kill(pid, signal_number);
    int raw = 0;
    ::waitpid(pid, &raw, 0);
    EXPECT_TRUE(writing);
    ASSERT_TRUE(WIFEXITED(raw));
    EXPECT_EQ(WEXITSTATUS(raw), 128 + signal_number) << "it finished before the signal";
    EXPECT_EQ(entries(dir_), std::vector<std::string>{"walk.mp4"});
    EXPECT_EQ(test::read_text(path), "old");
  }
  fs::remove(dir_ + "/../err");
}

TEST_F(Video, AProgressCallbackThatThrowsStopsTheVideoAndLeavesNothing) {
  // How a caller cancels a video (the Python module on Ctrl-C), early or once every frame
  // is rendered and the encoder is finishing: the exception comes back, no file stays.
  struct Cancelled {};
  const Skeleton skeleton = read_asf(sample_asf);
  const Motion motion = read_amc(sample_amc, skeleton);
  ClipOptions clip;
  clip.width = 64;
  clip.height = 48;
  const ClipView view = ClipView::analyse(skeleton, motion, clip);
  Renderer renderer;
  for (const int after : {2, motion.frame_count()}) {
    VideoOptions options;
    options.path = dir_ + "/walk.mp4";
    options.format = VideoFormat::mp4;
    options.progress = [&](const SequenceProgress& now) {
      if (now.frames_written >= after) throw Cancelled{};
    };
    EXPECT_THROW(
        render_video({ClipFrames(view), view.frame_count(), view.options()}, renderer, options),
        Cancelled);
    EXPECT_EQ(entries(dir_), std::vector<std::string>{});
  }
}

TEST_F(Video, FileSizeLimitIsAnErrorAndLeavesNothing) {
  // ulimit -f counts 1024-byte blocks: 20 KB is less than the video needs.
  const std::string path = dir_ + "/walk.mp4";
  const auto [out, status] = test::shell("ulimit -f 20; '" KINEMA_BINARY "' render '" + sample_asf +
                                         "' '" + sample_amc + "' -q -o '" + path + "'");
  EXPECT_EQ(status, 2);
  EXPECT_EQ(out, "kinema: " + path + ": cannot write: File too large\n");
  EXPECT_TRUE(entries(dir_).empty());
}

TEST_F(Video, FullDiskIsAnErrorAndLeavesNothing) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, "size=64k") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
  const test::RunResult result = render(dir_ + "/walk.mp4");
  const std::vector<std::string> left = entries(dir_);
  ::umount(dir_.c_str());
  EXPECT_EQ(result.status, 2);
  EXPECT_EQ(result.err, "kinema: " + dir_ + "/walk.mp4: cannot write: No space left on device\n");
  EXPECT_TRUE(left.empty());
}

// The column of the plot's cursor in frame `path` (a decoded PNG): the column below
// `plot_top` with the most dark pixels (the cursor is a vertical line in the ink colour).
int cursor_column(const std::string& path, int plot_top) {
  const OIIO::ImageBuf image = read_image(path);
  int best = -1, best_count = 0;
  float p[3];
  for (int x = 0; x < image.spec().width; ++x) {
    int count = 0;
    for (int y = plot_top; y < image.spec().height; ++y) {
      image.getpixel(x, y, p, 3);
      count += std::max({p[0], p[1], p[2]}) < 0.3f;
    }
    if (count > best_count) best = x, best_count = count;
  }
  return best;
}

// kinema strip -o NAME.mp4: the two motions side by side over the curve, for as long as the
// longer one lasts, the cursor moving along the curve.
TEST_F(Video, StripVideoLastsAsLongAsTheLongerMotionAndItsCursorMoves) {
  const std::string path = dir_ + "/compare.mp4";
  const test::RunResult result = test::run_kinema("strip '" + sample_asf + "' '" + sample_amc +
                                                  "' --speed 0.8 --cell 160x120 -o '" + path + "'");
  ASSERT_EQ(result.status, 0) << result.err;
  auto values = probe(path);
  EXPECT_EQ(values["codec_name"], "h264");
  // Two cells of 160 and a gap; a title line (24), a cell (120), a gap, the plot (144 and
  // its legend beneath, 72).
  EXPECT_EQ(values["width"], "324");
  EXPECT_EQ(values["height"], "364");
  // Slowed to 0.8: 492 frames, 4.1 s, at 30 frames/s 123 frames.
  EXPECT_EQ(values["nb_read_frames"], "123");
  EXPECT_NEAR(std::stod(values["duration"]), 4.1, 0.002);
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"compare.mp4"});

  fs::create_directory(dir_ + "/decoded");
  const auto [out, status] = test::shell("ffmpeg -v error -i '" + path + "' -vf format=rgb24 '" +
                                         dir_ + "/decoded/d_%04d.png'");
  ASSERT_EQ(status, 0) << out;
  const int plot_top = 24 + 120 + 4;
  const int early = cursor_column(dir_ + "/decoded/d_0010.png", plot_top);
  const int late = cursor_column(dir_ + "/decoded/d_0110.png", plot_top);
  RecordProperty("cursor_early_px", early);
  RecordProperty("cursor_late_px", late);
  EXPECT_GT(late, early + 100);

  // A GIF of the same, and an image format that is not one refused before anything is drawn.
  ASSERT_EQ(test::run_kinema("strip '" + sample_asf + "' '" + sample_amc +
                             "' --speed 2 --cell 80x60 --fps-out 10 -o '" + dir_ + "/c.gif'")
                .status,
            0);
  EXPECT_EQ(probe(dir_ + "/c.gif")["nb_read_frames"], "33");  // the original's 3.3 s at 10/s
}

TEST(VideoFormat, TheExtensionPicksTheFormat) {
  EXPECT_EQ(video_format_for_path("a/walk.mp4"), VideoFormat::mp4);
  EXPECT_EQ(video_format_for_path("WALK.MKV"), VideoFormat::mkv);
  EXPECT_EQ(video_format_for_path("x.webm"), VideoFormat::webm);
  EXPECT_EQ(video_format_for_path("x.gif"), VideoFormat::gif);
  EXPECT_EQ(video_format_for_path("frames_%05d.png"), std::nullopt);
  EXPECT_EQ(video_format_for_path("dir.mp4/frame"), std::nullopt);
  EXPECT_EQ(video_format_for_path("mp4"), std::nullopt);
}

// Labels of a resampled clip count the source's frames: frame 4 at 30 frames/s is 0.133 s,
// the source's frame 16 at 120.
TEST(VideoLabel, CountsTheSourceMotionsFrames) {
  const Skeleton skeleton = read_asf(sample_asf);
  const Motion motion = read_amc(sample_amc, skeleton);
  const Motion resampled = warp_motion(skeleton, motion, fps_warp(motion, 30.0));
  ClipOptions options;
  options.width = 64;
  options.height = 48;
  options.label_frames_per_second = motion.frames_per_second;
  const ClipView view = ClipView::analyse(skeleton, resampled, options);
  EXPECT_EQ(view.label(4), "frame " + std::to_string(motion.first_frame + 16) + "   0.133 s");
  options.label_frames_per_second = 0;
  const ClipView own = ClipView::analyse(skeleton, resampled, options);
  EXPECT_EQ(own.label(4), "frame " + std::to_string(motion.first_frame + 4) + "   0.133 s");
}

}  // namespace
}  // namespace kinema::render
