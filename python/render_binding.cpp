// kinema.Renderer: a clip's frames as NumPy arrays, rendered on the process's render thread
// (gl_worker.h) with the options of `kinema render` (keywords.h).
#include <sys/mman.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <new>

#include "binding.h"
#include "gl_worker.h"
#include "keywords.h"
#include "kinema/base/error.h"
#include "kinema/render/clip_view.h"

namespace kinema::python {
namespace {

using render::ClipOptions;
using render::ClipView;

// A clip analysed for one Renderer's options (ClipView::analyse, the heavy step), kept with
// the clip it refers to.
struct AnalysedClip {
  std::shared_ptr<const Clip> clip;
  ClipView view;
};

// An array for a block of frames, not filled in. Fresh memory is faulted in a page at a time
// as it is first written, and for a block of frames that cost more than rendering them
// (bench/RESULTS.md, "The Python module"); on transparent huge pages, asked for with
// madvise, the faults are 512 times fewer. (One frame's array is small enough for the heap to
// reuse.)
py::array_t<std::uint8_t> block_array(const std::vector<py::ssize_t>& shape) {
  std::size_t bytes = 1;
  for (const py::ssize_t side : shape) bytes *= std::size_t(side);
  constexpr std::size_t huge_page = std::size_t(2) << 20;
  const std::size_t rounded = std::max(huge_page, (bytes + huge_page - 1) / huge_page * huge_page);
  void* memory = std::aligned_alloc(huge_page, rounded);
  if (!memory) throw std::bad_alloc();
  ::madvise(memory, rounded, MADV_HUGEPAGE);  // a hint: without it, 4 KB pages
  const py::capsule free_when_done(memory, [](void* p) { std::free(p); });
  return py::array_t<std::uint8_t>(shape, static_cast<std::uint8_t*>(memory), free_when_done);
}

class PyRenderer {
 public:
  PyRenderer(const py::kwargs& kwargs, render::GlBackend gl) : gl_(gl) {
    render::RenderJob job;
    apply_keywords(kwargs, job, "Renderer", {&view_keywords()});
    job.validate();  // the size
    options_ = job.clip;
  }

  const ClipOptions& options() const { return options_; }
  int channels() const { return options_.transparent ? 4 : 3; }

  // The view of `clip`, analysed once and kept for the next calls on the same clip (so that
  // render_frame in a loop does not analyse the clip per frame).
  std::shared_ptr<const AnalysedClip> analysed(const PyClip& clip) {
    if (clip.clip->motion.frame_count() == 0)
      throw InputError("the clip has no frames to render", "frames");
    // The GIL first, then the lock: a thread waiting for the lock holds no GIL.
    py::gil_scoped_release unlocked;
    std::lock_guard lock(mutex_);
    if (!last_ || last_->clip != clip.clip) {
      const Clip& c = *clip.clip;
      last_ = std::make_shared<const AnalysedClip>(
          AnalysedClip{clip.clip, ClipView::analyse(c.skeleton, c.motion, options_)});
    }
    return last_;
  }

  // Renders `indices` of `analysed` into `out`, one image after the other.
  void render_into(const AnalysedClip& analysed, const std::vector<int>& indices,
                   std::uint8_t* out) const {
    run_on_render_thread(gl_, [&](std::unique_ptr<render::Renderer>& renderer) {
      Pixels pixels;
      Image image;
      for (int index : indices) {
        check_interrupted();
        renderer->render(analysed.view.scene(index), pixels);
        render::finish_frame(analysed.view, index, pixels, image);
        out = std::copy(image.data.begin(), image.data.end(), out);
      }
    });
  }

  py::array_t<std::uint8_t> render(const PyClip& clip, py::handle frames) {
    const std::shared_ptr<const AnalysedClip> a = analysed(clip);
    const std::vector<int> indices = frame_indices(*clip.clip, frames);
    py::array_t<std::uint8_t> array =
        block_array({py::ssize_t(indices.size()), options_.height, options_.width, channels()});
    render_into(*a, indices, array.mutable_data());
    return array;
  }

  py::array_t<std::uint8_t> render_frame(const PyClip& clip, int frame) {
    const Motion& motion = clip.clip->motion;
    const int index = frame - motion.first_frame;
    if (index < 0 || index >= motion.frame_count())
      raise_value_error("frame", std::to_string(frame) + " is not a frame of the clip (" +
                                     std::to_string(motion.first_frame) + " to " +
                                     std::to_string(motion.frame_number(motion.frame_count() - 1)) +
                                     ")");
    const std::shared_ptr<const AnalysedClip> a = analysed(clip);
    std::vector<std::uint8_t> data(frame_bytes());
    render_into(*a, {index}, data.data());
    return owned_array(std::move(data), {options_.height, options_.width, channels()});
  }

 private:
  std::size_t frame_bytes() const {
    return std::size_t(options_.width) * std::size_t(options_.height) * std::size_t(channels());
  }

