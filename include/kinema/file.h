// Whole-file reading and writing, for the text formats (ASF, AMC, CSV).
#pragma once

#include <string>
#include <string_view>

namespace kinema {

// The file's bytes; InputError "path: cannot open file" when it cannot be read.
std::string read_file(const std::string& path);

// Writes `bytes` to a temporary file beside `path` and renames it into place, so that a
// killed run never leaves a truncated file under the final name. Creates the directory
// when missing. InputError on failure.
void write_file_atomic(const std::string& path, std::string_view bytes);

// The temporary name write_file_atomic and the image writer use: in the same directory
// (rename cannot cross file systems), unique per process.
std::string temporary_path_for(const std::string& path);

}  // namespace kinema
