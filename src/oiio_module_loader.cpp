#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>

#include "kinema/error.h"
#include "kinema/oiio_module.h"

namespace kinema {
namespace {

// Beside the running program (/proc/self/exe), unless KINEMA_OIIO_MODULE names the file.
std::string module_path() {
  if (const char* path = std::getenv("KINEMA_OIIO_MODULE"); path && *path) return path;
  std::error_code error;
  const std::filesystem::path program = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return oiio_module_file;
  return (program.parent_path() / oiio_module_file).string();
}

const OiioModule* load() {
  const std::string path = module_path();
  const auto fail = [&](const std::string& why) -> const OiioModule* {
    throw InputError(path + ": cannot load kinema's OpenImageIO module, needed for formats " +
                     "other than PNG and for kinema diff: " + why);
  };
  if (!std::filesystem::exists(path)) fail("no such file (it is built beside the kinema program)");
  // RTLD_NOW: a symbol missing from the program shows here, not in the middle of a run.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) fail(dlerror());
  const auto entry = reinterpret_cast<const OiioModule* (*)()>(dlsym(handle, oiio_module_symbol));
  if (!entry) fail(std::string("no ") + oiio_module_symbol + " in it");
  const OiioModule* module = entry();
  if (!module || module->version != OiioModule::current_version)
    fail("it is from another build of kinema");
  return module;  // never unloaded: OpenImageIO keeps threads and caches to the end
}

}  // namespace

const OiioModule& oiio_module() {
  static std::once_flag once;
  static const OiioModule* module = nullptr;
  std::call_once(once, [] { module = load(); });
  return *module;
}

}  // namespace kinema
