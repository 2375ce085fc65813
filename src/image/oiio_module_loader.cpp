#include "kinema/base/module.h"
#include "kinema/oiio/oiio_module.h"

namespace kinema {

const OiioModule& oiio_module() {
  // Loaded once, thread-safe (a static's initialisation); a failed load is tried again.
  static const OiioModule& module = *static_cast<const OiioModule*>(
      load_module({oiio_module_file, "KINEMA_OIIO_MODULE", oiio_module_symbol, "OpenImageIO",
                   "formats other than PNG and for kinema diff"},
                  OiioModule::current_version));
  return module;
}

}  // namespace kinema
