#include "kinema/base/file_kind.h"

#include <algorithm>
#include <cctype>

#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/line_reader.h"
#include "kinema/base/text.h"

namespace kinema {
namespace {

// Signatures from the formats' specifications (PNG §5.2, JFIF SOI marker, TIFF 6.0 §2,
// OpenEXR's magic number, RFC 1952 for gzip, APPNOTE 4.3.7 for zip). A handful of fixed
// prefixes: libmagic would load its multi-megabyte database on every run to tell the same
// six formats apart, and knows nothing of ASF, AMC or BVH.
struct Signature {
  std::string_view bytes;
  FileKind kind;
};
constexpr Signature signatures[] = {
    {"\x89PNG\r\n\x1a\n", FileKind::png},
    {"\xFF\xD8\xFF", FileKind::jpeg},
    {"GIF87a", FileKind::gif},
    {"GIF89a", FileKind::gif},
    {std::string_view("II*\0", 4), FileKind::tiff},
    {std::string_view("MM\0*", 4), FileKind::tiff},
    {"\x76\x2F\x31\x01", FileKind::exr},
    {"\x1F\x8B", FileKind::gzip},
    {"PK\x03\x04", FileKind::zip},
    {"%PDF-", FileKind::pdf},
    {"\x7F"
     "ELF",
     FileKind::elf},
};

constexpr std::string_view asf_keywords[] = {
    ":version", ":name", ":units", ":documentation", ":root", ":bonedata", ":hierarchy", ":skin"};
constexpr std::string_view amc_keywords[] = {":fully-specified", ":degrees", ":radians",
                                             ":force-all-joints-be-3dof"};

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f'; }

// The first token that is not white space or inside a `#` comment line.
std::string_view first_token(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    if (is_blank(text[i])) {
      ++i;
    } else if (text[i] == '#') {
      const std::size_t end = text.find('\n', i);
      i = end == std::string_view::npos ? text.size() : end + 1;
    } else {
      std::size_t j = i;
      while (j < text.size() && !is_blank(text[j]) && text[j] != '#') ++j;
      return text.substr(i, j - i);
    }
  }
  return {};
}

}  // namespace

FileKind sniff_file_kind(std::string_view text) {
  for (const Signature& s : signatures)
    if (text.substr(0, s.bytes.size()) == s.bytes) return s.kind;
  if (text.substr(0, 4096).find('\0') != std::string_view::npos) return FileKind::binary;
  text = without_byte_order_mark(text);
  const std::string_view token = first_token(text);
  if (equal_ignoring_case(token, "HIERARCHY")) return FileKind::bvh;
  for (std::string_view k : asf_keywords)
    if (equal_ignoring_case(token, k)) return FileKind::asf;
  for (std::string_view k : amc_keywords)
    if (equal_ignoring_case(token, k)) return FileKind::amc;
  // A frame number alone on the first line: an AMC without its header keywords.
  int number = 0;
  if (parse_number(token, number)) {
    const std::size_t at = std::size_t(token.data() - text.data());
    const std::size_t end = text.find('\n', at);
    const std::string_view rest =
        text.substr(at + token.size(), end == std::string_view::npos ? std::string_view::npos
                                                                     : end - at - token.size());
    if (rest.find_first_not_of(" \t\r") == std::string_view::npos) return FileKind::amc;
  }
  return FileKind::unknown;
}

FileKind file_kind_for_path(std::string_view path) {
  struct Extension {
    std::string_view name;
    FileKind kind;
  };
  static constexpr Extension extensions[] = {
      {"asf", FileKind::asf}, {"amc", FileKind::amc},   {"bvh", FileKind::bvh},
      {"png", FileKind::png}, {"jpg", FileKind::jpeg},  {"jpeg", FileKind::jpeg},
      {"gif", FileKind::gif}, {"tif", FileKind::tiff},  {"tiff", FileKind::tiff},
      {"exr", FileKind::exr}, {"hdr", FileKind::hdr},   {"bmp", FileKind::bmp},
      {"tga", FileKind::tga}, {"ppm", FileKind::ppm},   {"mp4", FileKind::mp4},
      {"mkv", FileKind::mkv}, {"webm", FileKind::webm}, {"gz", FileKind::gzip},
      {"zip", FileKind::zip}, {"pdf", FileKind::pdf}};
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.rfind('/');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash))
    return FileKind::unknown;
  const std::string_view extension = path.substr(dot + 1);
  for (const Extension& e : extensions)
    if (equal_ignoring_case(extension, e.name)) return e.kind;
  return FileKind::unknown;
}

