// WIDTHxHEIGHT options (--size, --cell).
#pragma once

#include <cstdio>
#include <string>

#include "kinema/error.h"
#include "kinema/render/renderer.h"

namespace kinema::cli {

// Parses "640x480" into width and height, each 1 to Renderer::max_size; InputError naming
// `option` otherwise.
inline void parse_size(const std::string& option, const std::string& text, int& width,
                       int& height) {
  int w = 0, h = 0;
  char x = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X'))
    throw InputError(option + " '" + text + "': expected WIDTHxHEIGHT, e.g. 640x480");
  if (w < 1 || h < 1 || w > render::Renderer::max_size || h > render::Renderer::max_size)
    throw InputError(option + " '" + text + "': width and height must be 1 to 16384");
  width = w;
  height = h;
}

}  // namespace kinema::cli
