// kinema.render, kinema.still, kinema.strip and kinema.diff: the library's jobs (RenderJob
// and SceneJob, StillJob, StripJob, DiffJob), which `kinema render`, `kinema still`,
// `kinema strip` and `kinema diff` run, so that they write the same files.
#include <filesystem>
#include <tuple>

#include "binding.h"
#include "gl_worker.h"
#include "keywords.h"
#include "kinema/base/cpu.h"
#include "kinema/base/error.h"
#include "kinema/base/shard.h"
#include "kinema/oiio/diff_job.h"
#include "kinema/oiio/oiio_module.h"

namespace kinema::python {
namespace {

render::GlBackend to_backend(const std::string& gl) {
  const std::optional<render::GlBackend> backend = render::parse_gl_backend(gl);
  if (!backend || !render::gl_backend_built(*backend))
    raise_value_error("gl", "'" + gl + "' is not a backend this kinema has");
  return *backend;
}

int to_threads(py::handle threads) {
  const int count = to_int("threads", threads);
  if (count < 1 || count > 256) raise_value_error("threads", "must be 1 to 256");
  return count;
}

Shard to_shard(py::handle shard) {
  if (shard.is_none()) return {};
  try {
    return parse_shard(to_text("shard", shard));
  } catch (const InputError& e) {
    throw InputError(e.what(), "shard");
  }
}

// Lenient reading's and the scene's warnings, as Python warnings (the GIL held).
void warn_in_python(const std::vector<std::string>& warnings) {
  for (const std::string& warning : warnings)
    if (PyErr_WarnEx(PyExc_UserWarning, warning.c_str(), 1) != 0) throw py::error_already_set();
}

py::dict summary_dict(const render::JobSummary& s) {
  py::dict d;
  d["frames_to_render"] = s.frames_to_render;
  d["skipped"] = s.skipped;
  d["frames_written"] = s.frames_written;
  d["bytes_written"] = s.bytes_written;
  d["seconds"] = s.seconds;
  return d;
}

// `clips`: a Clip, or a sequence of them (one: as a Clip; more: one scene).
std::vector<PyClip> to_clips(const char* argument, py::handle clips) {
  if (py::isinstance<PyClip>(clips)) return {clips.cast<PyClip>()};
  if (!PySequence_Check(clips.ptr()) || PyUnicode_Check(clips.ptr()))
    raise_value_error(argument,
                      "expected a Clip or a sequence of them, not " + std::string(py::repr(clips)));
  std::vector<PyClip> list;
  for (py::handle clip : py::reinterpret_borrow<py::sequence>(clips)) {
    if (!py::isinstance<PyClip>(clip))
      raise_value_error(argument, "expected Clips, not " + std::string(py::repr(clip)));
    list.push_back(clip.cast<PyClip>());
  }
  if (list.empty()) raise_value_error(argument, "no clip to render");
  return list;
}

// Each named as the CLI names a motion: by its file's stem.
std::vector<render::SceneInput> scene_inputs(const std::vector<PyClip>& clips) {
  std::vector<render::SceneInput> inputs;
  for (const PyClip& clip : clips)
    inputs.push_back({"", "", clip.clip, std::filesystem::path(clip.name).stem().string()});
  return inputs;
}

// The keywords `table` has, taken out of `kwargs`.
template <class Target>
py::kwargs take_keywords(py::kwargs& kwargs, const Keywords<Target>& table) {
  py::kwargs taken;
  for (const Keyword<Target>& keyword : table)
    if (kwargs.contains(keyword.name)) {
      taken[keyword.name] = kwargs[keyword.name];
      PyDict_DelItemString(kwargs.ptr(), keyword.name);
    }
  return taken;
}

py::dict render_to_files(py::handle clips, const std::string& output, py::handle threads,
                         py::handle shard, const std::string& gl, const py::object& progress,
                         py::kwargs kwargs) {
  const std::vector<PyClip> list = to_clips("clip", clips);
  const py::kwargs scene_kwargs = take_keywords(kwargs, scene_keywords());
  render::SceneJob scene;
  scene.motions = scene_inputs(list);
  apply_keywords(scene_kwargs, scene, "render", {&scene_keywords()});
  render::RenderJob& job = scene.output;
  job.source = list.front().clip;
  job.output_pattern = output;
  apply_keywords(kwargs, job, "render", {&view_keywords(), &render_keywords()});
  if (kwargs.contains("start_number") && !job.frames.number_by_index)
    raise_value_error("start_number", "goes with number='index'");
  const bool one = list.size() == 1;
  if (one)
    job.validate();
  else
    scene.validate();
  render::JobRun run;
  run.gl = to_backend(gl);
  run.threads = to_threads(threads);
  run.shard = to_shard(shard);
  int todo = 0;
  run.started = [&](int frames_to_render) { todo = frames_to_render; };
  run.progress = [&](const render::SequenceProgress& now) {
    check_interrupted();
    if (progress.is_none()) return;
    py::gil_scoped_acquire locked;
    progress(now.frames_written, todo);
  };
  std::vector<std::string> warnings;
  run.warn = [&](const std::string& w) { warnings.push_back(w); };
  render::JobSummary summary;
  run_on_render_thread(run.gl, [&](std::unique_ptr<render::Renderer>& renderer) {
    summary = one ? job.run(renderer, run) : scene.run(renderer, run);
  });
  warn_in_python(warnings);
  return summary_dict(summary);
}

py::none still_to_file(py::handle clips, const std::string& output, const std::string& gl,
                       const py::kwargs& kwargs) {
  render::StillJob job;
  job.motions = scene_inputs(to_clips("clip", clips));
  job.output_path = output;
  std::tie(job.still.clip.width, job.still.clip.height) =
      render::default_still_size(int(job.motions.size()));
  apply_keywords(kwargs, job, "still", {&still_keywords()});
  job.validate();
  const render::GlBackend backend = to_backend(gl);
  std::vector<std::string> warnings;
  run_on_render_thread(backend, [&](std::unique_ptr<render::Renderer>& renderer) {
    check_interrupted();
    job.run(renderer, backend, [&](const std::string& w) { warnings.push_back(w); });
  });
  warn_in_python(warnings);
  return py::none();
}

void strip_to_file(const PyClip& clip, const std::string& output, const std::string& gl,
                   bool lenient, const py::object& progress, const py::kwargs& kwargs) {
  render::StripJob job;
  job.source = clip.clip;
  job.source_name = clip.name;
  job.output_path = output;
  job.reading.lenient = lenient;
  apply_keywords(kwargs, job, "strip", {&strip_keywords()});
  job.validate();
  std::vector<std::string> warnings;
  render::StripRun run;
  run.gl = to_backend(gl);
  run.warn = [&](const std::string& w) { warnings.push_back(w); };
  run.progress = [&](int done, int total) {
    check_interrupted();
    if (progress.is_none()) return;
    py::gil_scoped_acquire locked;
    progress(done, total);
  };
  run_on_render_thread(
      run.gl, [&](std::unique_ptr<render::Renderer>& renderer) { job.run(renderer, run); });
  warn_in_python(warnings);
}

py::dict outcome_dict(const DiffOutcome& o, bool directories) {
  py::dict d;
  d["passed"] = o.status == 0;
  if (directories) {
    d["pairs_passed"] = o.passed;
    d["pairs_warned"] = o.warned;
    d["pairs_failed"] = o.failed;
    d["pairs_missing"] = o.missing;
    d["pairs_added"] = o.added;
    return d;
  }
  const CompareResult& r = o.images;
  d["warned"] = r.warned;
  d["mean_error"] = r.mean_error;
  d["rms_error"] = r.rms_error;
  d["peak_snr_db"] = r.peak_snr_db;
  d["max_error"] = r.max_error;
  d["max_at"] = py::make_tuple(r.max_x, r.max_y, r.max_channel);
  d["pixels_over"] = r.pixels_over;
  d["pixels_over_warn"] = r.pixels_over_warn;
  d["pixel_count"] = r.pixel_count;
  d["percent_over"] = r.percent_over();
  d["alpha_ignored"] = r.alpha_ignored;
  return d;
}

py::dict diff(const std::string& a, const std::string& b, double fail, double failpercent,
              double hardfail, double warn, double warnpercent, double hardwarn,
              std::optional<std::string> output, std::optional<std::string> junit,
              std::optional<std::string> html, bool allow_new, bool update, bool force,
              bool verbose, py::handle threads) {
  DiffJob job;
  job.a_path = a;
  job.b_path = b;
  job.thresholds = {fail, failpercent, hardfail, warn, warnpercent, hardwarn};
  job.output_path = output.value_or("");
  job.junit_path = junit.value_or("");
  job.html_dir = html.value_or("");
  job.allow_new = allow_new;
  job.update = update;
  job.force = force;
  job.verbose = verbose;
  job.threads = to_threads(threads);
  job.resolve();
  DiffOutcome outcome;
  {
    py::gil_scoped_release unlocked;
    outcome = oiio_module().run_diff(job);
  }
  return outcome_dict(outcome, job.directories);
}

}  // namespace

void bind_jobs(py::module_& m) {
  const std::string render_doc =
      "Renders `clip` to files as `kinema render` does, through the same job (RenderJob): "
      "one image per frame (output a pattern with a %d field, e.g. 'out/frame_%05d.png'; "
      ".png, .jpg, .tif, .exr) or one video (.mp4, .mkv, .webm, .gif), whole or not at all. "
      "`clip` may be a list of clips: ground truth first, then predictions, drawn together "
      "and synchronised by time, as `kinema render gt.bvh pred.bvh` draws them (SceneJob; "
      "each is resampled to the video's fps_out, or for frames to the first clip's rate, "
      "and frames are then counted from 0). Keywords, with their defaults:\n\n" +
      describe_keywords(view_keywords()) + describe_keywords(render_keywords()) +
      "With several clips:\n" + describe_keywords(scene_keywords()) +
      "  threads: encoder and writer threads (default: the CPUs this process may use)\n"
      "  shard=None: 'I/N', render only that block of the frames\n"
      "  gl='auto': the OpenGL backend\n"
      "  progress=None: called as progress(frames_written, frames_to_render) on kinema's "
      "render thread, with the GIL\n\n"
      "Returns frames_to_render, skipped, frames_written, bytes_written and seconds. Runs on "
      "the process's render thread (calls from several threads are served one at a time), "
      "the GIL released. Ctrl-C raises KeyboardInterrupt after the frames in hand are "
      "written; no temporary file stays (an unfinished video is removed).";
  m.def("render", &render_to_files, py::arg("clip"), py::arg("output"), py::kw_only(),
        py::arg("threads") = usable_cpu_count(), py::arg("shard") = py::none(),
        py::arg("gl") = "auto", py::arg("progress") = py::none(), render_doc.c_str());
  const std::string still_doc =
      "Writes one picture of a whole motion as `kinema still` does (StillJob): its poses "
      "strobed along the path or laid out as a filmstrip, for a paper's figure; a list of "
      "clips makes a row each, at one scale. An image (.png or any format kinema writes). "
      "Keywords:\n\n" +
      describe_keywords(still_keywords()) +
      "  gl='auto': the OpenGL backend\n\n"
      "Runs on the process's render thread, the GIL released.";
  m.def("still", &still_to_file, py::arg("clip"), py::arg("output"), py::kw_only(),
        py::arg("gl") = "auto", still_doc.c_str());
  const std::string strip_doc =
      "Writes a before/after strip of `clip` as `kinema strip` does (StripJob): an image "
      "(.png or any format kinema writes) or a video (.mp4, .mkv, .webm, .gif). One of "
      "speed=, map=, fps= (a warp of the clip) or after= (other motions, a row each). "
      "Keywords:\n\n" +
      describe_keywords(strip_keywords()) +
      "  gl='auto': the OpenGL backend\n  lenient=False: read the after motions leniently\n"
      "  progress=None: called as progress(done, total) as each video frame, or the one "
      "image, is made, on kinema's render thread, with the GIL\n\n"
      "Runs on the process's render thread (serialised with other renders), the GIL "
      "released. Ctrl-C raises KeyboardInterrupt at the next frame, with nothing written.";
  m.def("strip", &strip_to_file, py::arg("clip"), py::arg("output"), py::kw_only(),
        py::arg("gl") = "auto", py::arg("lenient") = false, py::arg("progress") = py::none(),
        strip_doc.c_str());
  const CompareThresholds t;
  m.def("diff", &diff, py::arg("a"), py::arg("b"), py::kw_only(), py::arg("fail") = t.fail,
        py::arg("failpercent") = t.fail_percent, py::arg("hardfail") = t.hard_fail,
        py::arg("warn") = t.warn, py::arg("warnpercent") = t.warn_percent,
        py::arg("hardwarn") = t.hard_warn, py::arg("output") = py::none(),
        py::arg("junit") = py::none(), py::arg("html") = py::none(), py::arg("allow_new") = false,
        py::arg("update") = false, py::arg("force") = false, py::arg("verbose") = false,
        py::arg("threads") = DiffJob{}.threads,
        "Compares two images, or two directories of images by relative path, as `kinema diff` "
        "does (DiffJob, with idiff's thresholds), printing what it prints and writing the "
        "same reports (output: a difference image; junit, html: directories). Returns "
        "'passed' and the figures: for two images mean_error, rms_error, peak_snr_db, "
        "max_error, max_at, pixels_over, percent_over, ...; for directories the pair "
        "counts. Thread-safe; the GIL is released while comparing.");
}

}  // namespace kinema::python
