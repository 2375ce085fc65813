#include "kinema/base/module.h"
#include "kinema/video/video_module.h"

namespace kinema::render {

const VideoModule& video_module() {
  // Loaded once, thread-safe (a static's initialisation); a failed load is tried again.
  static const VideoModule& module = *static_cast<const VideoModule*>(
      load_module({video_module_file, "KINEMA_VIDEO_MODULE", video_module_symbol, "FFmpeg",
                   "video and GIF output"},
                  VideoModule::current_version));
  return module;
}

}  // namespace kinema::render
