// libFuzzer target: every parser of option values. The first byte picks the parser, the
// rest is the option's text. Each parser returns a value within its documented bounds or
// throws InputError (or returns false); the quoting never lets a control byte through;
// a shard is within its count and its block within the run.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "../../src/cli/size_option.h"
#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/shard.h"
#include "kinema/base/text.h"
#include "kinema/image/image.h"
#include "kinema/mocap/timewarp.h"
#include "kinema/render/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 8) {
      case 0: {
        int width = 0, height = 0;
        kinema::cli::parse_size("--size", text, width, height);
        if (width < 1 || height < 1 || width > kinema::render::Renderer::max_size ||
            height > kinema::render::Renderer::max_size)
          std::abort();
        break;
      }
      case 1:
        for (const kinema::WarpPin& pin : kinema::parse_warp_pins(text))
          if (!std::isfinite(pin.old_frame) || !std::isfinite(pin.new_frame)) std::abort();
        break;
      case 2: {
        const int frame = int(std::hash<std::string>{}(text) % 2000001) - 1000000;
        const std::string path = kinema::format_frame_path(text, frame);
        if (path.size() > text.size() + 64) std::abort();  // a width is at most 32
        kinema::has_frame_field(text);
        break;
      }
      case 3: {
        std::uint64_t bytes = 0;
        if (kinema::parse_byte_size(text, bytes) &&
            (bytes == 0 || bytes > (std::uint64_t(1) << 62)))
          std::abort();
        break;
      }
      case 4: {
        const kinema::render::Color c = kinema::render::parse_color(text);
        for (float v : {c.r, c.g, c.b})
          if (!(v >= 0.0f && v <= 1.0f)) std::abort();
        break;
      }
      case 5: {
        int i = 0;
        long long l = 0;
        double d = 0;
        kinema::parse_number(text, i);
        kinema::parse_number(text, l);
        kinema::parse_number(text, d);
        break;
      }
      case 6: {
        const std::string quoted = kinema::quote(text);
        for (const std::string& out : {quoted, kinema::escape_for_terminal(text)}) {
          for (unsigned char c : out)
            if (c < 0x20 || c == 0x7f) std::abort();
          // No C1 control (C2 80-9F) and no bidi control (E2 80 AA-AE, E2 81 A6-A9) as UTF-8.
          for (std::size_t k = 0; k + 1 < out.size(); ++k) {
            const auto at = [&](std::size_t j) { return static_cast<unsigned char>(out[j]); };
            if (at(k) == 0xC2 && at(k + 1) >= 0x80 && at(k + 1) <= 0x9F) std::abort();
            if (k + 2 < out.size() && at(k) == 0xE2 &&
                ((at(k + 1) == 0x80 && at(k + 2) >= 0xAA && at(k + 2) <= 0xAE) ||
                 (at(k + 1) == 0x81 && at(k + 2) >= 0xA6 && at(k + 2) <= 0xA9)))
              std::abort();
          }
        }
        // A message holding a quoted token is escaped again on its way out: no change.
        if (kinema::escape_for_terminal(quoted) != quoted) std::abort();
        break;
      }
      case 7: {
        // --shard I/N, and the blocks it gives of a run of any length.
        const kinema::Shard shard = kinema::parse_shard(text);
        if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count) std::abort();
        const int total = int(std::hash<std::string>{}(text) % 100000);
        const kinema::ShardBlock block = kinema::shard_block(shard, total);
        if (block.begin < 0 || block.begin > block.end || block.end > total) std::abort();
        break;
      }
    }
  } catch (const kinema::InputError&) {
  }
  return 0;
}
