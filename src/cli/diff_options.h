// The options of `kinema diff`, parsed by the program (diff.cpp) and run by the OpenImageIO
// module (diff_run.cpp; oiio_module.h).
#pragma once

#include <string>

#include "kinema/cpu.h"
#include "kinema/image.h"

namespace kinema::cli {

struct DiffOptions {
  std::string a_path, b_path, output_path;
  CompareThresholds thresholds;
  std::string junit_path, html_dir;
  bool allow_new = false, update = false, force = false, verbose = false;
  int threads = usable_cpu_count();
  bool directories = false;  // A and B are directories
};

// Compares as `o` says, prints the results and writes the reports; returns the exit
// status (0 pass, 1 fail). InputError for bad input.
int run_diff(const DiffOptions& o);

}  // namespace kinema::cli
