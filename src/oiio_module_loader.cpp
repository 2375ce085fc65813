#include <mutex>

#include "kinema/module.h"
#include "kinema/oiio_module.h"

namespace kinema {

const OiioModule& oiio_module() {
  static std::once_flag once;
  static const OiioModule* module = nullptr;
  std::call_once(once, [] {
    module = static_cast<const OiioModule*>(
        load_module({oiio_module_file, "KINEMA_OIIO_MODULE", oiio_module_symbol,
                     "formats other than PNG and for kinema diff"},
                    "OpenImageIO", OiioModule::current_version));
  });
  return *module;
}

}  // namespace kinema
