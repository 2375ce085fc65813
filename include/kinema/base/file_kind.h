// What a file looks like from its first bytes, so that a reader given the wrong kind of file
// says what it was given ("this looks like a PNG image") instead of failing on its first line
// with a message about that line. Every reader and read_clip ask here, once per file.
#pragma once

#include <string>
#include <string_view>

namespace kinema {

enum class FileKind {
  unknown,  // text that is none of the kinds below (perhaps a damaged one of them)
  asf,      // first keyword an ASF section (:version, :bonedata, ...)
  amc,      // first keyword an AMC one (:FULLY-SPECIFIED, :DEGREES, ...) or a frame number
  bvh,      // HIERARCHY
  png,
  jpeg,
  gif,
  tiff,
  exr,
  hdr,  // Radiance RGBE
  bmp,
  tga,
  ppm,
  mp4,
  mkv,
  webm,
  gzip,
  zip,
  pdf,
  elf,
  binary,  // a NUL byte among the first 4096: not a text file of any kind
};

// From the signature bytes of the binary formats kinema might be handed by mistake (images it
// writes, compressed archives of the CMU database), else from the first keyword after any
// UTF-8 byte order mark, white space and `#` comment lines.
FileKind sniff_file_kind(std::string_view text);

// The kind a path's extension names, in any case (".png", ".JPG", ".tiff", ".mp4", ...), or
// unknown: the one place where a file name says which format to read or write.
FileKind file_kind_for_path(std::string_view path);

// "an ASF skeleton", "an AMC motion", "a BVH file", "a PNG image", ...; "" for unknown.
std::string_view file_kind_name(FileKind kind);

// InputError "path: this looks like <kind>, not <expected>" when `text` sniffs as a kind
// other than `expected` (and not unknown), with what to do instead where that is clear ("this
// looks like an AMC motion; the skeleton comes first"). For an ASF or AMC, text of no known kind
// that cannot begin a file of `expected` (an ASF or AMC keyword, an AMC frame number) gets "path:
// this is not an ASF skeleton (it starts with 'ro…')": a few characters of its first token, never
// the whole of it, since the file may be anything readable (a credentials file) and the
// message may reach a public log.
void check_file_kind(std::string_view text, const std::string& path, FileKind expected);

// InputError "path: this looks like <kind>, not text" when the first bytes of what should be
// a text file (ASF, AMC, BVH) already show one of the binary kinds (an image, an archive,
// a program, NUL bytes): the check read_file makes before it reads the rest, so that 2 GiB
// of /dev/zero on standard input fail after 64 KiB.
void check_text_start(std::string_view start, const std::string& path);

}  // namespace kinema
