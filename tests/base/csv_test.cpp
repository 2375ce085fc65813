// parse_csv: RFC 4180 cells, comment and blank lines, and the line each record starts on.
#include "kinema/base/csv.h"

#include <gtest/gtest.h>

#include "kinema/base/error.h"

namespace kinema {
namespace {

using Cells = std::vector<std::string>;

std::string error_of(const std::string& text) {
  try {
    parse_csv(text, "m.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Csv, CellsQuotesAndLineNumbers) {
  const auto records = parse_csv(
      "# jobs\n"
      "skeleton,motion,output\n"
      "\n"
      "a.asf, b.amc ,\"out, \"\"x\"\"/f_%05d.png\"\n"
      "  \t\n"
      "# a comment between records\n"
      "\"two\nlines\",,\" kept \"\n"
      "last,line,no newline",
      "m.csv");
  ASSERT_EQ(records.size(), 4u);
  EXPECT_EQ(records[0].line, 2);
  EXPECT_EQ(records[0].cells, (Cells{"skeleton", "motion", "output"}));
  EXPECT_EQ(records[1].line, 4);
  EXPECT_EQ(records[1].cells, (Cells{"a.asf", "b.amc", "out, \"x\"/f_%05d.png"}));
  EXPECT_EQ(records[2].line, 7);
  EXPECT_EQ(records[2].cells, (Cells{"two\nlines", "", " kept "}));
  EXPECT_EQ(records[3].line, 9) << "after a cell that spans two lines";
  EXPECT_EQ(records[3].cells, (Cells{"last", "line", "no newline"}));
}

TEST(Csv, CrLfAndAHashInsideARecordIsText) {
  const auto records = parse_csv("a,b\r\n#c,d\r\n\"x\n#y\",z\r\n", "m.csv");
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].cells, (Cells{"a", "b"}));
  EXPECT_EQ(records[1].line, 3);
  EXPECT_EQ(records[1].cells, (Cells{"x\n#y", "z"}));
  EXPECT_TRUE(parse_csv("", "m.csv").empty());
  EXPECT_TRUE(parse_csv("# only\n\n", "m.csv").empty());
}

TEST(Csv, MalformedQuotesNameTheirLine) {
  EXPECT_EQ(error_of("a,b\nc,d\"e\n").rfind("m.csv:2: a quote inside an unquoted cell", 0), 0u)
      << error_of("a,b\nc,d\"e\n");
  EXPECT_EQ(error_of("a,b\n\"c\"d,e\n").rfind("m.csv:2: ", 0), 0u);
  EXPECT_EQ(error_of("a\n\"x\ny\"z\n").rfind("m.csv:3: ", 0), 0u) << "where the error is";
  EXPECT_EQ(error_of("a,b\n\n\"open,\nmore\n"),
            "m.csv:3: a quoted cell that starts on this line is never closed");
}

}  // namespace
}  // namespace kinema
