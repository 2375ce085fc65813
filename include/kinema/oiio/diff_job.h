// The diff job: two images or two directories of images compared, the results printed and
// the reports written. Filled in by `kinema diff` (src/cli/diff_command.cpp) and the Python
// module, checked on the program's side (resolve(), src/image/diff_checks.cpp, before
// OpenImageIO is loaded) and run by the OpenImageIO module (src/oiio/diff_job.cpp), which the
// program reaches through oiio_module.h.
#pragma once

#include <string>

#include "kinema/base/cpu.h"
#include "kinema/image/image.h"

namespace kinema {

struct DiffJob {
  std::string a_path, b_path, output_path;
  CompareThresholds thresholds;
  std::string junit_path, html_dir;
  bool allow_new = false, update = false, force = false, verbose = false;
  int threads = usable_cpu_count();
  bool directories = false;  // A and B are directories: set by resolve()

  // Every check before anything is compared, written or loaded: A and B both images or both
  // directories (which sets `directories`), the thresholds in range, the outputs and flags
  // of each mode, an update refused when CI is set unless forced. InputError with the
  // subject of what is wrong, idiff's names ("fail", "failpercent", "hardfail", "warn",
  // "warnpercent", "hardwarn", "output", "junit", "html", "update", "allow_new", "threads"),
  // or none when the paths are.
  void resolve();
};

// What a diff found: the exit status `kinema diff` gives and the figures it prints, for a
// caller that reads them rather than the text (the Python module).
struct DiffOutcome {
  int status = 0;        // 0 pass (a warning too), 1 fail
  CompareResult images;  // two images: their comparison
  // Two directories: the pairs that passed (warned: of those), failed, were missing from B
  // or new in B.
  int passed = 0, warned = 0, failed = 0, missing = 0, added = 0;
};

// Compares as `o` says, prints the results and writes the reports. InputError for bad
// input.
DiffOutcome run_diff(const DiffJob& job);

}  // namespace kinema
