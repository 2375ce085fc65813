#include "kinema/base/text.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>

namespace kinema {
namespace {

template <typename T>
bool parse_with_from_chars(std::string_view text, T& value) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  // from_chars takes a '-' but not a '+'; "+-1" stays an error.
  if (first != last && *first == '+' && last - first > 1 && first[1] != '-') ++first;
  T parsed{};
  const auto [end, ec] = std::from_chars(first, last, parsed);
  if (ec != std::errc() || end != last || text.empty()) return false;
  value = parsed;
  return true;
}

// Length of the UTF-8 sequence starting at s[i] if it is well formed (no overlong forms,
// no surrogates, at most U+10FFFF), else 0.
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = byte(i);
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // range of the second byte
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  return n;
}

// The code point of the well-formed UTF-8 sequence of `n` bytes at s[i].
char32_t code_point(std::string_view s, std::size_t i, std::size_t n) {
  const auto byte = [&](std::size_t k) { return char32_t(static_cast<unsigned char>(s[i + k])); };
  if (n == 2) return (byte(0) & 0x1F) << 6 | (byte(1) & 0x3F);
  if (n == 3) return (byte(0) & 0x0F) << 12 | (byte(1) & 0x3F) << 6 | (byte(2) & 0x3F);
  return (byte(0) & 0x07) << 18 | (byte(1) & 0x3F) << 12 | (byte(2) & 0x3F) << 6 | (byte(3) & 0x3F);
}

// Valid UTF-8 that a terminal still obeys or that rearranges what follows: the C1 controls
// (U+0080-U+009F; U+009B is CSI, which starts an escape sequence as ESC [ does), the bidi
// marks, embeddings, overrides and isolates (U+061C, U+200E-U+200F, U+202A-U+202E,
// U+2066-U+2069: "Trojan Source", CVE-2021-42574) and the line and paragraph separators
// (U+2028-U+2029: a line break inside a one-line message).
bool is_hidden_control(char32_t c) {
  return (c >= 0x80 && c <= 0x9F) || c == 0x61C || c == 0x200E || c == 0x200F ||
         (c >= 0x2028 && c <= 0x202E) || (c >= 0x2066 && c <= 0x2069);
}

void append_hex(std::string& out, std::string_view bytes) {
  for (const char b : bytes) {
    char hex[5];
    std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned char>(b));
    out += hex;
  }
}

// Appends text[i...] escaped, at most `max_chars` characters; returns the index after. A
// backslash is doubled only with `double_backslashes` (quote's tokens, where "\\x1b" must
// not read as an escaped ESC); escape_for_terminal leaves it, so that a message holding
// quoted tokens is not escaped twice ('\\x1b' for '\x1b').
std::size_t append_escaped(std::string& out, std::string_view text, std::size_t max_chars,
                           bool double_backslashes) {
  std::size_t i = 0, chars = 0;
  while (i < text.size() && chars < max_chars) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7F) {
      if (c == '\\' && double_backslashes) out += '\\';
      out += char(c);
      ++i;
    } else if (const std::size_t n = c >= 0x80 ? utf8_length(text, i) : 0; n > 0) {
      if (is_hidden_control(code_point(text, i, n)))
        append_hex(out, text.substr(i, n));
      else
        out.append(text.substr(i, n));
      i += n;
    } else {
      append_hex(out, text.substr(i, 1));
      ++i;
    }
    ++chars;
  }
  return i;
}

}  // namespace

bool parse_number(std::string_view text, int& value) { return parse_with_from_chars(text, value); }
bool parse_number(std::string_view text, long long& value) {
  return parse_with_from_chars(text, value);
}
bool parse_number(std::string_view text, double& value) {
  return parse_with_from_chars(text, value);
}

bool parse_byte_size(std::string_view text, std::uint64_t& bytes) {
  int shift = 0;
  if (!text.empty()) {
    const std::string_view suffixes = "KMGT";
    const std::size_t k = suffixes.find(char(text.back() & ~0x20));  // either case
    if (k != std::string_view::npos) {
      shift = 10 * int(k + 1);
      text.remove_suffix(1);
    }
  }
  long long count = 0;
  if (text.empty() || text[0] == '-' || text[0] == '+' || !parse_number(text, count)) return false;
  if (count <= 0 || count > (1LL << 62 >> shift)) return false;
  bytes = std::uint64_t(count) << shift;
  return true;
}

bool equal_ignoring_case(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

std::string_view trim_blanks(std::string_view text) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!text.empty() && blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && blank(text.back())) text.remove_suffix(1);
  return text;
}

std::string lowercase(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string escape_for_terminal(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  append_escaped(out, text, text.size(), /*double_backslashes=*/false);
  return out;
}

std::string one_line(std::string_view text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.remove_suffix(1);
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') continue;
    if (text[i] == '\n' || text[i] == '\r')
      out += "; ";
    else
      out += text[i];
  }
  return out;
}

std::string counted(long long count, std::string_view noun) {
  return std::to_string(count) + " " + std::string(noun) + (count == 1 ? "" : "s");
}

std::string quote(std::string_view text, std::size_t max_chars) {
  std::string out = "'";
  if (append_escaped(out, text, max_chars, /*double_backslashes=*/true) < text.size())
    out += "\xE2\x80\xA6";  // …
  out += '\'';
  return out;
}

}  // namespace kinema
