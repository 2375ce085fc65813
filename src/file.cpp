#include "kinema/file.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "kinema/error.h"

namespace kinema {

std::string read_file(const std::string& path) {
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

void write_file_atomic(const std::string& path, std::string_view bytes) {
  const std::filesystem::path directory = std::filesystem::path(path).parent_path();
  std::error_code error;
  if (!directory.empty()) std::filesystem::create_directories(directory, error);
  if (error) fail_at(directory.string(), 0, "cannot create directory: " + error.message());
  const std::string temporary = temporary_path_for(path);
  std::FILE* out = std::fopen(temporary.c_str(), "wb");
  if (!out) fail_at(path, 0, "cannot write file");
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), out) == bytes.size();
  const bool closed = std::fclose(out) == 0;
  if (!written || !closed || std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    fail_at(path, 0, "cannot write file");
  }
}

}  // namespace kinema
