// `kinema render` of several motions: which files make which motion, and the scene's options.
#include <fstream>

#include "kinema/base/error.h"
#include "kinema/base/file_kind.h"
#include "kinema/base/text.h"
#include "render_options.h"
#include "usage.h"
#include "validators.h"

namespace kinema::cli {
namespace {

// The kind of a file as far as pairing goes: by its extension, else by its first bytes.
FileKind pairing_kind(const std::string& path) {
  const FileKind by_name = file_kind_for_path(path);
  if (by_name != FileKind::unknown || path == "-") return by_name;
  std::ifstream in(path, std::ios::binary);
  std::string start(4096, '\0');
  in.read(start.data(), std::streamsize(start.size()));
  start.resize(std::size_t(std::max<std::streamsize>(in.gcount(), 0)));
  return sniff_file_kind(start);
}

}  // namespace

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> names(1);
  for (char c : text) {
    if (c == ',')
      names.emplace_back();
    else
      names.back() += c;
  }
  return names;
}

void add_scene_options(CLI::App& cmd, SceneChoice& o, bool with_more) {
  if (with_more)
    cmd.add_option(
        "MORE", o.more,
        "More motions, drawn with the first (ground truth first, then predictions), "
        "synchronised by time. Each is a BVH file or joint positions alone, or an AMC "
        "motion, which takes the nearest ASF skeleton before it in the list: "
        "'a.asf 1.amc 2.amc b.bvh' is three motions, two of a.asf. An ASF with no "
        "AMC after it, and an AMC with no ASF before it, are refused. Each is resampled to "
        "the video's --fps-out, or for frames to the first motion's rate (--frames "
        "and the files then count the scene's frames from 0)");
  CLI::Option_group* group = cmd.add_option_group(
      "Several motions", "With more than one motion (MORE, or two BVH or joint-position files)");
  group
      ->add_option("--layout", o.layout,
                   "overlay: every figure in one world, one camera framing them all, each "
                   "motion in its own colours; side: each in its own panel, all panels seen "
                   "by one camera, so that speeds and places compare")
      ->check(CLI::IsMember({"overlay", "side"}))
      ->capture_default_str();
  group->add_option("--columns", o.columns, "--layout side: panels per row (default: one row)")
      ->check(CLI::Range(1, 64));
  group
      ->add_option("--offset", o.offset,
                   "--layout overlay: shift each next figure this far (length units) along "
                   "the camera's right axis, side by side in one world")
      ->check(number_in());
  group->add_flag("--align-end", o.align_end,
                  "Let the motions end together (a shorter one starts late, holding its first "
                  "pose, dimmed) instead of starting together");
  group
      ->add_option("--names", o.names,
                   "Captions for the motions with --label, separated by commas (default: "
                   "the files' stems)")
      ->type_name("LIST");
}

std::vector<render::SceneInput> pair_motion_files(const std::vector<std::string>& files) {
  std::vector<render::SceneInput> motions;
  std::string skeleton;       // the nearest ASF so far
  bool skeleton_used = true;  // by an AMC after it
  const auto check_used = [&] {
    if (!skeleton_used)
      throw UsageError(quote(skeleton) +
                       ": an ASF skeleton with no AMC motion after it (give its motion next: "
                       "walk.asf walk.amc)");
  };
  for (const std::string& file : files) {
    const FileKind kind = pairing_kind(file);
    if (kind == FileKind::asf) {
      check_used();
      skeleton = file, skeleton_used = false;
    } else if (kind == FileKind::amc) {
      if (skeleton.empty())
        throw UsageError(quote(file) +
                         ": an AMC motion needs its ASF skeleton before it in the list (e.g. "
                         "walk.asf walk.amc)");
      motions.push_back({skeleton, file, nullptr, ""});
      skeleton_used = true;
    } else {
      motions.push_back({file, "", nullptr, ""});
    }
  }
  check_used();
  return motions;
}

std::optional<render::SceneJob> make_scene_job(const std::string& skeleton,
                                               const std::string& motion, const SceneChoice& choice,
                                               const render::RenderJob& job) {
  std::vector<std::string> files{skeleton};
  if (!motion.empty()) files.push_back(motion);
  files.insert(files.end(), choice.more.begin(), choice.more.end());
  // SKELETON MOTION as always, unless both are motions of their own (two BVH files).
  const auto alone = [](const std::string& file) {
    const FileKind kind = pairing_kind(file);
    return file != "-" && kind != FileKind::asf && kind != FileKind::amc;
  };
  if (files.size() == 1 || (files.size() == 2 && !(alone(files[0]) && alone(files[1]))))
    return std::nullopt;
  return make_scene_job(files, choice, job);
}

render::SceneJob make_scene_job(const std::vector<std::string>& files, const SceneChoice& choice,
                                const render::RenderJob& job) {
  render::SceneJob scene;
  scene.motions = pair_motion_files(files);
  if (!choice.names.empty()) {
    const std::vector<std::string> names = split_commas(choice.names);
    if (names.size() != scene.motions.size())
      throw UsageError("--names: " + counted(long(names.size()), "name") + " for " +
                       counted(long(scene.motions.size()), "motion"));
    for (std::size_t m = 0; m < names.size(); ++m) scene.motions[m].name = names[m];
  }
  scene.output = job;
  scene.scene.layout = render::scene_layout_from_name(choice.layout).value();
  scene.scene.columns = choice.columns;
  scene.scene.offset = choice.offset;
  scene.scene.align_end = choice.align_end;
  try {
    scene.validate();
  } catch (const InputError& e) {
    rethrow_naming_option(e);
  }
  return scene;
}

}  // namespace kinema::cli
