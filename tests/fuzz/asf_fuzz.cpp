// libFuzzer target: the ASF reader. Any input either parses into a skeleton whose arrays
// agree with each other, or throws InputError; nothing else (no crash, no other exception,
// no sanitizer report). Run through scripts/fuzz.sh; tests/fuzz/README.md has the record.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "kinema/base/error.h"
#include "kinema/mocap/acclaim/acclaim.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const kinema::Skeleton skeleton = kinema::parse_asf(text, "fuzz.asf");
    int channels = 0;
    for (std::size_t i = 0; i < skeleton.bones.size(); ++i) {
      const kinema::Bone& bone = skeleton.bones[i];
      // Parents come first; channel offsets are the running sum of DOFs.
      if (i > 0 && (bone.parent < 0 || std::size_t(bone.parent) >= i)) std::abort();
      if (bone.channel_offset != channels) std::abort();
      channels += int(bone.dofs.size());
    }
    if (channels != skeleton.channel_count) std::abort();
  } catch (const kinema::InputError&) {
  }
  return 0;
}
