// The diff job: two images or two directories of images compared, the results printed and
// the reports written. Filled in by `kinema diff` (src/cli/diff_command.cpp) and run by the
// OpenImageIO module (src/oiio/diff_job.cpp), which the program reaches through
// oiio_module.h.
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
  bool directories = false;  // A and B are directories
};

// Compares as `o` says, prints the results and writes the reports; returns the exit
// status (0 pass, 1 fail). InputError for bad input.
int run_diff(const DiffJob& job);

}  // namespace kinema
