// The one line reader of the text formats (line_reader.h) and the trimming and lower-casing
// of text.h it shares with them.
#include "kinema/base/line_reader.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "kinema/base/text.h"

namespace kinema {
namespace {

std::vector<std::string> lines_of(std::string_view text) {
  std::vector<std::string> out;
  LineReader lines(text);
  while (lines.next()) {
    EXPECT_EQ(lines.number(), int(out.size()) + 1);
    out.emplace_back(lines.line());
  }
  return out;
}

using Lines = std::vector<std::string>;

TEST(LineReader, SplitsAtLfAndCrlfAndNumbersFromOne) {
  EXPECT_EQ(lines_of("a\nb\r\nc"), (Lines{"a", "b", "c"}));
  EXPECT_EQ(lines_of("a\n\n b \r\n"), (Lines{"a", "", " b "}));
  // A CR inside a line is the line's; only the one before the LF goes.
  EXPECT_EQ(lines_of("a\rb\r\r\n"), (Lines{"a\rb\r"}));
}

TEST(LineReader, AFinalLineBreakStartsNoLine) {
  EXPECT_EQ(lines_of("a\n"), (Lines{"a"}));
  EXPECT_EQ(lines_of(""), Lines{});
  EXPECT_EQ(lines_of("\n"), (Lines{""}));
}

TEST(LineReader, SkipsAByteOrderMarkAtTheStartOnly) {
  EXPECT_EQ(lines_of("\xEF\xBB\xBF"
                     "a\n\xEF\xBB\xBF"
                     "b"),
            (Lines{"a",
                   "\xEF\xBB\xBF"
                   "b"}));
  EXPECT_EQ(lines_of("\xEF\xBB\xBF"), Lines{});
  EXPECT_EQ(without_byte_order_mark("\xEF\xBB\xBF"
                                    "x"),
            "x");
  EXPECT_EQ(without_byte_order_mark("\xEF\xBB"), "\xEF\xBB");
}

TEST(LineReader, KeepsItsNumberAfterTheLastLine) {
  LineReader lines("a\nb\n");
  while (lines.next()) {
  }
  EXPECT_EQ(lines.number(), 2);
  EXPECT_FALSE(lines.next());
  EXPECT_EQ(lines.number(), 2);
  EXPECT_EQ(lines.line(), "");
}

TEST(LineReader, GivesPhysicalLinesWithTheirBreaks) {
  LineReader lines(
      "\xEF\xBB\xBF"
      "a,b\r\n\"c\nd\"\nlast");
  std::vector<std::string> physical;
  while (lines.next()) physical.emplace_back(lines.line_with_break());
  EXPECT_EQ(physical, (Lines{"a,b\r\n", "\"c\n", "d\"\n", "last"}));
}

TEST(Text, TrimsBlanksAndLowerCasesAscii) {
  EXPECT_EQ(trim_blanks(" \t a b\r \t"), "a b");
  EXPECT_EQ(trim_blanks("\n a \n"), "\n a \n");  // line breaks are the line reader's
  EXPECT_EQ(trim_blanks(" \r\t"), "");
  EXPECT_EQ(lowercase("LeftFoot.PNG \xC3\x89"), "leftfoot.png \xC3\x89");
}

}  // namespace
}  // namespace kinema
