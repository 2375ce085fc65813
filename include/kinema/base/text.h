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

// `text` made safe to print on one terminal line: control bytes (ESC, BEL, newlines...)
// and bytes that are not UTF-8 become \xNN escapes, a backslash becomes two.
std::string escape_for_terminal(std::string_view text);

// A token from a file or an option for an error message: escaped, in single quotes, and
// cut to its first `max_chars` characters with an ellipsis, so that a 10 MB line does not
// become a 10 MB message.
std::string quote(std::string_view text, std::size_t max_chars = 60);

}  // namespace kinema
