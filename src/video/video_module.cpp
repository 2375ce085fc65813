// The module kinema_video.so (video_module.h): FFmpeg's part of kinema, loaded by the
// program on first use. Its one exported function returns the table.
#include "kinema/video/video_module.h"

extern "C" __attribute__((visibility("default"))) const kinema::render::VideoModule*
kinema_video_module() {
  static const kinema::render::VideoModule module{kinema::render::VideoModule::current_version,
                                                  &kinema::render::render_video,
                                                  &kinema::render::write_video};
  return &module;
}
