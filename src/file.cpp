#include "kinema/file.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "kinema/error.h"

namespace kinema {

std::string read_file(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) fail_at(path, 0, "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail_at(path, 0, "cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) fail_at(path, 0, "cannot read file");
  return std::move(buffer).str();
}

std::string temporary_path_for(const std::string& path) {
  return path + ".tmp" + std::to_string(::getpid());
}

std::optional<std::string> atomic_target(const std::string& path) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);  // follows symlinks
  if (!std::filesystem::exists(status)) return path;
  if (!std::filesystem::is_regular_file(status)) return std::nullopt;
  // A symlink stays a symlink: replace the file it points to.
  const auto resolved = std::filesystem::canonical(path, error);
  return error ? path : resolved.string();
}

void write_file_atomic(const std::string& path, std::string_view bytes) {
  const std::optional<std::string> target = atomic_target(path);
  if (!target) {
    // A device or a pipe (/dev/stdout, a FIFO): write straight to it, never replace it.
    std::FILE* out = std::fopen(path.c_str(), "wb");
    const bool ok = out && std::fwrite(bytes.data(), 1, bytes.size(), out) == bytes.size();
    if (!out || std::fclose(out) != 0 || !ok) fail_at(path, 0, "cannot write");
    return;
  }
  const std::filesystem::path directory = std::filesystem::path(*target).parent_path();
  std::error_code error;
  if (!directory.empty()) std::filesystem::create_directories(directory, error);
  if (error) fail_at(directory.string(), 0, "cannot create directory: " + error.message());
  const std::string temporary = temporary_path_for(*target);
  std::FILE* out = std::fopen(temporary.c_str(), "wb");
  if (!out) fail_at(path, 0, "cannot write file");
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), out) == bytes.size();
  const bool closed = std::fclose(out) == 0;
  if (!written || !closed || std::rename(temporary.c_str(), target->c_str()) != 0) {
    std::remove(temporary.c_str());
    fail_at(path, 0, "cannot write file");
  }
}

}  // namespace kinema
