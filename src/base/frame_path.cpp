#include <algorithm>
#include <cstdio>
#include <string>
#include <string_view>

#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/text.h"

namespace kinema {
namespace {
// Finds the one integer field; returns false when there is none. Throws on a bad one.
bool find_frame_field(std::string_view pattern, std::size_t& begin, std::size_t& end, int& width,
                      bool& zero_pad) {
  bool found = false;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') continue;
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    const bool zero = j < pattern.size() && pattern[j] == '0';
    int digits = 0;
    while (j < pattern.size() && pattern[j] >= '0' && pattern[j] <= '9') {
      digits = std::min(digits * 10 + (pattern[j] - '0'), 1000);  // saturates: no overflow
      ++j;
    }
    if (j >= pattern.size() || pattern[j] != 'd' || digits > 32) {
      throw InputError("output pattern '" + std::string(pattern) +
                       "': only one %d, %5d or %05d field is allowed (%% for a literal %)");
    }
    if (found) {
      throw InputError("output pattern " + quote(pattern) + " has more than one %d field");
    }
    found = true;
    begin = i;
    end = j + 1;
    width = digits;
    zero_pad = zero;
    i = j;
  }
  return found;
}

std::string unescape_percent(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '%' && i + 1 < text.size() && text[i + 1] == '%') ++i;
  }
  return out;
}
}  // namespace

bool has_frame_field(std::string_view pattern) {
  std::size_t begin = 0, end = 0;
  int width = 0;
  bool zero = false;
  return find_frame_field(pattern, begin, end, width, zero);
}

std::string format_frame_path(std::string_view pattern, int frame_number) {
  std::size_t begin = 0, end = 0;
  int width = 0;
  bool zero = false;
  if (!find_frame_field(pattern, begin, end, width, zero)) return unescape_percent(pattern);
  char number[48];
  std::snprintf(number, sizeof number, zero ? "%0*d" : "%*d", width, frame_number);
  return unescape_percent(pattern.substr(0, begin)) + number +
         unescape_percent(pattern.substr(end));
}

}  // namespace kinema
