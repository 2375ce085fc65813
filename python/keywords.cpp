#include "keywords.h"

#include <filesystem>

#include "kinema/base/cpu.h"
#include "kinema/base/error.h"
#include "kinema/base/shard.h"
#include "kinema/image/png.h"
#include "kinema/render/video.h"

namespace kinema::python {
namespace {

using render::RenderJob;
using render::SceneJob;
using render::StillJob;
using render::StripJob;

std::string number_text(double value) { return py::repr(py::float_(value)); }
std::string quoted(const std::string& text) { return "'" + text + "'"; }

std::pair<int, int> to_size(const char* argument, py::handle value) {
  if (!PySequence_Check(value.ptr()) || PyUnicode_Check(value.ptr()) || py::len(value) != 2)
    raise_value_error(argument, "expected (width, height), not " + std::string(py::repr(value)));
  const py::sequence pair = py::reinterpret_borrow<py::sequence>(value);
  return {to_int(argument, pair[0]), to_int(argument, pair[1])};
}

// A number in lo..hi, as the CLI's validators take it (src/cli/validators.h).
double to_positive(const char* argument, py::handle value) {
  const double number = to_double(argument, value);
  if (!(number > 0)) raise_value_error(argument, "must be more than 0, not " + number_text(number));
  return number;
}

std::optional<int> to_optional_int(const char* argument, py::handle value) {
  if (value.is_none()) return std::nullopt;
  return to_int(argument, value);
}

void set_camera(render::CameraOptions& camera, py::handle value) {
  const std::string name = to_text("camera", value);
  const auto mode = render::camera_mode_from_name(name);
  if (!mode) raise_value_error("camera", quoted(name) + " is not 'follow' or 'fixed'");
  camera.mode = *mode;
}

void set_view(render::CameraOptions& camera, py::handle value) {
  const std::string name = to_text("view", value);
  const auto view = render::camera_view_from_name(name);
  if (!view) raise_value_error("view", quoted(name) + " is not 'side', 'front' or 'top'");
  camera.view = *view;
}

void set_up(render::ClipOptions& clip, py::handle value) {
  if (value.is_none()) return clip.up.reset();
  const std::string axis = to_text("up", value);
  if (axis != "x" && axis != "y" && axis != "z")
    raise_value_error("up", quoted(axis) + " is not 'x', 'y' or 'z'");
  clip.up = Axis(axis[0] - 'x');
}

void set_warp(WarpRequest& warp, WarpRequest::Kind kind, py::handle value) {
  if (value.is_none()) return;
  const char* name = kind == WarpRequest::Kind::speed ? "speed"
                     : kind == WarpRequest::Kind::map ? "map"
                                                      : "fps";
  if (warp.requested()) raise_value_error(name, "give one of speed=, map= and fps=");
  warp.kind = kind;
  if (kind == WarpRequest::Kind::map) warp.map = to_text(name, value);
  if (kind == WarpRequest::Kind::speed) warp.speed = to_positive(name, value);
  if (kind == WarpRequest::Kind::fps) warp.fps = to_positive(name, value);
}

// A path as a str: a str or an os.PathLike.
std::string to_path(const char* argument, py::handle value) {
  if (!PyUnicode_Check(value.ptr()) && !PyObject_HasAttrString(value.ptr(), "__fspath__"))
    raise_value_error(argument, "expected a path, not " + std::string(py::repr(value)));
  const py::object path = py::reinterpret_steal<py::object>(PyOS_FSPath(value.ptr()));
  if (!path) throw py::error_already_set();
  return to_text(argument, path);
}

// audio=: a path, or one item per clip, each a path or (path, offset in seconds).
std::vector<render::AudioInput> to_audio(py::handle value) {
  if (value.is_none()) return {};
  const auto item = [](py::handle v) -> render::AudioInput {
    if (PyTuple_Check(v.ptr()) && py::len(v) == 2) {
      const py::tuple pair = py::reinterpret_borrow<py::tuple>(v);
      return {to_path("audio", pair[0]), to_double("audio", pair[1])};
    }
    return {to_path("audio", v), 0.0};
  };
  if (PyUnicode_Check(value.ptr()) || PyTuple_Check(value.ptr()) ||
      PyObject_HasAttrString(value.ptr(), "__fspath__"))
    return {item(value)};
  if (!PySequence_Check(value.ptr()))
    raise_value_error("audio", "expected a path or a list of paths or (path, offset) pairs, not " +
                                   std::string(py::repr(value)));
  std::vector<render::AudioInput> inputs;
  for (py::handle v : py::reinterpret_borrow<py::sequence>(value)) inputs.push_back(item(v));
  return inputs;
}

// strip's after=: a path, a Clip, or a sequence of them.
render::SceneInput to_other_motion(py::handle value) {
  if (py::isinstance<PyClip>(value)) {
    const PyClip& clip = value.cast<const PyClip&>();
    return {"", "", clip.clip, std::filesystem::path(clip.name).stem().string()};
  }
  return {"", to_text("after", value), nullptr, ""};
}

std::vector<render::SceneInput> to_other_motions(py::handle value) {
  if (value.is_none()) return {};
  if (PyUnicode_Check(value.ptr()) || !PySequence_Check(value.ptr()))
    return {to_other_motion(value)};
  std::vector<render::SceneInput> motions;
  for (py::handle item : py::reinterpret_borrow<py::sequence>(value))
    motions.push_back(to_other_motion(item));
  return motions;
}

// None, a number, or a sequence of numbers.
std::vector<double> to_rates(const char* argument, py::handle value) {
  if (value.is_none()) return {};
  if (!PySequence_Check(value.ptr()) || PyUnicode_Check(value.ptr()))
    return {to_double(argument, value)};
  std::vector<double> rates;
  for (py::handle item : py::reinterpret_borrow<py::sequence>(value))
    rates.push_back(to_double(argument, item));
  return rates;
}

render::ClipOptions& clip_of(RenderJob& job) { return job.clip; }

// None, "root,lwrist" as --trail takes it, or a sequence of names.
std::vector<std::string> trail_names(py::handle value) {
  if (value.is_none()) return {};
  if (!PyUnicode_Check(value.ptr())) return to_text_list("trail", value);
  std::vector<std::string> names(1);
  for (char c : to_text("trail", value)) {
    if (c == ',')
      names.emplace_back();
    else
      names.back() += c;
  }
  return names;
}

std::string default_size() {
  const render::ClipOptions clip;
  return "(" + std::to_string(clip.width) + ", " + std::to_string(clip.height) + ")";
}

std::string rate_text(render::VideoFormat format) {
  return number_text(render::default_frames_per_second(format));
}

// Each motion's caption, in the order of the clips.
template <class Job>
void set_names(Job& job, py::handle value) {
  const std::vector<std::string> names = to_text_list("names", value);
  if (names.size() != job.motions.size())
    raise_value_error("names", std::to_string(names.size()) + " names for " +
                                   std::to_string(job.motions.size()) + " clips");
  for (std::size_t m = 0; m < names.size(); ++m) job.motions[m].name = names[m];
}

// A view keyword of kinema.render, setting a still's picture as it sets a render's.
Keyword<StillJob> still_view(const char* name) {
  for (const Keyword<RenderJob>& keyword : view_keywords())
    if (std::string_view(keyword.name) == name)
      return {keyword.name, keyword.default_text, keyword.help,
              [set = keyword.set](StillJob& j, py::handle v) {
                RenderJob view;
                view.clip = j.still.clip;
                set(view, v);
                j.still.clip = view.clip;
              }};
  throw std::logic_error(std::string("no view keyword ") + name);
}

}  // namespace

const Keywords<RenderJob>& view_keywords() {
  static const render::ClipOptions clip;
  static const Keywords<RenderJob> table = {
      {"size", default_size(), "(width, height) of each image, each 1 to 16384",
       [](RenderJob& j, py::handle v) {
         std::tie(clip_of(j).width, clip_of(j).height) = to_size("size", v);
       }},
      {"camera", quoted(render::to_string(clip.camera.mode)),
       "'follow' tracks the root, smoothed; 'fixed' frames the whole motion once",
       [](RenderJob& j, py::handle v) { set_camera(j.clip.camera, v); }},
      {"view", quoted(render::to_string(clip.camera.view)),
       "where the camera looks from, relative to the root's travel: 'side', 'front' or 'top'",
       [](RenderJob& j, py::handle v) { set_view(j.clip.camera, v); }},
      {"azimuth", "None", "camera angle around the up axis in degrees (None: the view's)",
       [](RenderJob& j, py::handle v) {
         j.clip.camera.azimuth_deg = to_optional_double("azimuth", v);
       }},
      {"elevation", "None",
       "camera angle above the ground in degrees, -90 to 90 (None: " +
           number_text(render::CameraOptions::default_elevation_deg) + ", 90 for the top view)",
       [](RenderJob& j, py::handle v) {
         if (v.is_none()) return j.clip.camera.elevation_deg.reset();
         j.clip.camera.elevation_deg = to_double("elevation", v);
       }},
      {"distance", "None", "camera distance from its target in length units (None: fit the figure)",
       [](RenderJob& j, py::handle v) {
         if (v.is_none()) return j.clip.camera.distance.reset();
         j.clip.camera.distance = to_positive("distance", v);
       }},
      {"look_at", "None", "the joint the camera aims at, by name (None: the figure)",
       [](RenderJob& j, py::handle v) {
         j.clip.camera.look_at = v.is_none() ? "" : to_text("look_at", v);
       }},
      {"fov", number_text(clip.camera.fov_deg),
       "vertical field of view in degrees, " + number_text(render::CameraOptions::min_fov_deg) +
           " to " + number_text(render::CameraOptions::max_fov_deg),
       [](RenderJob& j, py::handle v) { j.clip.camera.fov_deg = to_double("fov", v); }},
      {"ortho", "False", "orthographic projection, fitted to the figure",
       [](RenderJob& j, py::handle v) { j.clip.camera.orthographic = to_bool("ortho", v); }},
      {"background", quoted(render::to_hex(clip.background)), "'#rrggbb' or a colour name",
       [](RenderJob& j, py::handle v) {
         try {
           j.clip.background = render::parse_color(to_text("background", v));
         } catch (const InputError& e) {
           throw InputError(e.what(), "background");
         }
       }},
      {"bone_radius", "None", "bone radius in length units (None: 2.2% of the figure's height)",
       [](RenderJob& j, py::handle v) {
         j.clip.figure.bone_radius = v.is_none() ? 0.0 : to_positive("bone_radius", v);
       }},
      {"up", "None", "the data's up axis, 'x', 'y' or 'z' (None: detected)",
       [](RenderJob& j, py::handle v) { set_up(j.clip, v); }},
      {"trail", "None",
       "joints that leave a fading line of their last trail_seconds, by name ('root': the "
       "root's path on the ground), as 'root,lwrist' or a list",
       [](RenderJob& j, py::handle v) { j.clip.trail = trail_names(v); }},
      {"trail_seconds", number_text(clip.trail_seconds), "how much of the past a trail shows",
       [](RenderJob& j, py::handle v) { j.clip.trail_seconds = to_positive("trail_seconds", v); }},
      {"label", "False", "burn the frame number and time into a corner",
       [](RenderJob& j, py::handle v) { j.clip.label = to_bool("label", v); }},
      {"transparent", "False", "transparent background: RGBA images",
       [](RenderJob& j, py::handle v) { j.clip.transparent = to_bool("transparent", v); }},
      {"ground", "True", "the ground grid and the shadow (False: `kinema render --no-ground`)",
       [](RenderJob& j, py::handle v) { j.clip.ground = to_bool("ground", v); }},
  };
  return table;
}

const Keywords<RenderJob>& render_keywords() {
  static const Keywords<RenderJob> table = {
      {"frames", "None",
       "which frames: None (all), a text as --frames takes it ('1:300:10'), or frame numbers",
       [](RenderJob& j, py::handle v) {
         try {
           j.frames.list = parse_frame_list(frame_list_text(v));
         } catch (const InputError& e) {
           throw InputError(e.what(), "frames");
         }
       }},
      {"number", "'frame'",
       "what the output's %d counts: 'frame' (its number) or 'index' (its place in frames)",
       [](RenderJob& j, py::handle v) {
         const std::string number = to_text("number", v);
         if (number != "frame" && number != "index")
           raise_value_error("number", quoted(number) + " is not 'frame' or 'index'");
         j.frames.number_by_index = number == "index";
       }},
      {"start_number", std::to_string(render::FrameSpec{}.start_number),
       "with number='index': the number of the first file",
       [](RenderJob& j, py::handle v) { j.frames.start_number = to_int("start_number", v); }},
      {"png_level", "None",
       "PNG compression 0 to 9 (None: " + std::to_string(default_png_level) + ")",
       [](RenderJob& j, py::handle v) { j.png_level = to_optional_int("png_level", v); }},
      {"skip_existing", "False", "leave out frames (a video) whose file exists",
       [](RenderJob& j, py::handle v) { j.skip_existing = to_bool("skip_existing", v); }},
      {"fps_out", "None",
       "a video's frames per second (None: " + rate_text(render::VideoFormat::mp4) + ", a GIF " +
           rate_text(render::VideoFormat::gif) + ")",
       [](RenderJob& j, py::handle v) { j.fps_out = to_optional_double("fps_out", v); }},
      {"crf", "None",
       "a video's quality: H.264 0..51 (None: " + std::to_string(render::default_h264_crf) +
           "), VP9 0..63 (None: " + std::to_string(render::default_vp9_crf) + ")",
       [](RenderJob& j, py::handle v) { j.crf = to_optional_int("crf", v); }},
      {"preset", "None",
       std::string("x264's preset for .mp4 and .mkv (None: ") + render::default_h264_preset + ")",
       [](RenderJob& j, py::handle v) { j.preset = v.is_none() ? "" : to_text("preset", v); }},
      {"audio", "None",
       "sound files to mux into the video (.mp4, .mkv, .webm): a path, or one per clip, each a "
       "path or (path, offset in seconds: positive starts it later, negative skips its start)",
       [](RenderJob& j, py::handle v) { j.audio = to_audio(v); }},
      {"audio_channels", quoted(render::to_string(RenderJob{}.audio_channels)),
       "'mix' sums the audio into one track; 'split' puts the first clip's on the left channel "
       "and the second's on the right",
       [](RenderJob& j, py::handle v) {
         const std::string name = to_text("audio_channels", v);
         const auto channels = render::audio_channels_from_name(name);
         if (!channels)
           raise_value_error("audio_channels", quoted(name) + " is not 'mix' or 'split'");
         j.audio_channels = *channels;
       }},
      {"speed", "None", "render the clip warped to this speed",
       [](RenderJob& j, py::handle v) { set_warp(j.warp, WarpRequest::Kind::speed, v); }},
      {"map", "None", "render the clip warped by these pins, 'OLD:NEW,...'",
       [](RenderJob& j, py::handle v) { set_warp(j.warp, WarpRequest::Kind::map, v); }},
      {"fps", "None", "render the clip resampled to this rate",
       [](RenderJob& j, py::handle v) { set_warp(j.warp, WarpRequest::Kind::fps, v); }},
  };
  return table;
}

const Keywords<StripJob>& strip_keywords() {
  static const render::StripOptions strip;
  static const Keywords<StripJob> table = {
      {"speed", "None", "show the clip against itself warped to this speed",
       [](StripJob& j, py::handle v) { set_warp(j.warp, WarpRequest::Kind::speed, v); }},
      {"map", "None", "show the clip against itself warped by these pins, 'OLD:NEW,...'",
       [](StripJob& j, py::handle v) { set_warp(j.warp, WarpRequest::Kind::map, v); }},
      {"fps", "None", "show the clip against itself resampled to this rate",
       [](StripJob& j, py::handle v) { set_warp(j.warp, WarpRequest::Kind::fps, v); }},
      {"after", "None",
       "compare with these motions instead of a warp, a row each: a path (a motion of the "
       "clip's skeleton: an .amc of its ASF, a .bvh of its joints, joint positions of its "
       "chain), a Clip (any skeleton), or a list of them",
       [](StripJob& j, py::handle v) { j.after = to_other_motions(v); }},
      {"fps_after", "None",
       "frames per second of the after motions: one for all, or a list, one each (None: what "
       "each file records)",
       [](StripJob& j, py::handle v) { j.fps_after = to_rates("fps_after", v); }},
      {"names", "None",
       "the rows' names, the clip's first (None: the files' stems; for a warp, 'original' and "
       "'warped')",
       [](StripJob& j, py::handle v) {
         j.names = v.is_none() ? std::vector<std::string>{} : to_text_list("names", v);
       }},
      {"columns", std::to_string(strip.columns), "instants shown, 1 to 64",
       [](StripJob& j, py::handle v) { j.strip.columns = to_int("columns", v); }},
      {"cell",
       "(" + std::to_string(strip.cell_width) + ", " + std::to_string(strip.cell_height) + ")",
       "(width, height) of one cell",
       [](StripJob& j, py::handle v) {
         std::tie(j.strip.cell_width, j.strip.cell_height) = to_size("cell", v);
       }},
      {"overlay", "False", "one row: the warped figure over a ghost of the original",
       [](StripJob& j, py::handle v) { j.strip.overlay = to_bool("overlay", v); }},
      {"camera", strip.camera == render::StripCamera::fixed ? "'fixed'" : "'column'",
       "'column': a camera per column; 'fixed': one for every cell (a video always)",
       [](StripJob& j, py::handle v) {
         const std::string name = to_text("camera", v);
         if (name != "column" && name != "fixed")
           raise_value_error("camera", quoted(name) + " is not 'column' or 'fixed'");
         j.strip.camera =
             name == "fixed" ? render::StripCamera::fixed : render::StripCamera::column;
       }},
      {"fps_out", "None",
       "a video's frames per second (None: " + rate_text(render::VideoFormat::mp4) + ", a GIF " +
           rate_text(render::VideoFormat::gif) + ")",
       [](StripJob& j, py::handle v) { j.fps_out = to_optional_double("fps_out", v); }},
      {"azimuth", "None", "camera angle around the up axis in degrees (None: from the side)",
       [](StripJob& j, py::handle v) {
         j.strip.clip.camera.azimuth_deg = to_optional_double("azimuth", v);
       }},
      {"elevation", "None",
       "camera angle above the ground in degrees, -90 to 90 (None: " +
           number_text(render::CameraOptions::default_elevation_deg) + ")",
       [](StripJob& j, py::handle v) {
         if (v.is_none()) return j.strip.clip.camera.elevation_deg.reset();
         j.strip.clip.camera.elevation_deg = to_double("elevation", v);
       }},
      {"look_at", "None", "the joint the camera aims at, by name (None: the figure)",
       [](StripJob& j, py::handle v) {
         j.strip.clip.camera.look_at = v.is_none() ? "" : to_text("look_at", v);
       }},
      {"background", quoted(render::to_hex(strip.clip.background)), "'#rrggbb' or a colour name",
       [](StripJob& j, py::handle v) {
         try {
           j.strip.clip.background = render::parse_color(to_text("background", v));
         } catch (const InputError& e) {
           throw InputError(e.what(), "background");
         }
       }},
  };
  return table;
}

const Keywords<SceneJob>& scene_keywords() {
  static const render::SceneOptions scene;
  static const Keywords<SceneJob> table = {
      {"names", "None", "the clips' captions with label=True (None: their files' names)",
       [](SceneJob& j, py::handle v) {
         if (!v.is_none()) set_names(j, v);
       }},
      {"layout", quoted(render::to_string(scene.layout)),
       "'overlay': every figure in one world, one camera framing them all, each clip in its "
       "own colours; 'side': each in its own panel, all panels seen by one camera",
       [](SceneJob& j, py::handle v) {
         const std::string name = to_text("layout", v);
         const auto layout = render::scene_layout_from_name(name);
         if (!layout) raise_value_error("layout", quoted(name) + " is not 'overlay' or 'side'");
         j.scene.layout = *layout;
       }},
      {"columns", "None", "layout='side': panels per row (None: one row)",
       [](SceneJob& j, py::handle v) {
         j.scene.columns = v.is_none() ? 0 : to_int("columns", v);
         if (!v.is_none() && j.scene.columns < 1) raise_value_error("columns", "must be 1 or more");
       }},
      {"offset", number_text(scene.offset),
       "layout='overlay': shift each next figure this far (length units) along the camera's "
       "right axis",
       [](SceneJob& j, py::handle v) { j.scene.offset = to_double("offset", v); }},
      {"align_end", "False", "let the clips end together instead of starting together",
       [](SceneJob& j, py::handle v) { j.scene.align_end = to_bool("align_end", v); }},
  };
  return table;
}

const Keywords<StillJob>& still_keywords() {
  static const render::StillOptions still;
  static const Keywords<StillJob> table = {
      {"style", quoted(render::to_string(still.style)),
       "'strobe': the poses in place along the path, earlier ones lighter; 'filmstrip': "
       "spread out at even spacing",
       [](StillJob& j, py::handle v) {
         const std::string name = to_text("style", v);
         const auto style = render::still_style_from_name(name);
         if (!style) raise_value_error("style", quoted(name) + " is not 'strobe' or 'filmstrip'");
         j.still.style = *style;
       }},
      {"poses", "None", "this many poses, evenly spaced (None: from the motion's length)",
       [](StillJob& j, py::handle v) { j.still.poses = v.is_none() ? 0 : to_int("poses", v); }},
      {"every", "None", "instead: a pose every this many seconds",
       [](StillJob& j, py::handle v) {
         j.still.every_seconds = v.is_none() ? 0.0 : to_positive("every", v);
       }},
      {"frames", "None", "instead: these frames (a text as --frames takes it, or frame numbers)",
       [](StillJob& j, py::handle v) {
         try {
           j.still.frames = parse_frame_list(frame_list_text(v));
         } catch (const InputError& e) {
           throw InputError(e.what(), "frames");
         }
       }},
      {"trail", "None",
       "joints whose path is drawn, by name ('root': the root's path on the ground), as "
       "'root,lwrist' or a list",
       [](StillJob& j, py::handle v) { j.still.clip.trail = trail_names(v); }},
      {"names", "None", "the rows' names with label=True (None: the clips' files' names)",
       [](StillJob& j, py::handle v) {
         if (!v.is_none()) set_names(j, v);
       }},
      still_view("size"),
      still_view("view"),
      still_view("azimuth"),
      still_view("elevation"),
      {"background", quoted(render::to_hex(still.clip.background)),
       "'#rrggbb', a colour name, or 'none' for a transparent one",
       [](StillJob& j, py::handle v) {
         const std::string text = to_text("background", v);
         j.still.clip.transparent = text == "none";
         if (j.still.clip.transparent) return;
         try {
           j.still.clip.background = render::parse_color(text);
         } catch (const InputError& e) {
           throw InputError(e.what(), "background");
         }
       }},
      still_view("bone_radius"),
      still_view("up"),
      {"label", "False", "a time tick under each pose, and each row's name",
       [](StillJob& j, py::handle v) { j.still.clip.label = to_bool("label", v); }},
      still_view("ground"),
  };
  return table;
}

void bind_keywords(py::module_& m) {
  const auto names = [](const auto& table) {
    py::list list;
    for (const auto& keyword : table) list.append(keyword.name);
    return list;
  };
  py::dict keywords;
  keywords["view"] = names(view_keywords());
  keywords["render"] = names(render_keywords());
  keywords["strip"] = names(strip_keywords());
  keywords["scene"] = names(scene_keywords());
  keywords["still"] = names(still_keywords());
  m.attr("_keywords") = keywords;
}

}  // namespace kinema::python
