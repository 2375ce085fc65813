// libFuzzer target: the BVH reader. Any input either parses into a clip whose skeleton and
// motion agree with each other (and whose forward kinematics runs), or throws InputError;
// nothing else (no crash, no other exception, no sanitizer report).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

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
  } catch (const kinema::InputError&) {
  }
  return 0;
}
