// Reading and writing whole files, for every format kinema reads or writes. Both ends are
// where untrusted paths meet the system: inputs are regular files of bounded size, outputs
// are replaced atomically through temporary files that no one else can predict or pre-empt.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace kinema {

// Inputs larger than this are refused before they are read (a 2 GiB AMC is some 30 million
// frames; a larger file is a mistake or an attack, and would exhaust memory).
inline constexpr std::uint64_t default_max_input_bytes = std::uint64_t(2) << 30;

// The limit read_file applies; process-wide, set once by the command line (--max-input-size).
void set_max_input_bytes(std::uint64_t bytes);

// InputError unless `path` can name a file: not empty, and no NUL byte (the system calls
// take C strings, so "victim\0.png" would name "victim"; NUL is the one byte a Linux path
// cannot hold). read_file, write_file_atomic, AtomicFile and ensure_writable_directory
// check their paths with it.
void check_path(std::string_view path);

// How many bytes read_file hands to its `check_start` before it reads the rest.
inline constexpr std::size_t read_start_bytes = std::size_t(64) << 10;

// The file's bytes. `path` must be a regular file (a symlink to one is fine), or "-" for
// standard input (read up to the limit). A FIFO, device, socket or directory is refused
// without blocking on it. InputError "path: what is wrong" otherwise. `check_start`, when
// given, is called once with the first read_start_bytes (or all when fewer) before the rest is
// read, and throws to stop there: what is not the kind of file expected fails at once
// instead of after up to the limit of bytes (standard input has no size to check first).
std::string read_file(const std::string& path,
                      const std::function<void(std::string_view start)>& check_start = {});

// How a path read by read_file is named in messages: "<stdin>" for "-", else the path.
std::string display_path(const std::string& path);

// Replaces `path` with `bytes`, whole or not at all. The bytes go to a new temporary file
// in the same directory, created exclusively under an unpredictable name (never through a
// symlink), with mode 0666 & ~umask; every write, the fsync and the close are checked, and
// only then is it renamed into place. On any failure the temporary file is removed and
// InputError "path: cannot write: <reason>" is thrown (e.g. "No space left on device").
// Creates missing directories. A symlink at `path` is replaced by the file, never followed,
// so a planted link cannot redirect the write. "-", /dev/stdout and /dev/stderr write to
// that stream, and an existing FIFO or character device named directly is written to.
void write_file_atomic(const std::string& path, std::string_view bytes);
// The same for bytes made a piece at a time, so that output larger than memory should hold
// (the positions of a long motion) is never held whole: `next_piece` is called until it
// returns an empty piece, and each piece it returns stays valid until it is called again.
// A file still appears whole or not at all (an exception from `next_piece` removes the
// temporary file and is rethrown); a stream, FIFO or device gets each piece as it is made.
void write_file_atomic(const std::string& path,
                       const std::function<std::string_view()>& next_piece);

// A file written in pieces and put in place whole, as write_file_atomic puts bytes held in
// memory: for a video, whose muxer writes, seeks back and reads as it goes. The temporary
// file is made as write_file_atomic makes its own (same directory, unpredictable name,
// O_EXCL | O_NOFOLLOW, registered so that abandon_temporary_files removes it), but open
// for reading and writing. Only a regular file (or a symlink, replaced) may be in the way;
// missing directories are created. InputError "path: cannot write: <reason>" on failure.
class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);
  // Removes the temporary file unless commit() renamed it into place.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& path() const { return path_; }  // the final name
  const std::string& temporary_path() const { return temporary_; }
  // The temporary file's descriptor, for write(), lseek() and read(); the caller reports
  // their errors (cannot_write below gives the message).
  int descriptor() const { return fd_; }

  // fsync, close and rename into place (checked, as write_file_atomic does); on failure the
  // temporary file is removed and InputError thrown.
  void commit();

  // InputError "path: cannot write: <strerror(error_number)>".
  [[noreturn]] void cannot_write(int error_number) const;

 private:
  std::string path_;
  std::string temporary_;
  int fd_ = -1;
  bool committed_ = false;
};

// Creates `directory` when missing and checks that files can be made in it (permission bits
// do not tell the whole story: root, read-only mounts), so that a run fails before its
// first output rather than after hours of work. InputError otherwise.
void ensure_writable_directory(const std::string& directory);

// Whether `path` is a regular file (not a symlink: kinema would replace one) that looks like
// a whole file of the format its extension names, for --skip-existing: a PNG has its
// signature and ends in an IEND chunk, a JPEG starts with SOI and ends with EOI, a GIF has
// its signature and trailer; an MP4 or MOV has an ftyp box first, an MKV or WebM the EBML
// magic, a TIFF or EXR its signature; any other file is not empty. A file cut short by a
// full disk, a crash or a copy, a 0-byte file, or another format under the name is not. Only
// the first and last bytes are read. False when the file cannot be read.
bool looks_whole(const std::string& path);

// For a process about to die of a signal: removes every temporary file that an atomic write
// in progress has made, and makes every later atomic write fail instead of renaming. Safe to
// call from any thread while writes are running on others. Returns how many atomic writes
// this process completed (renamed into place), exactly: none can complete afterwards.
long long abandon_temporary_files() noexcept;

// The file name for one frame: `pattern` with its one printf-style integer field (%d,
// %5d, %05d) replaced by `frame_number`; "%%" is a literal percent sign. Throws InputError
// for any other % field or more than one.
std::string format_frame_path(std::string_view pattern, int frame_number);
// Whether `pattern` has a frame-number field (so that many frames get many names).
bool has_frame_field(std::string_view pattern);

}  // namespace kinema
