#include "amc_frame_rate.h"

#include "kinema/base/error.h"
#include "kinema/base/number_format.h"
#include "kinema/base/text.h"
#include "kinema/mocap/motion.h"

namespace kinema {
namespace {

constexpr std::string_view prefix = "# kinema: frames-per-second";

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

}  // namespace

std::string frame_rate_comment(double frames_per_second) {
  std::string line(prefix);
  line += ' ';
  append_number(line, frames_per_second);
  line += '\n';
  return line;
}

std::optional<double> read_frame_rate_comment(std::string_view line, const std::string& path,
                                              int line_number) {
  line = trim_blanks(line);
  if (!line.starts_with(prefix)) return std::nullopt;
  const std::string_view rest = line.substr(prefix.size());
  if (!rest.empty() && !is_blank(rest.front())) return std::nullopt;  // another comment
  const std::string_view value = trim_blanks(rest);
  double rate = 0;
  if (!parse_number(value, rate) || !Motion::valid_frames_per_second(rate)) {
    std::string range;
    append_number(range, Motion::min_frames_per_second);
    range += " to ";
    append_number(range, Motion::max_frames_per_second);
    fail_at(path, line_number,
            "the frame rate " + quote(value) + " is not a number from " + range + " (in '" +
                std::string(prefix) + " N')");
  }
  return rate;
}

}  // namespace kinema
