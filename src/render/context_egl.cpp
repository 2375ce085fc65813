// The EGL backend: a context with no surface (EGL_KHR_surfaceless_context) on a display of
// EGL_MESA_platform_surfaceless (llvmpipe: no display server, no GPU, no /dev/dri), or, for
// egl-gpu, of EGL_EXT_platform_device on the first device that is not Mesa's software one.
// Everything is drawn into framebuffer objects, so no surface is ever made.
//
// Through glvnd (libEGL.so.1), which hands the calls to the vendor that owns the platform
// (Mesa's libEGL_mesa.so.0 for surfaceless). eglGetProcAddress gives core OpenGL functions
// as well as extensions (EGL_KHR_get_all_proc_addresses, or EGL 1.5), so gl.h loads through it.
#include "gl.h"
// clang-format off
#include <EGL/egl.h>
#include <EGL/eglext.h>
// clang-format on
#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "context.h"

namespace kinema::render {
namespace {

void* proc_address(const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); }

// Whether the space-separated list `extensions` names `name` (whole words only).
bool has_extension(const char* extensions, std::string_view name) {
  if (!extensions) return false;
  const std::string_view list(extensions);
  for (std::size_t start = 0; start < list.size();) {
    const std::size_t end = std::min(list.find(' ', start), list.size());
    if (list.substr(start, end - start) == name) return true;
    start = end + 1;
  }
  return false;
}

std::runtime_error egl_error(const std::string& what) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", unsigned(eglGetError()));
  return std::runtime_error(what + " (EGL error " + code + ")");
}

template <typename Function>
Function egl_function(const char* name) {
  auto* function = reinterpret_cast<Function>(eglGetProcAddress(name));
  if (!function) throw std::runtime_error(std::string("EGL has no ") + name);
  return function;
}

// A platform display is one per process (eglGetPlatformDisplay gives the same handle
// again), and eglTerminate ends it for every context on it: count the users, terminate
// when the last one goes.
std::mutex displays_mutex;
std::map<EGLDisplay, int> display_users;  // under displays_mutex

// Keeps Mesa's DRI driver (swrast_dri.so, loaded by eglInitialize) in memory until the
// process ends, instead of unloading it at the last eglTerminate. Mesa 22.3 leaves 112 bytes
// in 2 allocations behind when it unloads the driver; once the module is gone they are
// leaks from an unnamed module, which LeakSanitizer reports and no suppression can name.
// Resident, they stay reachable from the driver's globals. It also spares a batch run that
// ends its last context and opens another the driver's reload.
void keep_dri_driver_loaded() {
  std::vector<std::string> drivers;  // dlopen is not called while dl_iterate_phdr holds its lock
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* found) {
        const std::string_view name = info->dlpi_name ? info->dlpi_name : "";
        if (name.ends_with("_dri.so"))
          static_cast<std::vector<std::string>*>(found)->emplace_back(name);
        return 0;
      },
      &drivers);
  for (const std::string& driver : drivers)
    dlopen(driver.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
}

void initialize(EGLDisplay display) {
  const std::lock_guard<std::mutex> lock(displays_mutex);
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) throw egl_error("eglInitialize failed");
  if (display_users.empty()) keep_dri_driver_loaded();
  ++display_users[display];
}

void release(EGLDisplay display) {
  const std::lock_guard<std::mutex> lock(displays_mutex);
  if (--display_users[display] == 0) {
    display_users.erase(display);
    eglTerminate(display);
  }
}

