// libFuzzer target: the CSV reader of kinema batch's manifests. Any input either parses into
// records on lines in order within the text (two on one line after a lone CR), which written back
// fully quoted parse to the same cells, or throws InputError; nothing else. Run through
// scripts/fuzz.sh.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "kinema/base/csv.h"
#include "kinema/base/error.h"

namespace {
std::string quoted(const std::string& cell) {
  std::string out = "\"";
  for (char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto records = kinema::parse_csv(text, "fuzz.csv");
    const int lines = int(std::count(text.begin(), text.end(), '\n')) + 1;
    int previous = 0;
    std::string written;
    for (const kinema::CsvRecord& record : records) {
      if (record.line < previous || record.line < 1 || record.line > lines || record.cells.empty())
        std::abort();
      previous = record.line;
      for (std::size_t c = 0; c < record.cells.size(); ++c)
        written += (c ? "," : "") + quoted(record.cells[c]);
      written += "\n";
    }
    const auto again = kinema::parse_csv(written, "written.csv");
    if (again.size() != records.size()) std::abort();
    for (std::size_t r = 0; r < records.size(); ++r)
      if (again[r].cells != records[r].cells) std::abort();
  } catch (const kinema::InputError&) {
  }
  return 0;
}
