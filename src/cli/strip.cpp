// kinema strip: a before/after picture of a time warp (or of two motions).
#include "kinema/render/strip.h"

#include <filesystem>
#include <memory>
#include <string>

#include "commands.h"
#include "gl_option.h"
#include "kinema/error.h"
#include "kinema/file.h"
#include "kinema/image.h"
#include "kinema/mocap.h"
#include "kinema/render/video.h"
#include "kinema/render/video_module.h"
#include "size_option.h"
#include "validators.h"
#include "warp_options.h"

namespace kinema::cli {

void add_strip_command(CLI::App& app) {
  struct Options {
    std::string skeleton_path, motion_path, after_path, output_path;
    WarpOptions warp;
    std::string cell = "320x240";
    std::string background = render::to_hex(render::ClipOptions{}.background);
    std::optional<double> azimuth, elevation;
    int columns = 6;
    bool overlay = false;
    std::string camera = "column";
    double fps_out = 30.0;
    CLI::Option* fps_out_option = nullptr;
    std::string gl = "auto";
    std::optional<double> fps_after;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "strip",
      "Before/after comparison strip of a time warp: the original over the warped motion at "
      "the same instants, and a plot of the warp curve");
  add_clip_arguments(*cmd, o->skeleton_path, o->motion_path, "Acclaim motion (.amc): the original");
  CLI::Option_group* warp = add_warp_options(*cmd, o->warp, /*required=*/false);
  warp->add_option(
      "--after", o->after_path,
      "Compare with this motion (.amc, or a .bvh with the same joints) instead of a warp "
      "of the clip");
  warp->require_option(1);
  cmd->add_option("--fps-after", o->fps_after,
                  "Frames per second of the --after motion (default: what its file records, "
                  "else 120, as for the first motion; --fps-in is the first motion's alone)")
      ->check(frame_rate());
  cmd->add_option("-o,--output", o->output_path,
                  "The strip image (.png, or any image format), or a video of the comparison "
                  "(.mp4, .mkv, .webm, .gif): both motions side by side (or the overlay) at the "
                  "same instant, the warp curve beneath with a cursor at that instant")
      ->required();
  cmd->add_option("--columns", o->columns, "Number of instants shown")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--cell", o->cell, "Size of one cell WIDTHxHEIGHT")->capture_default_str();
  cmd->add_flag("--overlay", o->overlay,
                "One row: the warped figure over a translucent ghost of the original");
  cmd->add_option("--camera", o->camera,
                  "column: one camera per column, shared by both rows, framing the two figures "
                  "at that instant; fixed: one camera for every cell, framing both whole "
                  "motions (a video always uses fixed)")
      ->check(CLI::IsMember({"column", "fixed"}))
      ->capture_default_str();
  o->fps_out_option =
      cmd->add_option("--fps-out", o->fps_out,
                      "Frames per second of a video (-o NAME.mp4, .mkv, .webm, .gif), 1 to 240 "
                      "(a GIF at most 50); it lasts as long as the longer motion")
          ->check(number_in(1.0, 240.0))
          ->capture_default_str();
  cmd->add_option("--azimuth", o->azimuth,
                  "Camera angle around the up axis in degrees (default: from the side of the "
                  "travel, so motion reads left to right)")
      ->check(number_in());
  cmd->add_option("--elevation", o->elevation,
                  "Camera angle above the ground in degrees, -90 (from below) to 90 (from above)")
      ->check(number_in(-90.0, 90.0))
      ->default_str(CLI::detail::to_string(render::CameraOptions::default_elevation_deg));
  cmd->add_option("--background", o->background, "Background colour: #rrggbb or a name")
      ->capture_default_str();
  add_gl_option(*cmd, o->gl);

  cmd->callback([o] {
    render::StripOptions options;
    parse_size("--cell", o->cell, options.cell_width, options.cell_height);
    options.columns = o->columns;
    options.overlay = o->overlay;
    options.camera =
        o->camera == "fixed" ? render::StripCamera::fixed : render::StripCamera::column;
    options.clip.background = render::parse_color(o->background);
    options.clip.camera.azimuth_deg = o->azimuth;
    options.clip.camera.elevation_deg = o->elevation;
    const std::optional<render::VideoFormat> video_format =
        render::video_format_for_path(o->output_path);
    render::VideoOptions video;
    if (video_format) {
      video.path = o->output_path;
      video.format = *video_format;
      video.frames_per_second = o->fps_out;
    } else {
      if (*o->fps_out_option)
        throw UsageError("--fps-out is for video output (-o NAME.mp4, .mkv, .webm, .gif)");
      check_writable_format(o->output_path);
    }

    if (o->fps_after && o->after_path.empty())
      throw UsageError("--fps-after is the rate of the --after motion; it goes with --after");
    const Clip clip = load_clip(o->skeleton_path, o->motion_path, read_options(o->warp));
    const Skeleton& skeleton = clip.skeleton;
    const Motion& before = clip.motion;
    const std::string name =
        std::filesystem::path(clip.bvh ? o->skeleton_path : o->motion_path).filename().string();
    Motion after;
    std::optional<WarpCurve> curve;
    if (!o->after_path.empty()) {
      after = load_other_motion(clip, o->after_path, o->fps_after);
      options.before_name = name;
      options.after_name = std::filesystem::path(o->after_path).filename().string();
      options.title = options.before_name + " against " + options.after_name;
    } else {
      curve = make_warp_curve(before, o->warp);
      after = warp_motion(skeleton, before, *curve);
      std::string how = *o->warp.map_option     ? "--map " + o->warp.map
                        : *o->warp.speed_option ? "--speed " + CLI::detail::to_string(o->warp.speed)
                                                : "--fps " + CLI::detail::to_string(o->warp.fps);
      options.title = name + ", warped with " + how;
    }
    ensure_writable_directory(std::filesystem::path(o->output_path).parent_path().string());
    render::Renderer renderer(to_gl_backend(o->gl));
    if (video_format) {
      const render::StripAnimation animation(renderer, skeleton, before, after,
                                             curve ? &*curve : nullptr, options, o->fps_out);
      render::video_module().write_video(video, animation.width(), animation.height(),
                                         animation.frame_count(),
                                         [&](int i) { return animation.frame(i); });
      return;
    }
    const Image strip =
        render::render_strip(renderer, skeleton, before, after, curve ? &*curve : nullptr, options);
    write_image_atomic(o->output_path, strip);
  });
}

}  // namespace kinema::cli
