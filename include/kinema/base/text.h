// Text at the edges of the program: the one checked number parser that every file reader
// and option uses, and the quoting that makes untrusted text safe to print.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace kinema {

// The whole of `text` as a number: decimal, an optional leading '+' or '-', no white space,
// nothing left over. Integers fail on overflow instead of wrapping; doubles accept what
// std::from_chars does (so also "inf" and "nan": callers decide about those) and fail when
// the value is out of range. Returns false and leaves `value` alone on failure.
bool parse_number(std::string_view text, int& value);
bool parse_number(std::string_view text, long long& value);
bool parse_number(std::string_view text, double& value);

// A size in bytes: a whole number with an optional binary suffix K, M, G or T (KiB, MiB,
// GiB, TiB; "2G" is 2^31). False on anything else, zero, or a size beyond 2^62.
bool parse_byte_size(std::string_view text, std::uint64_t& bytes);

// Whether `a` and `b` are the same but for the case of ASCII letters (file keywords).
bool equal_ignoring_case(std::string_view a, std::string_view b);

// `text` without the blanks (spaces, tabs, CRs) at either end.
std::string_view trim_blanks(std::string_view text);

// `text` with its ASCII letters in lower case (names compared without regard to case).
std::string lowercase(std::string_view text);

// `text` made safe to print on one terminal line: control bytes (ESC, BEL, newlines...),
// the C1 controls (U+0080-U+009F, CSI among them), bidi overrides and isolates, the line
// separators, and bytes that are not UTF-8 become \xNN escapes, byte by byte. Backslashes
// are left as they are, so that a message holding quote()d tokens is not escaped twice.
std::string escape_for_terminal(std::string_view text);

// A library's message on one line: its line breaks (OpenImageIO's geterror() gives one line
// per error) become "; ", and a final one goes.
std::string one_line(std::string_view text);

// A token from a file or an option for an error message: escaped as above but with a
// backslash doubled (so that '\\x1b' is not an escaped ESC), in single quotes, and cut to
// its first `max_chars` characters with an ellipsis, so that a 10 MB line does not become a
// 10 MB message. escape_for_terminal leaves what quote returns unchanged.
std::string quote(std::string_view text, std::size_t max_chars = 60);

// A count and its noun for a message: "1 frame", "0 frames", "2 frames" (the noun's plural
// is an s added).
std::string counted(long long count, std::string_view noun);

}  // namespace kinema
