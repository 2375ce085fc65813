// DiffJob::resolve (kinema/oiio/diff_job.h): the program's side of the diff job, so that a
// mistake is told before the OpenImageIO module is loaded, in the same words for `kinema diff`
// and the Python module.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>

#include "kinema/base/error.h"
#include "kinema/oiio/diff_job.h"

namespace kinema {
namespace {

// Channel values compare as 0..1, so a threshold outside that is a typing error (fail 2 for
// 2 levels of 255 would pass everything).
void check_range(double value, double hi, const char* subject) {
  if (!(value >= 0 && value <= hi))
    throw InputError("expected a number from 0 to " + std::to_string(int(hi)), subject);
}

}  // namespace

void DiffJob::resolve() {
  const CompareThresholds& t = thresholds;
  check_range(t.fail, 1, "fail");
  check_range(t.fail_percent, 100, "failpercent");
  check_range(t.warn, 1, "warn");
  check_range(t.warn_percent, 100, "warnpercent");
  // No limit (infinity) unless given.
  if (!std::isinf(t.hard_fail) || t.hard_fail < 0) check_range(t.hard_fail, 1, "hardfail");
  if (!std::isinf(t.hard_warn) || t.hard_warn < 0) check_range(t.hard_warn, 1, "hardwarn");
  if (threads < 1 || threads > 256)
    throw InputError("expected a whole number from 1 to 256", "threads");

  std::error_code error;
  const bool a_dir = std::filesystem::is_directory(a_path, error);
  const bool b_dir = std::filesystem::is_directory(b_path, error);
  if (a_dir != b_dir)
    throw InputError((a_dir ? a_path : b_path) + ": is a directory, but " +
                     (a_dir ? b_path : a_path) + " is not (compare two images or two directories)");
  directories = a_dir;
  if (directories) {
    if (!output_path.empty())
      throw InputError(
          "writes one difference image, of two images: directories have the HTML "
          "report",
          "output");
    if (update && std::getenv("CI") && !force)
      throw InputError(
          "refusing to rewrite the expected images because CI is set (a CI job must not bless "
          "its own output), unless forced",
          "update");
    return;
  }
  for (const auto& [given, subject] : {std::pair{!junit_path.empty(), "junit"},
                                       {!html_dir.empty(), "html"},
                                       {update, "update"},
                                       {allow_new, "allow_new"}})
    if (given) throw InputError("is for comparing two directories", subject);
}

}  // namespace kinema
