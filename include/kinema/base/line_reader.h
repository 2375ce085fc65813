// Text files a line at a time: what kinema's line-based formats (ASF, AMC, BVH, the CSV of
// manifests and joint positions, warp maps) all treat alike, in one place. A UTF-8 byte
// order mark at the start (some Windows editors and Excel's "CSV UTF-8" write one) is not
// text; lines end in LF or CRLF and are numbered from 1, for `path:line:` messages; a final
// line break does not start an empty line. Trimming is text.h's trim_blanks. Where a comment
// ('#') may start is each format's own rule (ASF and AMC: anywhere on a line, as the
// tokenizer reads it; CSV: the first column only, since a cell may begin with '#'; warp
// maps: the first character that is not blank; BVH has none), so comments are left to them.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string_view>

namespace kinema {

// `text` without a UTF-8 byte order mark at its start.
std::string_view without_byte_order_mark(std::string_view text);

// The lines of a text, found one at a time as they are read (never all listed, so that
// 100 MB of blank lines cost no more memory than their bytes). Views into the text, which
// must outlive the reader.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(without_byte_order_mark(text)) {}

  // Moves to the next line; false after the last, when number() stays the last line's.
  bool next();
  // The current line without its line break (LF or CRLF).
  std::string_view line() const { return line_; }
  // The current line with its LF, if it has one, for parsers fed whole physical lines.
  std::string_view line_with_break() const {
    return text_.substr(line_start_, std::min(next_start_, text_.size()) - line_start_);
  }
  // The current line's number, from 1; 0 before the first.
  int number() const { return number_; }
  // The text after the BOM: the one the lines are views into.
  std::string_view text() const { return text_; }

 private:
  std::string_view text_;
  std::string_view line_;
  std::size_t line_start_ = 0;
  std::size_t next_start_ = 0;  // where the line after the current one starts
  int number_ = 0;
};

}  // namespace kinema
