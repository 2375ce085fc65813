// Comparing two directories of images pair by pair, as a regression test does: the
// expected images (goldens) against the ones made now. The library behind `kinema diff A B`
// on directories; reports for CI systems and people are in compare_report.h.
#pragma once

#include <OpenImageIO/imagebuf.h>

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/base/cpu.h"
#include "kinema/oiio/image_oiio.h"

namespace kinema {

// Whether `path`'s extension names an image format that directories are compared by:
// .png, .jpg, .jpeg, .tif, .tiff, .exr, .hdr, .bmp, .tga, .ppm, in any case.
bool is_image_path(std::string_view path);

// The image files under `directory`, recursively, as relative paths with '/' between
// names, sorted. Hidden files and directories (a name starting with '.', such as an atomic
// write's temporary file) are left out; symlinks to files count, to directories do not.
// InputError when `directory` is not a readable directory.
std::vector<std::string> list_images(const std::string& directory);

enum class PairStatus {
  passed,   // within the thresholds (possibly with a warning: comparison.warned)
  failed,   // over the thresholds, a different size, or unreadable (`problem` says which)
  missing,  // only in the expected directory
  added,    // only in the actual directory ("new")
};

struct PairResult {
  std::string relative_path;  // the same under both directories
  PairStatus status = PairStatus::passed;
  bool compared = false;         // `comparison` holds figures
  bool identical_bytes = false;  // the two files are byte for byte the same (one decoded)
  CompareResult comparison;
  std::string problem;   // for a failure without figures: the sizes, or why it is unreadable
  double seconds = 0.0;  // reading, decoding and comparing this pair
};

// The memory that the pairs being compared at once may hold: their decoded pixels, and
// with on_pair the reports' working copies (floats of both, two difference images). The
// largest pair (two 16384x16384 RGBA images of 16 bits, image.h) takes 4 GiB, so that two
// of those never run at once; pairs of ordinary frames (1.2 MB each at 640x480) never
// wait. A pair that needs more than the whole budget runs alone. The files' own bytes,
// read before, are bounded by the input limit (file.h).
inline constexpr std::uint64_t default_compare_memory_bytes = std::uint64_t(4) << 30;

struct DirectoryCompareOptions {
  CompareThresholds thresholds;
  int threads = usable_cpu_count();
  std::uint64_t max_memory_bytes = default_compare_memory_bytes;
  // Called once per pair, on a worker thread, as soon as it is decided, with the decoded
  // images (either may be null: missing, unreadable, or sizes that differ; for identical
  // bytes, `actual` only), while the pair's memory is still held from the budget above.
  // For reports that need the pixels; must be safe to call from several threads at once.
  std::function<void(std::size_t index, const PairResult&, const OIIO::ImageBuf* expected,
                     const OIIO::ImageBuf* actual)>
      on_pair;
};

struct DirectoryComparison {
  std::string expected_dir, actual_dir;
  CompareThresholds thresholds;
  std::vector<PairResult> pairs;  // every path of either directory, sorted
  int passed = 0, warned = 0, failed = 0, missing = 0, added = 0;  // warned: of the passed
  double seconds = 0.0;
  // No failed or missing pair, and no new file unless `allow_new`.
  bool ok(bool allow_new) const { return failed == 0 && missing == 0 && (allow_new || !added); }
};

// Pairs the images of two directories by relative path and compares each pair on
// options.threads threads, decoding as decode_image does (image_oiio.h: one convention
// for both modes of `kinema diff`). Both headers are read first: a size mismatch is found
// before anything is decoded. Files whose bytes are the same pass without a comparison
// (a renderer that gives the same bytes for the same scene makes that the common case),
// once one of them has decoded: the same bytes that are not an image fail. A size
// mismatch or an unreadable image is the failure of that pair, not an error; InputError
// only when a directory cannot be listed.
DirectoryComparison compare_directories(const std::string& expected_dir,
                                        const std::string& actual_dir,
                                        const DirectoryCompareOptions& options);

// One line for a pair: "FAIL path: 1234 pixels (0.40%) over 0.02, max error 0.5 at (x, y, R)",
// "MISSING path", "NEW path", "WARN ...", "PASS path". No newline.
std::string format_pair(const PairResult& pair, const CompareThresholds& thresholds);

// "N passed, N failed, N missing, N new".
std::string format_summary(const DirectoryComparison& comparison);

}  // namespace kinema
