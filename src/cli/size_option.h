// WIDTHxHEIGHT options (--size, --cell).
#pragma once

#include <string>
#include <string_view>

#include "kinema/base/error.h"
#include "kinema/base/text.h"
#include "kinema/render/renderer.h"
#include "usage.h"

namespace kinema::cli {

// Parses "640x480" into width and height, each 1 to Renderer::max_size; UsageError naming
// `option` otherwise.
inline void parse_size(const std::string& option, const std::string& text, int& width,
                       int& height) {
  const std::size_t x = text.find_first_of("xX");
  long long w = 0, h = 0;  // wide enough that an overflowing size is out of range, not wrapped
  if (x == std::string::npos || !parse_number(std::string_view(text).substr(0, x), w) ||
      !parse_number(std::string_view(text).substr(x + 1), h))
    throw UsageError(option + ": expected WIDTHxHEIGHT (e.g. 640x480), got " + quote(text));
  if (w < 1 || h < 1 || w > render::Renderer::max_size || h > render::Renderer::max_size)
    throw UsageError(option + ": expected a width and height from 1 to " +
                     std::to_string(render::Renderer::max_size) + ", got " + quote(text));
  width = int(w);
  height = int(h);
}

}  // namespace kinema::cli
