#include "kinema/base/file.h"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <unordered_set>

#include "kinema/base/error.h"
#include "kinema/base/text.h"
#include "kinema/base/workers.h"

namespace kinema {
namespace fs = std::filesystem;
namespace {

std::atomic<std::uint64_t> input_limit{default_max_input_bytes};

std::string reason(int error_number) { return std::strerror(error_number); }

// Temporary files of atomic writes in progress. Creating one, renaming one into place and
// abandoning them all happen under the one lock, so a signal's clean-up either removes a
// file before its rename or finds it already renamed, whole.
struct TemporaryFiles {
  std::mutex mutex;
  std::unordered_set<std::string> paths;
  bool abandoned = false;
  long long completed = 0;  // renamed into place
};
TemporaryFiles& temporary_files() {
  static TemporaryFiles* files = new TemporaryFiles;  // never destroyed: used up to _exit
  return *files;
}

// 12 characters from [a-z0-9] of the kernel's randomness: 62 bits no one can guess.
std::string random_suffix() {
  static constexpr char alphabet[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  unsigned char bytes[12];
  std::size_t got = 0;
  while (got < sizeof bytes) {
    const ssize_t n = ::getrandom(bytes + got, sizeof bytes - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError("cannot read the kernel's random numbers: " + reason(errno));
    got += std::size_t(n);
  }
  std::string out;
  for (unsigned char b : bytes) out += alphabet[b % 36];
  return out;
}

// Writes all of `bytes` to `fd`; false with errno set on failure.
bool write_all(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return false;
    }
    bytes.remove_prefix(std::size_t(n));
  }
  return true;
}

// Closes `fd` once, even when an error path runs first.
struct FileDescriptor {
  int fd = -1;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
  // close() reports write-back errors (NFS): checked, and the descriptor is gone either way.
  bool close() {
    const int result = ::close(fd);
    fd = -1;
    return result == 0;
  }
};

// The standard stream a path names, or -1.
int standard_stream(const std::string& path) {
  if (path == "-" || path == "/dev/stdout") return STDOUT_FILENO;
  if (path == "/dev/stderr") return STDERR_FILENO;
  return -1;
}

// The longest file name the directory of `target` takes (255 on ext4, XFS, Btrfs, tmpfs;
// 143 on eCryptfs), or 255 when the directory does not say.
std::size_t longest_name(const fs::path& target) {
  const fs::path directory = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const long most = ::pathconf(directory.c_str(), _PC_NAME_MAX);
  return most > 0 ? std::size_t(most) : 255;
}

// A temporary file's name: hidden, named after its target so that one left by a SIGKILL
// tells what it was, with an unpredictable suffix: ".NAME.kinema-" and 12 characters, 21
// bytes more than NAME. A NAME too long for that is cut (at a whole UTF-8 character) so that
// the temporary name fits whenever NAME itself does: the suffix alone makes it unique, and
// the rename gives the whole name.
std::string temporary_name(const fs::path& target) {
  const std::string suffix = ".kinema-" + random_suffix();
  std::string name = target.filename().string();
  const std::size_t most = longest_name(target);
  const std::size_t room = most > suffix.size() + 1 ? most - suffix.size() - 1 : 0;
  if (name.size() > room) {
    std::size_t cut = room;
    while (cut > 0 && (static_cast<unsigned char>(name[cut]) & 0xC0) == 0x80) --cut;
    name.resize(cut);
  }
  // (Appended, not `"." + ...`: GCC 12 warns falsely of -Wrestrict on that form here.)
  std::string hidden = ".";
  hidden += name;
  hidden += suffix;
  return hidden;
}

// A worker process (workers.h) lists each temporary file it may create in the journal its
// parent named, before creating it: a worker killed outright (SIGKILL) cannot remove its
// own, and its parent removes what the journal lists.
void journal_temporary(const std::string& path) {
  static const int journal = [] {
    const char* name = std::getenv(temporary_journal_variable);
    return name && *name ? ::open(name, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0600) : -1;
  }();
  if (journal >= 0) write_all(journal, path + "\n");  // one write: O_APPEND keeps it whole
}

// Creates a temporary file named after `target` in its directory and registers it; returns
// its path, or "" with errno set. Fails with EINTR once the process has abandoned its writes.
std::string create_temporary(const fs::path& target, FileDescriptor& file, int access = O_WRONLY) {
  TemporaryFiles& files = temporary_files();
  std::lock_guard lock(files.mutex);
  if (files.abandoned) {
    errno = EINTR;
    return "";
  }
  for (int attempt = 0; attempt < 100; ++attempt) {
    const fs::path name = target.parent_path() / temporary_name(target);
    journal_temporary(name.string());
    // O_EXCL makes open fail on any existing name, a symlink included (O_NOFOLLOW says so
    // twice); mode 0666 is reduced by the umask, as for any newly created file.
    file.fd = ::open(name.c_str(), access | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (file.fd >= 0) {
      files.paths.insert(name.string());
      return name.string();
    }
    if (errno != EEXIST) return "";
  }
  return "";  // errno is EEXIST
}

void remove_temporary(const std::string& temporary) {
  TemporaryFiles& files = temporary_files();
  std::lock_guard lock(files.mutex);
  if (files.paths.erase(temporary)) ::unlink(temporary.c_str());
}

// Renames the temporary file onto `target`, unless the process has abandoned its writes.
void rename_into_place(const std::string& temporary, const fs::path& target) {
  TemporaryFiles& files = temporary_files();
  std::lock_guard lock(files.mutex);
  if (!files.paths.erase(temporary))
    throw InputError(target.string() + ": cannot write: interrupted");
  if (::rename(temporary.c_str(), target.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    throw InputError(target.string() + ": cannot write: " + reason(error));
  }
  ++files.completed;
}

void create_parent_directories(const fs::path& target) {
  if (target.parent_path().empty()) return;
  std::error_code error;
  fs::create_directories(target.parent_path(), error);
  if (error)
    fail_at(target.parent_path().string(), 0, "cannot create directory: " + error.message());
}

void write_to_existing(const std::string& path, int fd, std::string_view bytes) {
  if (!write_all(fd, bytes)) throw InputError(path + ": cannot write: " + reason(errno));
}

}  // namespace

void check_path(std::string_view path) {
  if (path.empty()) throw InputError("a file name is empty (give the path of a file)");
  if (path.find('\0') != std::string_view::npos)
    // Escaped here: what() is a C string, which the NUL would cut.
    fail_at(escape_for_terminal(path), 0, "a file name cannot hold a NUL byte");
}

void set_max_input_bytes(std::uint64_t bytes) { input_limit = bytes; }

std::string display_path(const std::string& path) { return path == "-" ? "<stdin>" : path; }

std::string read_file(const std::string& path,
                      const std::function<void(std::string_view start)>& check_start) {
  const std::uint64_t limit = input_limit;
  const auto too_large = [&] {
    fail_at(path, 0, "larger than the input limit of " + std::to_string(limit) + " bytes");
  };
  check_path(path);
  FileDescriptor file;
  if (path == "-") {
    file.fd = ::dup(STDIN_FILENO);
    if (file.fd < 0) fail_at(path, 0, "cannot read standard input: " + reason(errno));
  } else {
    // O_NONBLOCK: opening a FIFO for reading must not wait for a writer; the type is
    // checked before anything is read.
    file.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (file.fd < 0) fail_at(path, 0, "cannot open file: " + reason(errno));
    struct stat status {};
    if (::fstat(file.fd, &status) != 0) fail_at(path, 0, "cannot read file: " + reason(errno));
    if (S_ISDIR(status.st_mode)) fail_at(path, 0, "is a directory, not a file");
    if (S_ISFIFO(status.st_mode)) fail_at(path, 0, "is a FIFO, not a regular file");
    if (S_ISCHR(status.st_mode) || S_ISBLK(status.st_mode))
      fail_at(path, 0, "is a device, not a regular file");
    if (!S_ISREG(status.st_mode)) fail_at(path, 0, "is not a regular file");
    if (std::uint64_t(status.st_size) > limit) too_large();
  }
  std::string bytes;
  char buffer[1 << 16];
  bool checked = !check_start;
  while (true) {
    const ssize_t n = ::read(file.fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail_at(path, 0, "cannot read file: " + reason(errno));
    if (n == 0) break;
    // The size was checked, but a file can grow while it is read, and stdin has none.
    if (bytes.size() + std::size_t(n) > limit) too_large();
    bytes.append(buffer, std::size_t(n));
    if (!checked && bytes.size() >= read_start_bytes) {
      checked = true;
      check_start(bytes);
    }
  }
  if (!checked) check_start(bytes);
  return bytes;
}

void write_file_atomic(const std::string& path, std::string_view bytes) {
  bool given = false;
  write_file_atomic(path, [&]() -> std::string_view {
    if (given) return {};
    given = true;
    return bytes;
  });
}

void write_file_atomic(const std::string& path,
                       const std::function<std::string_view()>& next_piece) {
  const auto write_pieces_to = [&](int fd) {
    for (std::string_view piece = next_piece(); !piece.empty(); piece = next_piece())
      write_to_existing(path, fd, piece);
  };
  check_path(path);
  if (const int stream = standard_stream(path); stream >= 0) {
    write_pieces_to(stream);
    return;
  }
  struct stat status {};
  if (::lstat(path.c_str(), &status) == 0) {
    if (S_ISDIR(status.st_mode)) fail_at(path, 0, "is a directory, not a file");
    if (S_ISFIFO(status.st_mode) || S_ISCHR(status.st_mode)) {
      FileDescriptor file;
      file.fd = ::open(path.c_str(), O_WRONLY | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY);
      if (file.fd < 0) fail_at(path, 0, "cannot write: " + reason(errno));
      write_pieces_to(file.fd);
      if (!file.close()) fail_at(path, 0, "cannot write: " + reason(errno));
      return;
    }
    if (!S_ISREG(status.st_mode) && !S_ISLNK(status.st_mode))
      fail_at(path, 0, "is not a regular file");
  }
  const fs::path target(path);
  create_parent_directories(target);
  FileDescriptor file;
  const std::string temporary = create_temporary(target, file);
  if (temporary.empty()) fail_at(path, 0, "cannot write: " + reason(errno));
  // fsync before the rename: with delayed allocation a full disk may only show there, and
  // a crash must not leave a renamed but empty file.
  int error = 0;
  try {
    for (std::string_view piece = next_piece(); !piece.empty(); piece = next_piece()) {
      if (!write_all(file.fd, piece)) {
        error = errno;
        break;
      }
    }
  } catch (...) {
    remove_temporary(temporary);
    throw;
  }
  if (error == 0 && ::fsync(file.fd) != 0) error = errno;
  if (!file.close() && error == 0) error = errno;
  if (error) {
    remove_temporary(temporary);
    fail_at(path, 0, "cannot write: " + reason(error));
  }
  rename_into_place(temporary, target);
}

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  check_path(path);
  struct stat status {};
  if (::lstat(path.c_str(), &status) == 0) {
    if (S_ISDIR(status.st_mode)) fail_at(path, 0, "is a directory, not a file");
    if (!S_ISREG(status.st_mode) && !S_ISLNK(status.st_mode))
      fail_at(path, 0, "is not a regular file");
  }
  const fs::path target(path);
  create_parent_directories(target);
  FileDescriptor file;
  temporary_ = create_temporary(target, file, O_RDWR);
  if (temporary_.empty()) cannot_write(errno);
  fd_ = file.fd;
  file.fd = -1;
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  if (fd_ >= 0) ::close(fd_);
  remove_temporary(temporary_);
}

void AtomicFile::commit() {
  int error = 0;
  if (::fsync(fd_) != 0) error = errno;
  if (::close(fd_) != 0 && error == 0) error = errno;
  fd_ = -1;
  if (error) cannot_write(error);  // the destructor removes the temporary file
  committed_ = true;
  rename_into_place(temporary_, fs::path(path_));
}

void AtomicFile::cannot_write(int error_number) const {
  fail_at(path_, 0, "cannot write: " + reason(error_number));
}

void ensure_writable_directory(const std::string& directory) {
  if (!directory.empty()) check_path(directory);
  const fs::path dir = directory.empty() ? fs::path(".") : fs::path(directory);
  std::error_code error;
  fs::create_directories(dir, error);
  if (error || !fs::is_directory(dir)) {
    fail_at(dir.string(), 0,
            "cannot create output directory" + (error ? ": " + error.message() : std::string()));
  }
  // The probe is made the way every output is, so that nothing in the directory is followed.
  FileDescriptor file;
  const std::string probe = create_temporary(dir / "probe", file);
  if (probe.empty()) fail_at(dir.string(), 0, "output directory is not writable: " + reason(errno));
  file.close();
  remove_temporary(probe);
}

bool looks_whole(const std::string& path) {
  struct stat status {};
  if (path.find('\0') != std::string::npos || ::lstat(path.c_str(), &status) != 0 ||
      !S_ISREG(status.st_mode) || status.st_size <= 0)
    return false;
  FileDescriptor file;
  file.fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (file.fd < 0) return false;
  const std::size_t size = std::size_t(status.st_size);
  const auto bytes_at = [&](std::size_t offset, std::size_t count) {
    std::string out(std::min(count, size - std::min(offset, size)), '\0');
    std::size_t got = 0;
    while (got < out.size()) {
      const ssize_t n = ::pread(file.fd, out.data() + got, out.size() - got, off_t(offset + got));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return std::string();
      got += std::size_t(n);
    }
    return out;
  };
  const std::string head = bytes_at(0, 16);
  const std::string tail = bytes_at(size - std::min<std::size_t>(size, 12), 12);
  const std::string extension = lowercase(fs::path(path).extension().string());
  const auto starts = [&](std::string_view signature, std::size_t at = 0) {
    return head.size() >= at + signature.size() &&
           head.compare(at, signature.size(), signature) == 0;
  };
  const auto ends = [&](std::string_view trailer) { return tail.ends_with(trailer); };
  // PNG §5.6: the last chunk is IEND, of length 0, whose CRC is AE 42 60 82.
  if (extension == ".png")
    return starts("\x89PNG\r\n\x1a\n") && size >= 8 + 12 &&
           ends(std::string_view("\0\0\0\0IEND\xAE\x42\x60\x82", 12));
  if (extension == ".jpg" || extension == ".jpeg")
    return starts("\xFF\xD8\xFF") && ends("\xFF\xD9");
  if (extension == ".gif") return (starts("GIF87a") || starts("GIF89a")) && ends("\x3B");
  if (extension == ".mp4" || extension == ".mov") return starts("ftyp", 4);
  if (extension == ".mkv" || extension == ".webm") return starts("\x1A\x45\xDF\xA3");
  if (extension == ".tif" || extension == ".tiff")
    return starts(std::string_view("II*\0", 4)) || starts(std::string_view("MM\0*", 4));
  if (extension == ".exr") return starts("\x76\x2F\x31\x01");
  return true;  // not empty
}

long long abandon_temporary_files() noexcept {
  TemporaryFiles& files = temporary_files();
  std::lock_guard lock(files.mutex);
  files.abandoned = true;
  for (const std::string& path : files.paths) ::unlink(path.c_str());
  files.paths.clear();
  return files.completed;
}

}  // namespace kinema
