// kinema.align: which frame of a motion matches each frame of a reference (align.h), as
// `kinema align` finds it, with the motion retimed to the reference's timing.
#include "binding.h"
#include "kinema/align/align.h"
#include "kinema/base/error.h"
#include "kinema/mocap/timewarp.h"

namespace kinema::python {
namespace {

AlignOptions align_options(py::handle joints, double velocity_weight, py::handle window,
                           bool open_end, double max_speed, double smoothing) {
  AlignOptions options;
  if (!joints.is_none())
    options.joints = PyUnicode_Check(joints.ptr()) ? std::vector{to_text("joints", joints)}
                                                   : to_text_list("joints", joints);
  options.velocity_weight = velocity_weight;
  options.window_seconds = to_optional_double("window", window);
  options.open_end = open_end;
  options.max_speed = max_speed;
  options.smoothing_seconds = smoothing;
  options.validate();
  return options;
}

// The alignment as Python gets it: the frame map in each motion's own numbers, as the
// CSV of `kinema align` has it, the summary, and the motion retimed.
py::dict result_dict(const Alignment& a, const PyClip& reference, const PyClip& motion) {
  const Motion& ref = reference.clip->motion;
  const Motion& mot = motion.clip->motion;
  const std::size_t n = a.motion_frames.size();
  std::vector<double> ref_frames(n), mot_frames(n);
  for (std::size_t r = 0; r < n; ++r) {
    ref_frames[r] = ref.first_frame + double(r);
    mot_frames[r] = mot.first_frame + a.motion_frames[r];
  }
  const AlignSummary summary = summarise(a, ref, mot);
  py::dict d;
  d["reference_frames"] = owned_array(std::move(ref_frames), {py::ssize_t(n)});
  d["motion_frames"] = owned_array(std::move(mot_frames), {py::ssize_t(n)});
  d["cost"] = a.cost;
  d["joints"] = a.joints;
  d["window"] = a.window_frames / a.common_frames_per_second;
  d["mean_offset"] = summary.mean_offset_seconds;
  d["largest_offset"] = summary.largest_offset_seconds;
  d["largest_at_frame"] = summary.largest_at_frame;
  Clip aligned = *motion.clip;
  aligned.motion = warp_motion(aligned.skeleton, mot, alignment_warp(a, ref));
  d["aligned"] = PyClip{std::make_shared<const Clip>(std::move(aligned)), motion.name};
  return d;
}

py::dict align(const PyClip& reference, const PyClip& motion, py::handle joints,
               double velocity_weight, py::handle window, bool open_end, double max_speed,
               double smoothing) {
  const AlignOptions options =
      align_options(joints, velocity_weight, window, open_end, max_speed, smoothing);
  Alignment alignment;
  {
    py::gil_scoped_release unlocked;
    alignment = align_clips(*reference.clip, *motion.clip, options);
  }
  if (const std::optional<std::string> edge = band_edge_warning(alignment, reference.clip->motion))
    if (PyErr_WarnEx(PyExc_UserWarning, edge->c_str(), 1) != 0) throw py::error_already_set();
  return result_dict(alignment, reference, motion);
}

}  // namespace

void bind_align(py::module_& m) {
  const AlignOptions defaults;
  m.def("align", &align, py::arg("reference"), py::arg("motion"), py::kw_only(),
        py::arg("joints") = py::none(), py::arg("velocity_weight") = defaults.velocity_weight,
        py::arg("window") = py::none(), py::arg("open_end") = defaults.open_end,
        py::arg("max_speed") = defaults.max_speed,
        py::arg("smoothing") = defaults.smoothing_seconds,
        "Aligns `motion` to `reference` in time as `kinema align` does: dynamic time warping "
        "of their joint positions in the root's frame (position and facing removed, in figure "
        "heights), in a band of `window` seconds (None: a tenth of the longer motion), made "
        "into a smooth monotone curve whose slope stays within 1/max_speed..max_speed.\n\n"
        "  joints: names or 'body', 'arms', 'legs' (None: 'body'); shared by both skeletons\n"
        "  velocity_weight: weight of each joint's velocity beside its position\n"
        "  open_end: the motion is a beginning of the reference\n"
        "  smoothing: the curve's knot spacing in seconds\n\n"
        "Returns a dict: reference_frames and motion_frames (the motion's fractional frame "
        "shown at each reference frame, both in the clips' own numbers, as the CSV of `kinema "
        "align`), cost, joints, window (seconds), mean_offset and largest_offset (seconds, "
        "motion minus reference), largest_at_frame, and aligned: the motion retimed to the "
        "reference's timing (a Clip at the reference's rate). The GIL is released while it "
        "searches.");
}

}  // namespace kinema::python
