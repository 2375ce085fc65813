// The module kinema_oiio.so (oiio_module.h): OpenImageIO's part of kinema, loaded by the
// program on first use. Its one exported function returns the table.
#include "kinema/oiio/oiio_module.h"

#include "kinema/oiio/diff_job.h"
#include "kinema/oiio/image_oiio.h"

extern "C" __attribute__((visibility("default"))) const kinema::OiioModule* kinema_oiio_module() {
  static const kinema::OiioModule module{kinema::OiioModule::current_version,
                                         &kinema::check_oiio_writable_format, &kinema::encode_image,
                                         &kinema::run_diff};
  return &module;
}
