// kinema info: what a skeleton (and optionally a motion) holds; with --gl, which OpenGL
// backend renders and what it is.
#include <algorithm>
#include <array>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "commands.h"
#include "gl_option.h"
#include "kinema/base/file.h"
#include "kinema/base/text.h"
#include "kinema/mocap/bvh/bvh.h"
#include "kinema/mocap/io/clip_jobs.h"
#include "kinema/mocap/kinematics.h"
#include "kinema/render/renderer.h"
#include "validators.h"

namespace kinema::cli {
namespace {

// Makes a renderer of `backend` (so the backend is proven to work, shaders and all) and
// says what it is: enough to tell a golden image's failure on another machine from a
// regression.
void print_gl(const std::string& backend) {
  const render::Renderer renderer(to_gl_backend(backend));
  const render::GlInfo& gl = renderer.gl_info();
  std::string built;
  for (render::GlBackend b : render::built_gl_backends()) {
    built += (built.empty() ? "" : " ") + std::string(render::gl_backend_name(b));
  }
  std::printf("gl       %s (%s)\n", std::string(render::gl_backend_name(gl.backend)).c_str(),
              gl.platform.c_str());
  std::printf("renderer %s\n", gl.renderer.c_str());
  std::printf("version  %s\n", gl.version.c_str());
  std::printf("mesa     %s\n", gl.mesa_version.empty() ? "-" : gl.mesa_version.c_str());
  std::printf("built    %s\n", built.c_str());
}

// Characters, not bytes, for padding: names may be UTF-8.
std::size_t display_width(std::string_view text) {
  std::size_t width = 0;
  for (const char c : text) width += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return width;
}

std::string padded(std::string text, std::size_t width) {
  const std::size_t have = display_width(text);
  if (have < width) text.append(width - have, ' ');
  return text;
}

// One row a bone: its columns as wide as their longest cell, so that no name shifts the
// ones after it. An ASF bone's length is its own, from its start to its tip; a BVH joint is
// a point, and the bone to it from its parent joint is as long as its OFFSET (a root's
// OFFSET places it, and is no bone). Joint positions have no lengths of their own: the
// distance to the parent at the first frame (their channels, joint − parent).
void print_bones(const Clip& clip) {
  const Skeleton& skeleton = clip.skeleton;
  const bool bvh = clip.format == ClipFormat::bvh;
  const bool positions = clip.format == ClipFormat::positions && clip.motion.frame_count() > 0;
  std::vector<std::array<std::string, 5>> rows;
  rows.push_back({"#", positions ? "joint" : "bone", "parent",
                  bvh         ? "offset"
                  : positions ? "length at frame 0"
                              : "length",
                  "dof"});
  for (std::size_t i = 0; i < skeleton.bones.size(); ++i) {
    const Bone& bone = skeleton.bones[i];
    std::string dofs;
    for (Dof dof : bone.dofs) dofs += std::string(dofs.empty() ? "" : " ") + dof_name(dof);
    char length[32] = "-";
    if (positions && bone.parent >= 0) {
      const double* t = clip.motion.frame(0).data() + bone.channel_offset;
      std::snprintf(length, sizeof length, "%.4g", Eigen::Vector3d(t[0], t[1], t[2]).norm());
    } else if (!positions && (!bvh || bone.parent >= 0)) {
      std::snprintf(length, sizeof length, "%.4g", bvh ? bone.offset.norm() : bone.length);
    }
    // Names come from the file: escaped, as in error messages.
    rows.push_back({std::to_string(i), escape_for_terminal(bone.name),
                    bone.parent < 0 ? "-" : escape_for_terminal(skeleton.bones[bone.parent].name),
                    length, dofs.empty() ? "-" : dofs});
  }
  std::array<std::size_t, 4> widths{};
  for (const auto& row : rows)
    for (std::size_t c = 0; c < widths.size(); ++c)
      widths[c] = std::max(widths[c], display_width(row[c]));
  std::printf("\n");
  for (const auto& row : rows) {
    const std::string length = std::string(widths[3] - row[3].size(), ' ') + row[3];
    std::printf("  %s %s %s %s  %s\n", padded(row[0], widths[0]).c_str(),
                padded(row[1], widths[1]).c_str(), padded(row[2], widths[2]).c_str(),
                length.c_str(), row[4].c_str());
  }
}

// How a BVH's position channels were read, when it has any: "translation channels: replace
// OFFSET (3 joints), add to OFFSET (1 joint) (--bvh-translation auto)".
void print_translation_rules(const BvhTranslationCount& count) {
  if (count.added + count.replaced == 0) return;
  std::string rules;
  if (count.replaced) rules = "replace OFFSET (" + counted(count.replaced, "joint") + ")";
  if (count.added)
    rules += (rules.empty() ? "" : ", ") + std::string("add to OFFSET (") +
             counted(count.added, "joint") + ")";
  std::printf("translation channels: %s (--bvh-translation %s)\n", rules.c_str(),
              bvh_translation_name(motion_reading.bvh_translation));
}

// The clip's skeleton, its bones and, when it has frames, its motion. `motion_path`: the
// AMC, if one was given.
void print_clip(const InfoJob::Result& read, const std::string& motion_path) {
  const Clip& clip = read.clip;
  const Skeleton& skeleton = clip.skeleton;
  // Names come from the file: escaped, as in error messages.
  const auto text = [](std::string_view s) { return escape_for_terminal(s); };
  std::printf("skeleton %s\n", text(skeleton.path).c_str());
  if (!skeleton.name.empty()) std::printf("name     %s\n", text(skeleton.name).c_str());
  if (clip.format == ClipFormat::positions) {
    std::printf("joints   %zu positions per frame, no rotations\n", skeleton.bones.size());
  } else {
    std::printf("units    mass %g, length %g, angle %s\n", skeleton.mass_unit, skeleton.length_unit,
                skeleton.angles_in_degrees ? "deg" : "rad");
    std::printf("bones    %zu (%d channels per frame)\n", skeleton.bones.size(),
                skeleton.channel_count);
  }
  print_translation_rules(clip.bvh_translation);
  print_bones(clip);
  if (!read.bounds) return;
  const Bounds& box = *read.bounds;
  const Motion& motion = clip.motion;
  std::printf("\nmotion   %s\n", text(display_path(motion_path)).c_str());
  std::printf("frames   %d (%d to %d)\n", motion.frame_count(), motion.first_frame,
              motion.frame_number(motion.frame_count() - 1));
  std::printf("fps      %g\n", motion.frames_per_second);
  std::printf("duration %.3f s\n", motion.duration_seconds());
  std::printf("bounds   min (%.4g, %.4g, %.4g)  max (%.4g, %.4g, %.4g)\n", box.min.x(), box.min.y(),
              box.min.z(), box.max.x(), box.max.y(), box.max.z());
}

}  // namespace

void add_info_command(CLI::App& app) {
  struct Options {
    std::string skeleton_path, motion_path;
    double fps = 0;  // 0: the motion's own
    std::string gl;
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "info", "Describe a skeleton and, optionally, a motion; or the OpenGL backend (--gl)");
  add_clip_arguments(*cmd, options->skeleton_path, options->motion_path,
                     "Acclaim motion (.amc), optional");
  add_reading_options(*cmd);
  cmd->get_option("SKELETON")->required(false);  // not with --gl alone
  cmd->add_option("--fps-in", options->fps,
                  "Frames per second of the motion (AMC files carry none; default 120, as CMU's; "
                  "a BVH file's Frame Time gives its own)")
      ->check(frame_rate());
  // A flag with an optional value (--gl, --gl=egl), so that `info --gl walk.asf` does not
  // take the skeleton for a backend.
  cmd->add_flag("--gl{auto}", options->gl,
                "Print the OpenGL backend that renders (--gl=BACKEND: that one), its "
                "GL_RENDERER, GL_VERSION and Mesa version")
      ->check(gl_backend_name());
  cmd->callback([options] {
    if (options->gl.empty() && options->skeleton_path.empty())
      throw CLI::RequiredError("SKELETON (or --gl)");  // a usage error, as when required
    // Both files read, and every figure worked out, before the first line is printed: a
    // failure prints nothing on stdout.
    std::optional<InfoJob::Result> read;
    if (!options->skeleton_path.empty()) {
      InfoJob job{options->skeleton_path, options->motion_path, {}};
      if (options->fps > 0) job.reading.frames_per_second = options->fps;
      job.reading = reading_options(job.reading);
      read = job.run(print_warning);
    }
    if (!options->gl.empty()) {
      print_gl(options->gl);
      if (!read) return;
      std::printf("\n");
    }
    print_clip(*read, read->clip.format == ClipFormat::acclaim ? options->motion_path
                                                               : options->skeleton_path);
  });
}

}  // namespace kinema::cli
