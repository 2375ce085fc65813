// Reading CSV (RFC 4180) into records that know their line, for files people write by hand
// (kinema batch's manifests). The parsing is libcsv's, in its strict mode.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace kinema {

struct CsvRecord {
  int line = 0;  // 1-based line of the file on which the record starts
  std::vector<std::string> cells;
};

// The records of `text`, in order. Cells are separated by commas; a cell in double quotes
// may hold commas, line breaks and quotes (doubled: "a ""b"""); spaces and tabs around an
// unquoted cell are dropped (quote a cell to keep them). Lines end in LF or CRLF. Between
// records, a line whose first character is '#' is a comment and a line of nothing but white
// space is left out. A UTF-8 byte order mark at the start is skipped. InputError "path:line: what
// is wrong" on a stray quote, text after a closing quote or a quote never closed.
std::vector<CsvRecord> parse_csv(std::string_view text, const std::string& path);

// Appends `text` (a name from a file) as one CSV cell that every reader takes as the same
// text, and no spreadsheet as a formula:
// - text that begins with '=', '+', '-', '@', a tab or a CR gets a leading apostrophe, as
//   OWASP's advice on CSV injection says (a joint named `=HYPERLINK(...)` becomes the text
//   `'=HYPERLINK(...)`); so only text cells may go through here, never numbers;
// - a cell holding a comma, a double quote, a CR or LF (RFC 4180), or a semicolon or tab
//   (the separators of other spreadsheets' locales) is put in double quotes, its quotes
//   doubled: `a,"b",c` becomes `"a,""b"",c"`.
void append_csv_text_cell(std::string& out, std::string_view text);

}  // namespace kinema
