// What a video's options are, checked without FFmpeg: the program knows a video file
// from its name and refuses impossible options before the video module (video_module.h)
// is loaded.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <iterator>

#include "kinema/base/error.h"
#include "kinema/base/file_kind.h"
#include "kinema/render/video.h"

namespace kinema::render {

std::optional<VideoFormat> video_format_for_path(std::string_view path) {
  switch (file_kind_for_path(path)) {
    case FileKind::mp4:
      return VideoFormat::mp4;
    case FileKind::mkv:
      return VideoFormat::mkv;
    case FileKind::webm:
      return VideoFormat::webm;
    case FileKind::gif:
      return VideoFormat::gif;
    default:
      return std::nullopt;
  }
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

std::optional<AudioChannels> audio_channels_from_name(std::string_view name) {
  if (name == "mix") return AudioChannels::mix;
  if (name == "split") return AudioChannels::split;
  return std::nullopt;
}

const char* to_string(AudioChannels channels) {
  return channels == AudioChannels::split ? "split" : "mix";
}

namespace {
void check_audio(const VideoOptions& options) {
  if (options.audio.empty()) return;
  if (options.format == VideoFormat::gif)
    fail_at(options.path, 0, "a GIF has no sound; write .mp4, .mkv or .webm for the audio",
            "audio");
  for (const AudioInput& input : options.audio)
    if (!std::isfinite(input.offset_seconds))
      fail_at(input.path, 0, "the audio's offset must be a number of seconds", "audio_offset");
  if (options.audio_channels == AudioChannels::split && options.audio.size() > 2)
    fail_at(options.path, 0,
            "split places two audio inputs, the first on the left channel and the second on "
            "the right, not " +
                std::to_string(options.audio.size()) + " (mix them instead)",
            "audio_channels");
}
}  // namespace

void check_video_options(const VideoOptions& options, int width, int height, bool transparent) {
  const std::string& path = options.path;
  const std::string format = video_format_name(options.format);
  check_audio(options);
  if (transparent)
    fail_at(path, 0, format + " output has no transparency; use .png frames", "transparent");
  if (!(options.frames_per_second > 0) || !std::isfinite(options.frames_per_second))
    fail_at(path, 0, "the frame rate must be a positive number", "fps_out");
  if (options.format == VideoFormat::gif) {
    if (options.frames_per_second > max_gif_frames_per_second)
      fail_at(path, 0,
              "a GIF can show at most 50 frames per second (its delays are in "
              "hundredths of a second, and browsers slow faster ones down)",
              "fps_out");
    return;
  }
  if (width % 2 != 0 || height % 2 != 0) {
    const auto even = [](int n) { return std::to_string(n % 2 ? n + 1 : n); };
    fail_at(path, 0,
            format + " in yuv420p needs an even width and height, not " + std::to_string(width) +
                "x" + std::to_string(height) + " (e.g. " + even(width) + "x" + even(height) +
                "; a .gif takes any size)",
            "size");
  }
  const int max_crf = options.format == VideoFormat::webm ? 63 : 51;
  if (options.crf > max_crf)
    fail_at(path, 0, "the quality (crf) must be 0 to " + std::to_string(max_crf) + " for " + format,
            "crf");
  if (!options.preset.empty()) {
    static constexpr const char* presets[] = {"ultrafast", "superfast", "veryfast", "faster",
                                              "fast",      "medium",    "slow",     "slower",
                                              "veryslow",  "placebo"};
    if (std::find_if(std::begin(presets), std::end(presets),
                     [&](const char* p) { return options.preset == p; }) == std::end(presets))
      fail_at(path, 0,
              "unknown x264 preset '" + options.preset +
                  "' (ultrafast, superfast, veryfast, faster, fast, medium, slow, "
                  "slower, veryslow)",
              "preset");
  }
}

}  // namespace kinema::render
