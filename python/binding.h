// What the parts of the extension _kinema share: the clip as Python holds it, the
// conversion of arguments (every bad one a ValueError naming it), and the bindings each
// source file adds to the module.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kinema/mocap/clip.h"

namespace kinema::python {
namespace py = pybind11;

// A clip as Python holds it: never changed once made (warp and the rest make new ones), so
// that the render thread and any number of Python threads may read it at once.
struct PyClip {
  std::shared_ptr<const Clip> clip;
  std::string name;  // the file it was read from, for titles and repr
};

// A ValueError "argument: what" (for an argument the library does not check itself).
[[noreturn]] void raise_value_error(const std::string& argument, const std::string& what);

// Python values as the library's types, or a ValueError naming `argument`.
double to_double(const char* argument, py::handle value);  // finite
int to_int(const char* argument, py::handle value);
bool to_bool(const char* argument, py::handle value);
std::string to_text(const char* argument, py::handle value);
std::optional<double> to_optional_double(const char* argument, py::handle value);
// A sequence (not a str) of ints, or of strs.
std::vector<int> to_int_list(const char* argument, py::handle value);
std::vector<std::string> to_text_list(const char* argument, py::handle value);

// The frame indices (0 = the clip's first row) that `frames` names: None for every frame,
// a text as `kinema render --frames` takes it, or frame numbers as the clip numbers them
// (AMC's, or from 0 for BVH). InputError (subject "frames") or ValueError otherwise.
std::vector<int> frame_indices(const Clip& clip, py::handle frames);
// The same as --frames text, for a job.
std::string frame_list_text(py::handle frames);

// A NumPy array of `shape` that owns `data` (handed over with a capsule: no copy).
py::array_t<std::uint8_t> owned_array(std::vector<std::uint8_t>&& data,
                                      std::vector<py::ssize_t> shape);
py::array_t<double> owned_array(std::vector<double>&& data, std::vector<py::ssize_t> shape);

// Clip.save's .npy: the clip's joint positions as numpy.save writes them (the GIL held).
void save_npy(const Clip& clip, const std::string& path);

void bind_errors(py::module_& module);
void bind_positions(py::class_<PyClip>& clip);
void bind_clip(py::module_& module);
void bind_renderer(py::module_& module);
void bind_jobs(py::module_& module);
void bind_align(py::module_& module);

}  // namespace kinema::python
