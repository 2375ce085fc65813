// The one number parser and the quoting of untrusted text (text.h).
#include "kinema/base/text.h"

#include <gtest/gtest.h>

#include <limits>

namespace kinema {
namespace {

TEST(ParseNumber, IntegersAreWholeAndDoNotWrap) {
  int i = 7;
  EXPECT_TRUE(parse_number("42", i));
  EXPECT_EQ(i, 42);
  EXPECT_TRUE(parse_number("+42", i));
  EXPECT_EQ(i, 42);
  EXPECT_TRUE(parse_number("-2147483648", i));
  EXPECT_EQ(i, std::numeric_limits<int>::min());
  i = 7;
  for (const char* bad :
       {"", "+", "-", "+-1", "4294967298", "2147483648", "1.5", "12x", " 1", "1 ", "0x10"}) {
    EXPECT_FALSE(parse_number(bad, i)) << bad;
    EXPECT_EQ(i, 7) << "left alone on failure: " << bad;
  }
  long long l = 0;
  EXPECT_TRUE(parse_number("4294967298", l));
  EXPECT_EQ(l, 4294967298LL);
  EXPECT_FALSE(parse_number("99999999999999999999", l));
}

TEST(ParseNumber, Doubles) {
  double d = 0;
  EXPECT_TRUE(parse_number("+1.5e3", d));
  EXPECT_EQ(d, 1500.0);
  EXPECT_TRUE(parse_number(".5", d));
  EXPECT_EQ(d, 0.5);
  EXPECT_FALSE(parse_number("1e400", d));  // out of range, not inf
  EXPECT_FALSE(parse_number("1.5.", d));
  EXPECT_FALSE(parse_number("", d));
}

TEST(ParseByteSize, SuffixesAndLimits) {
  std::uint64_t b = 0;
  EXPECT_TRUE(parse_byte_size("4096", b));
  EXPECT_EQ(b, 4096u);
  EXPECT_TRUE(parse_byte_size("2G", b));
  EXPECT_EQ(b, std::uint64_t(2) << 30);
  EXPECT_TRUE(parse_byte_size("500m", b));
  EXPECT_EQ(b, std::uint64_t(500) << 20);
  for (const char* bad : {"", "G", "0", "-5", "+5", "1.5G", "5X", "99999999999T", "1e9"})
    EXPECT_FALSE(parse_byte_size(bad, b)) << bad;
}

TEST(Quote, EscapesControlBytesAndBadUtf8AndCutsLongText) {
  EXPECT_EQ(quote("bone"), "'bone'");
  EXPECT_EQ(quote("\x1b[31mred\x07"), "'\\x1b[31mred\\x07'");
  EXPECT_EQ(quote("a\\b"), "'a\\\\b'");
  EXPECT_EQ(quote("caf\xC3\xA9"), "'caf\xC3\xA9'");                           // UTF-8 stays
  EXPECT_EQ(quote("\xC3(\xFF\xED\xA0\x80"), "'\\xc3(\\xff\\xed\\xa0\\x80'");  // broken, surrogate
  EXPECT_EQ(quote(std::string(100, 'x'), 10), "'xxxxxxxxxx\xE2\x80\xA6'");
  EXPECT_EQ(escape_for_terminal("line\nnext\r"), "line\\x0anext\\x0d");
}

}  // namespace
}  // namespace kinema
