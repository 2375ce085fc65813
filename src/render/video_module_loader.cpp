#include <mutex>

#include "kinema/module.h"
#include "kinema/render/video_module.h"

namespace kinema::render {

const VideoModule& video_module() {
  static std::once_flag once;
  static const VideoModule* module = nullptr;
  std::call_once(once, [] {
    module = static_cast<const VideoModule*>(load_module(
        {video_module_file, "KINEMA_VIDEO_MODULE", video_module_symbol, "video and GIF output"},
        "FFmpeg", VideoModule::current_version));
  });
  return *module;
}

}  // namespace kinema::render
