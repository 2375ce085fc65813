// libFuzzer target: the BVH reader and writer. Any input either parses into a clip whose
// skeleton and motion agree with each other (and whose forward kinematics runs), or throws
// InputError; nothing else (no crash, no other exception, no sanitizer report). A clip read is
// written back (format_bvh), in bytes linear in its size, and that text reads back with the
// same bones, each keeping its name (but a joint without channels or children, which is
// written as an End Site and named as one).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/base/error.h"
#include "kinema/mocap/bvh/bvh.h"
#include "kinema/mocap/kinematics.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const kinema::Clip clip = kinema::parse_bvh(text, "fuzz.bvh");
    int channels = 0;
    for (std::size_t i = 0; i < clip.skeleton.bones.size(); ++i) {
      const kinema::Bone& bone = clip.skeleton.bones[i];
      if (bone.parent >= 0 && std::size_t(bone.parent) >= i) std::abort();
      if (bone.channel_offset != channels) std::abort();
      channels += int(bone.dofs.size());
    }
    if (channels != clip.skeleton.channel_count) std::abort();
    if (clip.motion.channel_count != channels || clip.motion.frame_count() < 1) std::abort();
    kinema::Pose pose;
    kinema::forward_kinematics(clip.skeleton, clip.motion.frame(0), pose);

    const std::string written = kinema::format_bvh(clip.skeleton, clip.motion);
    // A line at most 32 tabs, a name, 6 channels or 3 numbers; a value at most 25 bytes.
    if (written.size() > 1000 * clip.skeleton.bones.size() + 26 * clip.motion.channels.size() + 100)
      std::abort();
    kinema::Clip back;
    try {
      back = kinema::parse_bvh(written, "written.bvh");
    } catch (const kinema::InputError&) {
      std::abort();  // kinema wrote what it cannot read
    }
    if (back.skeleton.bones.size() != clip.skeleton.bones.size()) std::abort();
    std::vector<bool> has_child(clip.skeleton.bones.size(), false);
    for (const kinema::Bone& bone : clip.skeleton.bones)
      if (bone.parent >= 0) has_child[std::size_t(bone.parent)] = true;
    for (std::size_t i = 0; i < clip.skeleton.bones.size(); ++i) {
      const kinema::Bone& bone = clip.skeleton.bones[i];
      const bool written_as_end_site = bone.parent >= 0 && bone.dofs.empty() && !has_child[i];
      if (!written_as_end_site && back.skeleton.bones[i].name != bone.name) std::abort();
    }
  } catch (const kinema::InputError&) {
  }
  return 0;
}
