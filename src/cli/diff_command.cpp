// kinema diff: compare two images, or two directories of images pair by pair, with idiff's
// thresholds; exit 0 pass, 1 fail, 2 bad input. The options are parsed here; the comparing
// (src/oiio/diff_job.cpp) is in the OpenImageIO module, loaded now (oiio_module.h).
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "kinema/base/error.h"
#include "kinema/oiio/diff_job.h"
#include "kinema/oiio/oiio_module.h"
#include "render_options.h"
#include "usage.h"
#include "validators.h"

namespace kinema::cli {
namespace {

// The thresholds, idiff's: when a channel value fails or warns, and when an image does.
void add_threshold_options(CLI::App* cmd, const std::shared_ptr<DiffJob>& o) {
  // Channel values compare as 0..1, so a threshold outside that is a typing error (--fail 2
  // for 2 levels of 255 would pass everything).
  const CLI::Validator threshold = number_in(0.0, 1.0);
  cmd->add_option("--fail", o->thresholds.fail,
                  "A channel value fails when it differs by more than this (0..1)")
      ->check(threshold)
      ->capture_default_str();
  cmd->add_option("--failpercent", o->thresholds.fail_percent,
                  "FAIL when more than this percent of the pixels fail")
      ->check(number_in(0.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--hardfail", o->thresholds.hard_fail,
                  "FAIL when a failing value differs by more than this (0..1), even within "
                  "--failpercent (default: no limit)")
      ->check(threshold);
  cmd->add_option("--warn", o->thresholds.warn,
                  "A channel value warns when it differs by more than this (0..1); a warning "
                  "still passes")
      ->check(threshold)
      ->capture_default_str();
  cmd->add_option("--warnpercent", o->thresholds.warn_percent,
                  "WARN when more than this percent of the pixels warn")
      ->check(number_in(0.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--hardwarn", o->thresholds.hard_warn,
                  "WARN when a warning value differs by more than this (0..1), even within "
                  "--warnpercent (default: no limit)")
      ->check(threshold);
}

// The outputs and what a comparison of directories does besides comparing.
void add_report_options(CLI::App* cmd, const std::shared_ptr<DiffJob>& o) {
  cmd->add_option("-o,--output", o->output_path,
                  "Two images: write a difference image: B as a grey ghost, differences "
                  "amplified 4x, values over --fail in magenta");
  cmd->add_option("--junit", o->junit_path,
                  "Directories: write a JUnit XML report, one test case per pair (for Jenkins, "
                  "GitLab, GitHub)");
  cmd->add_option("--html", o->html_dir,
                  "Directories: write a static HTML report into this directory (index.html, "
                  "images/), failing pairs first");
  cmd->add_flag("--allow-new", o->allow_new,
                "Directories: files only in B (new) do not fail the comparison");
  cmd->add_flag("--update", o->update,
                "Directories: copy B's file over A's for each pair that failed and each new "
                "file, printing each; refused when CI is set, unless --force");
  cmd->add_flag("--force", o->force, "With --update: update even when CI is set");
  cmd->add_flag("-v,--verbose", o->verbose, "Directories: print passing pairs too");
  cmd->add_option("--threads", o->threads,
                  "Directories: pairs compared at once (default: the CPUs this process may use)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
}

}  // namespace

void add_diff_command(CLI::App& app) {
  auto o = std::make_shared<DiffJob>();
  CLI::App* cmd = app.add_subcommand(
      "diff",
      "Compare two images, or two directories of images by relative path, with idiff's "
      "thresholds. An RGB image against an RGBA one compares the colour channels. Exit status: "
      "0 pass (a warning too), 1 fail, 2 bad input. idiff differs: 0 pass, 1 warning, 2 fail, "
      "3 and more bad input (3: sizes differ, 4: a file cannot be read)");
  cmd->add_option("A", o->a_path, "Expected image, or directory of expected images")->required();
  cmd->add_option("B", o->b_path, "Actual image, or directory of actual images")->required();
  add_threshold_options(cmd, o);
  add_report_options(cmd, o);
  cmd->callback([o] {
    try {
      o->resolve();  // before anything is compared or written, and before OpenImageIO is loaded
    } catch (const InputError& e) {
      rethrow_naming_option(e);
    }
    exit_status = oiio_module().run_diff(*o).status;
  });
}

}  // namespace kinema::cli
