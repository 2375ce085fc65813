#include "kinema/base/line_reader.h"

namespace kinema {

std::string_view without_byte_order_mark(std::string_view text) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  return text;
}

bool LineReader::next() {
  if (next_start_ >= text_.size()) {
    line_start_ = text_.size();
    line_ = text_.substr(line_start_);
    return false;
  }
  std::size_t end = text_.find('\n', next_start_);
  if (end == std::string_view::npos) end = text_.size();
  line_start_ = next_start_;
  line_ = text_.substr(line_start_, end - line_start_);
  next_start_ = end + 1;
  ++number_;
  if (line_.ends_with('\r')) line_.remove_suffix(1);
  return true;
}

}  // namespace kinema
