// Whole-file reading and writing, for the text formats (ASF, AMC, CSV).
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace kinema {

// The file's bytes; InputError "path: cannot open file" when it cannot be read.
std::string read_file(const std::string& path);

// Writes `bytes` to a temporary file beside `path` and renames it into place, so that a
// killed run never leaves a truncated file under the final name. Creates the directory
// when missing; a symlink keeps pointing where it did; a device or pipe (-o /dev/stdout)
// is written to directly. InputError on failure.
void write_file_atomic(const std::string& path, std::string_view bytes);

// The file an atomic write renames onto: `path` itself, or what a symlink at `path` points
// to; nullopt when `path` is an existing device, pipe or other non-regular file.
std::optional<std::string> atomic_target(const std::string& path);

// The temporary name write_file_atomic and the image writer use: in the same directory
// (rename cannot cross file systems), unique per process.
std::string temporary_path_for(const std::string& path);

}  // namespace kinema
