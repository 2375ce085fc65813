// FFmpeg on demand. Loading Debian's FFmpeg libraries (they pull in x265, SVT-AV1, rav1e,
// OpenCL, speech synthesis and their trees, all bound at load) costs more than `kinema
// --version` or `kinema info` takes in all (bench/RESULTS.md, "Modules loaded on demand").
// So the `kinema` program does not link them: the
// video writers of video.h are the module kinema_video.so, loaded (module.h) the first time
// a video is written, from beside the program or from the path in KINEMA_VIDEO_MODULE.
// What needs no FFmpeg (video.h's formats, defaults and check_video_options) stays in the
// program. Tests link the library kinema_video directly.
#pragma once

#include <functional>

#include "kinema/image/image.h"
#include "kinema/video/video.h"

namespace kinema::render {

// What the module provides: video.h's two writers.
struct VideoModule {
  // Raised when this table changes, so that a program never calls into a module of
  // another build.
  static constexpr int current_version = 2;  // 2: VideoOptions::audio, VideoFrames
  int version = current_version;
  SequenceSummary (*render_video)(const VideoFrames& frames, Renderer& renderer,
                                  const VideoOptions& options);
  SequenceSummary (*write_video)(const VideoOptions& options, int width, int height,
                                 int frame_count, const std::function<Image(int)>& frame_at);
};

// The module's one exported function, which returns its table.
extern "C" const VideoModule* kinema_video_module();
inline constexpr const char* video_module_symbol = "kinema_video_module";
inline constexpr const char* video_module_file = "kinema_video.so";

// The module's table, loading it on the first call (thread-safe). InputError naming the
// file when it is missing or cannot be loaded. The host's side, defined in kinema_render
// (src/render/video_module_loader.cpp): the module itself is the function above.
const VideoModule& video_module();

}  // namespace kinema::render
