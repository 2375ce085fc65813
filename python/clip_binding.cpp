// kinema.read and kinema.Clip: a clip read from its files, its joints' world positions,
// warps of it, and writing it back.
#include <filesystem>

#include "binding.h"
#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/text.h"
#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/mocap/bvh/bvh.h"
#include "kinema/mocap/io/clip_jobs.h"
#include "kinema/mocap/io/read_clip.h"
#include "kinema/mocap/kinematics.h"
#include "kinema/mocap/timewarp.h"

namespace kinema::python {
namespace {

// Lenient reading's warnings as Python warnings, once, when the clip is read.
PyClip keep(Clip clip, std::string name) {
  const std::vector<std::string> warnings = std::move(clip.warnings);
  clip.warnings.clear();
  for (const std::string& warning : warnings)
    if (PyErr_WarnEx(PyExc_UserWarning, warning.c_str(), 1) != 0) throw py::error_already_set();
  return {std::make_shared<const Clip>(std::move(clip)), std::move(name)};
}

PyClip read(const std::string& path, std::optional<std::string> motion, py::handle fps,
            bool lenient, const std::string& bvh_translation, py::handle chain, py::handle parents,
            py::handle names) {
  ReadOptions options;
  options.frames_per_second = to_optional_double("fps", fps);
  options.motion.lenient = lenient;
  const std::optional<BvhTranslation> rule = bvh_translation_from_name(bvh_translation);
  if (!rule)
    raise_value_error("bvh_translation", "'" + bvh_translation + "' is not add, replace or auto");
  options.motion.bvh_translation = *rule;
  if (!chain.is_none()) options.chain.chain = to_text("chain", chain);
  if (!parents.is_none()) options.chain.parents = to_int_list("parents", parents);
  if (!names.is_none()) options.chain.joint_names = to_text_list("names", names);
  Clip clip;
  {
    py::gil_scoped_release unlocked;
    clip = read_clip(path, motion.value_or(""), options);
  }
  const std::string& named = clip.format == ClipFormat::bvh || !motion ? path : *motion;
  return keep(std::move(clip), std::filesystem::path(named).filename().string());
}

py::array_t<double> positions(const PyClip& self, py::handle frames) {
  const Clip& clip = *self.clip;
  const std::vector<int> indices = frame_indices(clip, frames);
  const std::size_t joints = clip.skeleton.bones.size();
  std::vector<double> xyz(indices.size() * joints * 3);
  {
    py::gil_scoped_release unlocked;
    Pose pose;
    double* out = xyz.data();
    for (int index : indices) {
      forward_kinematics(clip.skeleton, clip.motion.frame(index), pose);
      for (const Eigen::Vector3d& tip : pose.tip) out = std::copy(tip.data(), tip.data() + 3, out);
    }
  }
  return owned_array(std::move(xyz), {py::ssize_t(indices.size()), py::ssize_t(joints), 3});
}

PyClip warp(const PyClip& self, py::handle speed, py::handle map, py::handle fps) {
  WarpRequest request;
  int given = 0;
  if (!speed.is_none()) request.kind = WarpRequest::Kind::speed, ++given;
  if (!map.is_none()) request.kind = WarpRequest::Kind::map, ++given;
  if (!fps.is_none()) request.kind = WarpRequest::Kind::fps, ++given;
  if (given != 1) raise_value_error("warp", "give one of speed=, map= or fps=");
  if (!speed.is_none()) request.speed = to_double("speed", speed);
  if (!map.is_none()) request.map = to_text("map", map);
  if (!fps.is_none()) request.fps = to_double("fps", fps);
  Clip warped;
  {
    py::gil_scoped_release unlocked;
    warped = warp_clip(*self.clip, request);
  }
  return {std::make_shared<const Clip>(std::move(warped)), self.name};
}

// As `kinema convert` and `kinema warp` write: a BVH clip as BVH, an Acclaim one as AMC
// or, named .bvh, converted; any clip's joint positions as .npy.
void save(const PyClip& self, const std::string& path) {
  const Clip& clip = *self.clip;
  const bool bvh = is_bvh(path, "");
  const std::string extension = lowercase(std::filesystem::path(path).extension().string());
  if (extension == ".npy") return save_npy(clip, path);
  if (bvh && clip.format == ClipFormat::positions)
    throw InputError(
        path + ": joint positions have no rotations to write as BVH; save them as .npy", "path");
  py::gil_scoped_release unlocked;
  if (bvh) return write_clip_as_bvh(path, clip, clip.motion);
  if (extension != ".amc")
    throw InputError(path + ": save writes .amc (an Acclaim clip's motion), .bvh or .npy", "path");
  if (clip.format != ClipFormat::acclaim)
    throw InputError(path + ": only an Acclaim clip is written as AMC; name it .bvh or .npy",
                     "path");
  write_amc(path, clip.motion, clip.skeleton);
}

std::vector<std::string> joint_names(const PyClip& self) {
  std::vector<std::string> names;
  for (const Bone& bone : self.clip->skeleton.bones) names.push_back(bone.name);
  return names;
}

std::vector<int> parents(const PyClip& self) {
  std::vector<int> parents;
  for (const Bone& bone : self.clip->skeleton.bones) parents.push_back(bone.parent);
  return parents;
}

std::string repr(const PyClip& self) {
  const Motion& motion = self.clip->motion;
  return "<kinema.Clip " + self.name + ": " + std::to_string(motion.frame_count()) + " frames at " +
         py::repr(py::float_(motion.frames_per_second)).cast<std::string>() + " frames/s, " +
         std::to_string(self.clip->skeleton.bones.size()) + " joints>";
}

const char* format_name(const PyClip& self) {
  switch (self.clip->format) {
    case ClipFormat::bvh:
      return "bvh";
    case ClipFormat::positions:
      return "positions";
    case ClipFormat::acclaim:
      break;
  }
  return "acclaim";
}

}  // namespace

void bind_clip(py::module_& m) {
  py::class_<PyClip> clip(m, "Clip",
                          "A skeleton with its motion, as read by kinema.read. Never changed once "
                          "made (warp returns a new clip), so any thread may use it.");
  clip.def_property_readonly(
          "fps", [](const PyClip& c) { return c.clip->motion.frames_per_second; },
          "Frames per second, as read (the fps given to read, or what the file records)")
      .def_property_readonly(
          "frame_count", [](const PyClip& c) { return c.clip->motion.frame_count(); },
          "The number of frames")
      .def_property_readonly(
          "first_frame", [](const PyClip& c) { return c.clip->motion.first_frame; },
          "The number of the first frame (AMC's own, or 0 for BVH); frame arguments count "
          "from it")
      .def_property_readonly(
          "duration", [](const PyClip& c) { return c.clip->motion.duration_seconds(); },
          "Seconds from the first frame to the last")
      .def_property_readonly("joint_names", &joint_names,
                             "The joints' (bones') names, in the order of positions()")
      .def_property_readonly("parents", &parents,
                             "Each joint's parent index into joint_names, -1 for a root")
      .def_property_readonly("format", &format_name,
                             "'acclaim' (ASF + AMC), 'bvh' or 'positions' (Clip.from_positions)")
      .def_property_readonly(
          "name", [](const PyClip& c) { return c.name; }, "The file it was read from")
      .def("positions", &positions, py::arg("frames") = py::none(),
           "Each joint's world position (its bone's tip) at each frame: a float64 array "
           "(frames, joints, 3), the joints and numbers `kinema positions` writes. `frames`: "
           "None (every frame), a text as `kinema render --frames` takes it ('1:300:10'), or "
           "frame numbers. Releases the GIL.")
      .def("warp", &warp, py::kw_only(), py::arg("speed") = py::none(), py::arg("map") = py::none(),
           py::arg("fps") = py::none(),
           "A retimed clip, as `kinema warp` makes it: one of speed= (2: twice as fast), "
           "map= ('OLD:NEW,...' frame pins) or fps= (resampled to that rate, the same "
           "duration). Translations are interpolated linearly, rotations by slerp.")
      .def("save", &save, py::arg("path"),
           "Writes the clip whole or not at all: .bvh as BVH (an Acclaim clip converted as "
           "`kinema convert` does), .amc as an AMC motion (of an Acclaim clip; its ASF is the "
           "one it was read with), .npy as its positions() (float64, (frames, joints, 3)).")
      .def("__repr__", &repr);
  bind_positions(clip);
  m.def("read", &read, py::arg("path"), py::arg("motion") = py::none(), py::kw_only(),
        py::arg("fps") = py::none(), py::arg("lenient") = false,
        py::arg("bvh_translation") = bvh_translation_name(MotionReadOptions{}.bvh_translation),
        py::arg("chain") = py::none(), py::arg("parents") = py::none(),
        py::arg("names") = py::none(),
        "Reads a clip: read('walk.bvh'), read('07.asf', '07_05.amc'), or joint positions: "
        "read('joints.npy', chain='t2m') (.npy of (frames, joints, 3), or the CSV of "
        "Clip.save / `kinema positions`). fps: the motion's frames per second (default: what "
        "the file records, else 120). lenient: read damaged motion data with a UserWarning, as "
        "`kinema --lenient`. bvh_translation: what a BVH joint's position channels mean beside "
        "its OFFSET, 'add', 'replace' or 'auto' (docs/bvh-dialects.md). chain: a preset of "
        "joint positions' joints (t2m, smpl, h36m), or parents: each joint's parent, -1 for a "
        "root; names: their names. kinema.InputError ('path:line: what is wrong') on bad "
        "input.");
}

}  // namespace kinema::python
