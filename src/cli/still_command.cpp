// kinema still: one picture of a whole motion (or of several, a row each) for a paper.
#include <memory>
#include <string>
#include <tuple>

#include "commands.h"
#include "gl_option.h"
#include "kinema/base/error.h"
#include "kinema/render/still.h"
#include "render_options.h"
#include "size_option.h"
#include "still_options.h"
#include "validators.h"

namespace kinema::cli {

void add_still_options(CLI::App& cmd, StillRequest& o) {
  cmd.add_option("MOTION", o.files,
                 "The motions, a row each: a BVH file or joint positions alone, or an AMC after "
                 "its ASF (an AMC takes the nearest ASF before it, as in render)")
      ->required();
  cmd.add_option("-o,--output", o.output_path, "The picture (.png; any format kinema writes)")
      ->required();
  add_still_choice_options(cmd, o);
  cmd.add_option("--frames", o.frames, "Instead: these frames (as render's --frames)");
  cmd.add_option("--trail", o.trail,
                 "Draw the path of these joints (names as `kinema info` lists them), or of "
                 "'root' on the ground, from the first pose to the last: root,LeftHand")
      ->type_name("root|JOINT,...");
  cmd.add_flag("--label", o.label, "The time under each pose, and each row's name");
  cmd.add_option("--names", o.names, "The rows' names with --label, separated by commas");
  cmd.add_option("--size", o.size,
                 "WIDTHxHEIGHT of the whole picture (default 1200x400; 300 high a row for more "
                 "motions); lines and text scale with it");
  cmd.add_option("--background", o.background,
                 "Background colour (#rrggbb, #rgb or a name), or none: transparent (PNG)");
  cmd.add_option("--view", o.view, "side, front or top, as render's")
      ->check(CLI::IsMember({"side", "front", "top"}))
      ->capture_default_str();
  cmd.add_option("--azimuth", o.azimuth, "Camera angle around the up axis in degrees")
      ->check(number_in());
  cmd.add_option("--elevation", o.elevation, "Camera angle above the ground in degrees")
      ->check(number_in(render::CameraOptions::min_elevation_deg,
                        render::CameraOptions::max_elevation_deg));
  cmd.add_option("--bone-radius", o.bone_radius, "Bone radius in length units")
      ->check(positive_number());
  cmd.add_option("--up", o.up, "Up axis of the data (default: detected)")
      ->check(CLI::IsMember({"x", "y", "z"}));
  cmd.add_flag("--no-ground", o.no_ground, "Leave out the ground grid and the shadow");
  add_bvh_translation_option(cmd, o.bvh_translation);
  add_lenient_flag(cmd);
  add_chain_options(cmd, o.chain);
  add_gl_option(cmd, o.gl);
}

namespace {

render::StillJob make_job(const StillRequest& o) {
  render::StillJob job;
  job.motions = pair_motion_files(o.files);
  if (!o.names.empty()) {
    const std::vector<std::string> names = split_commas(o.names);
    if (names.size() != job.motions.size())
      throw UsageError("--names: " + counted(long(names.size()), "name") + " for " +
                       counted(long(job.motions.size()), "motion"));
    for (std::size_t m = 0; m < names.size(); ++m) job.motions[m].name = names[m];
  }
  job.output_path = o.output_path;
  render::StillOptions& still = job.still;
  still.style = render::still_style_from_name(o.style).value();
  still.poses = o.poses;
  still.every_seconds = o.every;
  try {
    still.frames = parse_frame_list(o.frames);
  } catch (const InputError& e) {
    throw UsageError(std::string("--frames: ") + e.what());
  }
  if (!o.trail.empty()) still.clip.trail = split_commas(o.trail);
  std::tie(still.clip.width, still.clip.height) =
      render::default_still_size(int(job.motions.size()));
  if (!o.size.empty()) parse_size("--size", o.size, still.clip.width, still.clip.height);
  still.clip.transparent = o.background == "none";
  if (!o.background.empty() && !still.clip.transparent) {
    try {
      still.clip.background = render::parse_color(o.background);
    } catch (const InputError& e) {
      throw UsageError(std::string("--background: ") + e.what() + " (or none)");
    }
  }
  still.clip.camera.view = render::camera_view_from_name(o.view).value();
  still.clip.camera.azimuth_deg = o.azimuth;
  still.clip.camera.elevation_deg = o.elevation;
  if (o.bone_radius) still.clip.figure.bone_radius = *o.bone_radius;
  if (!o.up.empty()) still.clip.up = Axis(o.up[0] - 'x');
  still.clip.ground = !o.no_ground;
  still.clip.label = o.label;
  job.reading = motion_reading;
  job.reading.bvh_translation = o.bvh_translation;
  job.chain = o.chain;
  return job;
}

}  // namespace

void add_still_choice_options(CLI::App& cmd, StillRequest& o, CLI::Option_group* group) {
  const auto add = [&](const std::string& name, auto& value, const std::string& help) {
    return group ? group->add_option(name, value, help) : cmd.add_option(name, value, help);
  };
  add("--style", o.style,
      "strobe: the poses in place along the path, earlier ones lighter; filmstrip: "
      "spread along the camera's right at even spacing, the travel taken out")
      ->check(CLI::IsMember({"strobe", "filmstrip"}))
      ->capture_default_str();
  add("--poses", o.poses,
      "Poses evenly spaced from the first frame to the last (default: one per 0.4 s "
      "and the ends, 3 to 8)")
      ->check(CLI::Range(2, render::max_still_poses));
  add("--every", o.every, "Instead: a pose every this many seconds from the start")
      ->check(positive_number());
}

void run_still(const StillRequest& request) {
  const render::StillJob job = make_job(request);
  std::unique_ptr<render::Renderer> renderer;
  try {
    job.validate();
    job.run(renderer, to_gl_backend(request.gl),
            [](const std::string& warning) { print_warnings({warning}); });
  } catch (const InputError& e) {
    rethrow_naming_option(e);
  }
}

void add_still_command(CLI::App& app) {
  auto o = std::make_shared<StillRequest>();
  CLI::App* cmd = app.add_subcommand(
      "still",
      "One picture of a whole motion: its poses strobed along the path or laid out as "
      "a filmstrip; several motions a row each, at one scale");
  add_still_options(*cmd, *o);
  cmd->callback([o] { run_still(*o); });
}

}  // namespace kinema::cli
