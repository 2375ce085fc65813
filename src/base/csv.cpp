#include "kinema/base/csv.h"

#include <csv.h>

#include <memory>
#include <new>

#include "kinema/base/error.h"
#include "kinema/base/line_reader.h"

namespace kinema {
namespace {

// What libcsv's callbacks fill in.
struct Records {
  std::vector<CsvRecord> done;
  std::vector<std::string> cells;  // of the record in progress
  int line = 0;                    // where the record in progress started
  bool open = false;               // a record has started and not ended
  int current_line = 0;            // the line being fed to libcsv
};

void on_cell(void* bytes, std::size_t size, void* data) {
  auto& records = *static_cast<Records*>(data);
  if (!records.open) {  // after a lone CR, which libcsv takes for a line end too
    records.open = true;
    records.line = records.current_line;
  }
  records.cells.emplace_back(static_cast<const char*>(bytes), size);
}

void on_record_end(int, void* data) {
  auto& records = *static_cast<Records*>(data);
  records.done.push_back({records.line, std::move(records.cells)});
  records.cells.clear();
  records.open = false;
}

bool blank(std::string_view line) {
  return line.find_first_not_of(" \t\r\n") == std::string_view::npos;
}

}  // namespace

void append_csv_text_cell(std::string& out, std::string_view text) {
  const bool formula =
      !text.empty() && std::string_view("=+-@\t\r").find(text[0]) != std::string_view::npos;
  const bool quoted = text.find_first_of(",\"\r\n;\t") != std::string_view::npos;
  if (quoted) out += '"';
  if (formula) out += '\'';
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  if (quoted) out += '"';
}

std::vector<CsvRecord> parse_csv(std::string_view text, const std::string& path) {
  csv_parser parser;
  if (csv_init(&parser, CSV_STRICT | CSV_STRICT_FINI) != 0) throw std::bad_alloc();
  const std::unique_ptr<csv_parser, void (*)(csv_parser*)> owner(&parser, csv_free);
  Records records;
  // Fed a line at a time, so that each record knows where it started and an error where it
  // is; libcsv keeps its state across the calls (a quoted cell may span lines, and keeps
  // its line breaks).
  for (LineReader lines(text); lines.next();) {
    const std::string_view physical = lines.line_with_break();
    const int line = lines.number();
    records.current_line = line;
    if (!records.open) {
      if (physical.starts_with('#') || blank(physical)) continue;
      records.open = true;
      records.line = line;
    }
    if (csv_parse(&parser, physical.data(), physical.size(), on_cell, on_record_end, &records) !=
        physical.size()) {
      if (csv_error(&parser) == CSV_EPARSE) {
        fail_at(path, line,
                "a quote inside an unquoted cell, or text after a closing quote (quote the whole "
                "cell and double the quotes in it: \"a \"\"b\"\"\")");
      }
      throw std::bad_alloc();
    }
  }
  if (csv_fini(&parser, on_cell, on_record_end, &records) != 0)
    fail_at(path, records.line, "a quoted cell that starts on this line is never closed");
  return std::move(records.done);
}

}  // namespace kinema
