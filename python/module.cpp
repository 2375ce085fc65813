// The extension kinema._kinema: the module's parts (binding.h), and what a host of kinema's
// loadable modules must do that the program does by being the program.
#include "kinema/base/module.h"

#include <dlfcn.h>

#include <filesystem>

#include "binding.h"
#include "keywords.h"

namespace kinema::python {
namespace {

// The OpenImageIO and video modules call back into their host for kinema's own functions
// (kinema/base/module.h). Python loads this extension with RTLD_LOCAL, which hides them:
// loaded again as RTLD_GLOBAL they are there for the modules. And the modules are beside
// this file (the build tree links them there; `cmake --install` puts them there), not
// beside the program, which is the interpreter.
void host_the_modules() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&host_the_modules), &info) == 0 || !info.dli_fname)
    return;
  dlopen(info.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_GLOBAL);
  set_module_directory(std::filesystem::path(info.dli_fname).parent_path().string());
}

template <class T>
py::array_t<T> owned(std::vector<T>&& data, std::vector<py::ssize_t> shape) {
  auto* owner = new std::vector<T>(std::move(data));
  py::capsule free_when_done(owner, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, owner->data(), free_when_done);
}

}  // namespace

py::array_t<std::uint8_t> owned_array(std::vector<std::uint8_t>&& data,
                                      std::vector<py::ssize_t> shape) {
  return owned(std::move(data), std::move(shape));
}

py::array_t<double> owned_array(std::vector<double>&& data, std::vector<py::ssize_t> shape) {
  return owned(std::move(data), std::move(shape));
}

}  // namespace kinema::python

PYBIND11_MODULE(_kinema, m) {
  namespace kp = kinema::python;
  m.doc() =
      "kinema's library from Python: clips read from ASF+AMC and BVH, their joint positions, "
      "warps and alignments, frames rendered into NumPy arrays, and the render, still, strip "
      "and diff jobs of the kinema program.";
  kp::host_the_modules();
  kp::bind_errors(m);
  kp::bind_clip(m);
  kp::bind_renderer(m);
  kp::bind_jobs(m);
  kp::bind_align(m);
  kp::bind_keywords(m);
}