std::string_view file_kind_name(FileKind kind) {
  switch (kind) {
    case FileKind::unknown:
      return "";
    case FileKind::asf:
      return "an ASF skeleton";
    case FileKind::amc:
      return "an AMC motion";
    case FileKind::bvh:
      return "a BVH file";
    case FileKind::png:
      return "a PNG image";
    case FileKind::jpeg:
      return "a JPEG image";
    case FileKind::gif:
      return "a GIF image";
    case FileKind::tiff:
      return "a TIFF image";
    case FileKind::exr:
      return "an OpenEXR image";
    case FileKind::hdr:
      return "a Radiance HDR image";
    case FileKind::bmp:
      return "a BMP image";
    case FileKind::tga:
      return "a TGA image";
    case FileKind::ppm:
      return "a PPM image";
    case FileKind::mp4:
      return "an MP4 video";
    case FileKind::mkv:
      return "a Matroska video";
    case FileKind::webm:
      return "a WebM video";
    case FileKind::gzip:
      return "a gzip-compressed file (uncompress it first)";
    case FileKind::zip:
      return "a zip archive (unpack it first)";
    case FileKind::pdf:
      return "a PDF document";
    case FileKind::elf:
      return "a program";
    case FileKind::binary:
      return "binary data, not text";
  }
  return "";
}

namespace {

// Whether the first token of text that sniffs as none of the kinds can begin a file of kind
// `expected` (perhaps a damaged one, which its reader describes best): an ASF section
// keyword, an AMC keyword or frame number.
bool may_begin(std::string_view token, FileKind expected) {
  // Nothing but blanks and comments: the reader says so. The BVH reader's message for a
  // file without HIERARCHY quotes none of it.
  if (token.empty() || expected == FileKind::bvh) return true;
  if (token[0] == ':') return expected == FileKind::asf || expected == FileKind::amc;
  const bool number =
      std::isdigit(static_cast<unsigned char>(token[0])) || (token[0] == '-' && token.size() > 1);
  return number && expected == FileKind::amc;
}

// The start of a token of a file that is not what was expected, for the message: half of
// it and at most 6 characters, never the whole token (a manifest may name any readable
// file, a credentials file among them, and messages go to CI logs).
std::string start_of(std::string_view token) {
  std::size_t characters = 0;
  for (const char c : token) characters += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return quote(token, std::min<std::size_t>(6, std::max<std::size_t>(1, characters / 2)));
}

}  // namespace

void check_file_kind(std::string_view text, const std::string& path, FileKind expected) {
  const FileKind kind = sniff_file_kind(text);
  if (kind == FileKind::unknown) {
    const std::string_view token = first_token(without_byte_order_mark(text));
    if (may_begin(token, expected)) return;
    fail_at(path, 0,
            "this is not " + std::string(file_kind_name(expected)) + " (it starts with " +
                start_of(token) + ")");
  }
  if (kind == expected) return;
  std::string message = "this looks like " + std::string(file_kind_name(kind));
  if (kind == FileKind::amc && expected == FileKind::asf) {
    message += "; the skeleton comes first";
  } else if (kind == FileKind::bvh) {
    message += "; a BVH file holds its skeleton and motion: give it alone";
  } else if (kind != FileKind::binary) {
    message += ", not " + std::string(file_kind_name(expected));
  }
  fail_at(path, 0, message);
}

void check_text_start(std::string_view start, const std::string& path) {
  const FileKind kind = sniff_file_kind(start);
  if (kind == FileKind::unknown || kind == FileKind::asf || kind == FileKind::amc ||
      kind == FileKind::bvh)
    return;
  // NUL bytes: in the words check_file_kind would use. What begins like an image or an
  // archive is refused here only when there is more of it than `start`; a smaller file
  // reaches check_file_kind, which names the kind it should have been.
  const std::string looks = "this looks like " + std::string(file_kind_name(kind));
  if (kind == FileKind::binary) fail_at(path, 0, looks);
  if (start.size() >= read_start_bytes) fail_at(path, 0, looks + ", not text");
}

}  // namespace kinema