  render::GlBackend gl_;
  ClipOptions options_;
  std::mutex mutex_;
  std::shared_ptr<const AnalysedClip> last_;
};

// Renderer.frames(): one frame rendered per step, so memory stays one frame however long
// the clip.
struct FrameIterator {
  std::shared_ptr<PyRenderer> renderer;
  std::shared_ptr<const AnalysedClip> analysed;
  std::vector<int> indices;
  std::size_t next = 0;

  py::array_t<std::uint8_t> step() {
    if (next == indices.size()) throw py::stop_iteration();
    const ClipOptions& o = renderer->options();
    std::vector<std::uint8_t> data(std::size_t(o.width) * o.height * renderer->channels());
    renderer->render_into(*analysed, {indices[next++]}, data.data());
    return owned_array(std::move(data), {o.height, o.width, renderer->channels()});
  }
};

std::shared_ptr<PyRenderer> make_renderer(const std::string& gl, const py::kwargs& kwargs) {
  const std::optional<render::GlBackend> backend = render::parse_gl_backend(gl);
  if (!backend || !render::gl_backend_built(*backend))
    raise_value_error("gl", "'" + gl + "' is not a backend this kinema has");
  return std::make_shared<PyRenderer>(kwargs, *backend);
}

py::dict options_dict(const ClipOptions& o) {
  py::dict d;
  d["size"] = py::make_tuple(o.width, o.height);
  d["camera"] = render::to_string(o.camera.mode);
  d["view"] = render::to_string(o.camera.view);
  d["azimuth"] = o.camera.azimuth_deg;
  d["elevation"] = o.camera.elevation_deg;
  d["distance"] = o.camera.distance;
  d["fov"] = o.camera.fov_deg;
  d["ortho"] = o.camera.orthographic;
  d["background"] = render::to_hex(o.background);
  d["bone_radius"] = o.figure.bone_radius > 0 ? py::object(py::float_(o.figure.bone_radius))
                                              : py::object(py::none());
  d["up"] = o.up ? py::object(py::str(std::string(1, char('x' + int(*o.up))))) : py::none();
  d["trail"] = o.trail.empty() ? py::object(py::none()) : py::object(py::cast(o.trail));
  d["trail_seconds"] = o.trail_seconds;
  d["label"] = o.label;
  d["transparent"] = o.transparent;
  d["ground"] = o.ground;
  return d;
}

}  // namespace

void bind_renderer(py::module_& m) {
  py::class_<FrameIterator>(m, "FrameIterator", "The frames of Renderer.frames(), one at a time")
      .def("__iter__", [](py::object self) { return self; })
      .def("__next__", &FrameIterator::step)
      .def("__len__", [](const FrameIterator& f) { return f.indices.size() - f.next; });

  const std::string doc =
      "Renders clips into NumPy arrays, with the options of `kinema render` (the same names "
      "and defaults; `ground=False` is --no-ground):\n\n" +
      describe_keywords(view_keywords()) +
      "  gl='auto': the OpenGL backend ('auto', 'egl', 'egl-gpu', 'osmesa'); one per process\n\n"
      "Every render runs on one thread of the process, which holds its one OpenGL context: "
      "calls from several threads are safe and are served one at a time, with the GIL "
      "released meanwhile. Ctrl-C stops a render between frames (KeyboardInterrupt).";
  py::class_<PyRenderer, std::shared_ptr<PyRenderer>>(m, "Renderer", doc.c_str())
      .def(py::init(&make_renderer), py::kw_only(), py::arg("gl") = "auto")
      .def_property_readonly(
          "options", [](const PyRenderer& r) { return options_dict(r.options()); },
          "The options, as keywords that make the same renderer")
      .def("render", &PyRenderer::render, py::arg("clip"), py::arg("frames") = py::none(),
           "The frames (None: all; a text as --frames takes it; or frame numbers) as one "
           "uint8 array (frames, height, width, 3), or 4 channels with transparent=True (straight "
           "alpha), the pixels `kinema render` writes.")
      .def("render_frame", &PyRenderer::render_frame, py::arg("clip"), py::arg("frame"),
           "One frame (its number as the clip counts: clip.first_frame and on) as a uint8 array "
           "(height, width, 3 or 4), the pixels of `kinema render`'s PNG of it. The clip's "
           "analysis (camera path, ground) is kept for the next call on the same clip.")
      .def(
          "frames",
          [](std::shared_ptr<PyRenderer> self, const PyClip& clip, py::handle frames) {
            return FrameIterator{self, self->analysed(clip), frame_indices(*clip.clip, frames)};
          },
          py::arg("clip"), py::arg("frames") = py::none(),
          "An iterator over the frames as render_frame gives them, rendered one at a time: "
          "memory stays that of one frame however long the clip.");
}

}  // namespace kinema::python