// The display of the surfaceless platform, or of the first hardware device; `platform`
// says which, for GlInfo.
EGLDisplay open_display(bool gpu, std::string& platform) {
  // Client extensions: queried without a display (EGL 1.5, EGL_EXT_client_extensions).
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!client) throw egl_error("EGL has no client extensions (EGL_EXT_client_extensions)");
  if (!has_extension(client, "EGL_EXT_platform_base")) {
    throw std::runtime_error("EGL lacks EGL_EXT_platform_base");
  }
  const auto get_display =
      egl_function<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  if (!gpu) {
    if (!has_extension(client, "EGL_MESA_platform_surfaceless")) {
      throw std::runtime_error("EGL lacks EGL_MESA_platform_surfaceless (Mesa's libEGL_mesa)");
    }
    platform = "EGL_MESA_platform_surfaceless";
    const EGLDisplay display =
        get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display == EGL_NO_DISPLAY) throw egl_error("no surfaceless EGL display");
    return display;
  }
  if (!has_extension(client, "EGL_EXT_platform_device")) {
    throw std::runtime_error("EGL lacks EGL_EXT_platform_device");
  }
  // EGL_EXT_device_base is the older name of enumeration and query together.
  if (!has_extension(client, "EGL_EXT_device_enumeration") &&
      !has_extension(client, "EGL_EXT_device_base")) {
    throw std::runtime_error("EGL lacks EGL_EXT_device_enumeration");
  }
  const auto query_devices = egl_function<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
  const auto query_string = egl_function<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
  EGLint count = 0;
  if (!query_devices(0, nullptr, &count)) throw egl_error("eglQueryDevicesEXT failed");
  std::vector<EGLDeviceEXT> devices(std::size_t(std::max(count, 0)));
  if (count > 0 && !query_devices(count, devices.data(), &count)) {
    throw egl_error("eglQueryDevicesEXT failed");
  }
  for (EGLint i = 0; i < count; ++i) {
    const char* extensions = query_string(devices[std::size_t(i)], EGL_EXTENSIONS);
    if (has_extension(extensions, "EGL_MESA_device_software")) continue;
    const char* file = has_extension(extensions, "EGL_EXT_device_drm")
                           ? query_string(devices[std::size_t(i)], EGL_DRM_DEVICE_FILE_EXT)
                           : nullptr;
    platform = "EGL_EXT_platform_device, device " + std::to_string(i) + " of " +
               std::to_string(count) + (file ? std::string(" ") + file : std::string());
    const EGLDisplay display =
        get_display(EGL_PLATFORM_DEVICE_EXT, devices[std::size_t(i)], nullptr);
    if (display == EGL_NO_DISPLAY) throw egl_error("no EGL display on " + platform);
    return display;
  }
  throw std::runtime_error("no hardware EGL device (" + std::to_string(count) +
                           " device(s), all software)");
}

class EglContext final : public GlContext {
 public:
  explicit EglContext(bool gpu) {
    std::string platform;
    display_ = open_display(gpu, platform);
    initialize(display_);
    try {
      create(gpu, platform);
    } catch (...) {
      if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
      release(display_);
      throw;
    }
  }

  ~EglContext() override {
    if (eglGetCurrentContext() == context_) {
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    eglDestroyContext(display_, context_);
    release(display_);
  }

  void make_current() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      throw egl_error("eglMakeCurrent failed");
    }
  }

 private:
  void create(bool gpu, const std::string& platform) {
    const char* extensions = eglQueryString(display_, EGL_EXTENSIONS);
    for (const char* needed : {"EGL_KHR_surfaceless_context", "EGL_KHR_create_context"}) {
      if (!has_extension(extensions, needed)) {
        throw std::runtime_error("EGL display lacks " + std::string(needed));
      }
    }
    if (!eglBindAPI(EGL_OPENGL_API)) throw egl_error("EGL cannot bind desktop OpenGL");
    // No config is needed for a context that never draws to a surface
    // (EGL_KHR_no_config_context); otherwise any config that renders OpenGL.
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!has_extension(extensions, "EGL_KHR_no_config_context")) {
      const EGLint wanted[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
      EGLint found = 0;
      if (!eglChooseConfig(display_, wanted, &config, 1, &found) || found < 1) {
        throw egl_error("no EGL config renders OpenGL");
      }
    }
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION_KHR,
                                 3,
                                 EGL_CONTEXT_MINOR_VERSION_KHR,
                                 3,
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK_KHR,
                                 EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT_KHR,
                                 EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, attributes);
    if (context_ == EGL_NO_CONTEXT) {
      throw egl_error("EGL could not create an OpenGL 3.3 core-profile context");
    }
    make_current();
    finish_setup(gpu ? GlBackend::egl_gpu : GlBackend::egl, platform, &proc_address);
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<GlContext> make_egl_context(bool gpu) { return std::make_unique<EglContext>(gpu); }

}  // namespace kinema::render
