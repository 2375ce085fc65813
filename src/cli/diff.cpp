// kinema diff: compare two images, or two directories of images pair by pair, with idiff's
// thresholds; exit 0 pass, 1 fail, 2 bad input.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "kinema/compare.h"
#include "kinema/compare_report.h"
#include "kinema/error.h"
#include "kinema/file.h"
#include "kinema/image.h"
#include "kinema/text.h"
#include "usage.h"
#include "validators.h"

namespace kinema::cli {
namespace {
namespace fs = std::filesystem;

struct Options {
  std::string a_path, b_path, output_path;
  CompareThresholds thresholds;
  std::string junit_path, html_dir;
  bool allow_new = false, update = false, force = false, verbose = false;
  int threads = usable_cpu_count();
};

void diff_files(const Options& o) {
  const OIIO::ImageBuf a = read_image(o.a_path);
  const OIIO::ImageBuf b = read_image(o.b_path);
  const CompareResult result =
      compare_images(a, b, o.thresholds, "'" + o.a_path + "' and '" + o.b_path + "'");
  std::printf("Comparing \"%s\" and \"%s\"\n%s", o.a_path.c_str(), o.b_path.c_str(),
              format_comparison(result, o.thresholds).c_str());
  std::fflush(stdout);
  if (!o.output_path.empty()) {
    check_writable_format(o.output_path);
    write_image_atomic(o.output_path, difference_image(a, b, o.thresholds.fail));
  }
  exit_status = result.passed ? 0 : 1;
}

// Copies B's file over A's for each failed pair and new file; returns how many it copied.
int update_expected(const DirectoryComparison& c) {
  int copied = 0;
  for (const PairResult& pair : c.pairs) {
    if (pair.status != PairStatus::failed && pair.status != PairStatus::added) continue;
    const std::string from = (fs::path(c.actual_dir) / pair.relative_path).string();
    const std::string to = (fs::path(c.expected_dir) / pair.relative_path).string();
    write_file_atomic(to, read_file(from));
    std::printf("updated %s (%s)\n", escape_for_terminal(to).c_str(),
                pair.status == PairStatus::added ? "new" : "differed");
    ++copied;
  }
  return copied;
}

void diff_directories(const Options& o) {
  // Refused before anything is compared or written.
  if (o.update && std::getenv("CI") && !o.force) {
    throw InputError(
        "--update: refusing to rewrite the expected images because CI is set (a CI job must "
        "not bless its own output); add --force to do it anyway");
  }
  if (!o.junit_path.empty()) ensure_writable_directory(fs::path(o.junit_path).parent_path());
  std::optional<HtmlReport> html;
  if (!o.html_dir.empty()) html.emplace(o.html_dir, o.thresholds);

  DirectoryCompareOptions options;
  options.thresholds = o.thresholds;
  options.threads = o.threads;
  if (html) {
    options.on_pair = [&](std::size_t index, const PairResult& pair, const OIIO::ImageBuf* a,
                          const OIIO::ImageBuf* b) {
      html->add_pair(index, pair, o.a_path, o.b_path, a, b);
    };
  }
  const DirectoryComparison c = compare_directories(o.a_path, o.b_path, options);

  std::printf("Comparing directories \"%s\" and \"%s\"\n", escape_for_terminal(o.a_path).c_str(),
              escape_for_terminal(o.b_path).c_str());
  for (const PairResult& pair : c.pairs) {
    const bool quiet_pass =
        pair.status == PairStatus::passed && !(pair.compared && pair.comparison.warned);
    if (o.verbose || !quiet_pass)
      std::printf("%s\n", escape_for_terminal(format_pair(pair, o.thresholds)).c_str());
  }
  if (c.warned) std::printf("%d of the passed pairs warned\n", c.warned);
  std::printf("%s\n", format_summary(c).c_str());
  std::fflush(stdout);

  if (!o.junit_path.empty()) {
    write_file_atomic(o.junit_path, junit_report(c, o.allow_new));
    std::printf("JUnit report: %s\n", escape_for_terminal(o.junit_path).c_str());
  }
  if (html) {
    std::printf("HTML report: %s\n",
                escape_for_terminal(html->write_index(c, o.allow_new)).c_str());
  }
  if (o.update) {
    const int copied = update_expected(c);
    std::printf("updated %d file%s in %s\n", copied, copied == 1 ? "" : "s",
                escape_for_terminal(o.a_path).c_str());
    // What a comparison would find now: the failures and new files are gone.
    exit_status = c.missing ? 1 : 0;
  } else {
    exit_status = c.ok(o.allow_new) ? 0 : 1;
  }
  std::fflush(stdout);
}

}  // namespace

void add_diff_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "diff",
      "Compare two images, or two directories of images by relative path, with idiff's "
      "thresholds. An RGB image against an RGBA one compares the colour channels. Exit status: "
      "0 pass (a warning too), 1 fail, 2 bad input. idiff differs: 0 pass, 1 warning, 2 fail, "
      "3 and more bad input (3: sizes differ, 4: a file cannot be read)");
  // Channel values compare as 0..1, so a threshold outside that is a typing error (--fail 2
  // for 2 levels of 255 would pass everything).
  const CLI::Validator threshold = number_in(0.0, 1.0);
  cmd->add_option("A", o->a_path, "Expected image, or directory of expected images")->required();
  cmd->add_option("B", o->b_path, "Actual image, or directory of actual images")->required();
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
  cmd->callback([o] {
    std::error_code error;
    const bool a_dir = fs::is_directory(o->a_path, error);
    const bool b_dir = fs::is_directory(o->b_path, error);
    if (a_dir != b_dir) {
      throw InputError((a_dir ? o->a_path : o->b_path) + ": is a directory, but " +
                       (a_dir ? o->b_path : o->a_path) +
                       " is not (compare two images or two directories)");
    }
    if (a_dir) {
      if (!o->output_path.empty())
        throw UsageError("-o/--output writes one difference image: use --html for directories");
      diff_directories(*o);
      return;
    }
    for (const auto& [given, flag] : {std::pair{!o->junit_path.empty(), "--junit"},
                                      {!o->html_dir.empty(), "--html"},
                                      {o->update, "--update"},
                                      {o->allow_new, "--allow-new"}}) {
      if (given) throw UsageError(std::string(flag) + " is for comparing two directories");
    }
    diff_files(*o);
  });
}

}  // namespace kinema::cli
