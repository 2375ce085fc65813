// What a video's options are, checked without FFmpeg: the program knows a video file
// from its name and refuses impossible options before the video module (video_module.h)
// is loaded.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <iterator>

#include "kinema/error.h"
#include "kinema/render/video.h"

namespace kinema::render {

std::optional<VideoFormat> video_format_for_path(std::string_view path) {
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.rfind('/');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash))
    return std::nullopt;
  std::string extension;
  for (char c : path.substr(dot + 1)) extension += char(std::tolower((unsigned char)c));
  if (extension == "mp4") return VideoFormat::mp4;
  if (extension == "mkv") return VideoFormat::mkv;
  if (extension == "webm") return VideoFormat::webm;
  if (extension == "gif") return VideoFormat::gif;
  return std::nullopt;
}

double default_frames_per_second(VideoFormat format) {
  return format == VideoFormat::gif ? 15.0 : 30.0;
}

const char* video_format_name(VideoFormat format) {
  switch (format) {
    case VideoFormat::mp4:
      return "MP4";
    case VideoFormat::mkv:
      return "MKV";
    case VideoFormat::webm:
      return "WebM";
    case VideoFormat::gif:
      return "GIF";
  }
  return "video";
}

void check_video_options(const VideoOptions& options, int width, int height, bool transparent) {
  const std::string& path = options.path;
  const std::string format = video_format_name(options.format);
  if (transparent) fail_at(path, 0, format + " output has no transparency; use .png frames");
  if (!(options.frames_per_second > 0) || !std::isfinite(options.frames_per_second))
    fail_at(path, 0, "the frame rate must be a positive number");
  if (options.format == VideoFormat::gif) {
    if (options.frames_per_second > max_gif_frames_per_second)
      fail_at(path, 0,
              "a GIF can show at most 50 frames per second (its delays are in "
              "hundredths of a second, and browsers slow faster ones down)");
    return;
  }
  if (width % 2 != 0 || height % 2 != 0) {
    const auto even = [](int n) { return std::to_string(n % 2 ? n + 1 : n); };
    fail_at(path, 0,
            format + " in yuv420p needs an even width and height, not " + std::to_string(width) +
                "x" + std::to_string(height) + " (e.g. " + even(width) + "x" + even(height) +
                "; a .gif takes any size)");
  }
  const int max_crf = options.format == VideoFormat::webm ? 63 : 51;
  if (options.crf > max_crf)
    fail_at(path, 0,
            "the quality (crf) must be 0 to " + std::to_string(max_crf) + " for " + format);
  if (!options.preset.empty()) {
    static constexpr const char* presets[] = {"ultrafast", "superfast", "veryfast", "faster",
                                              "fast",      "medium",    "slow",     "slower",
                                              "veryslow",  "placebo"};
    if (std::find_if(std::begin(presets), std::end(presets),
                     [&](const char* p) { return options.preset == p; }) == std::end(presets))
      fail_at(path, 0,
              "unknown x264 preset '" + options.preset +
                  "' (ultrafast, superfast, veryfast, faster, fast, medium, slow, "
                  "slower, veryslow)");
  }
}

}  // namespace kinema::render
