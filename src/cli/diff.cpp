// kinema diff: compare two images with idiff's thresholds; exit 0 pass, 1 fail, 2 bad input.
#include <cstdio>
#include <limits>
#include <memory>
#include <string>

#include "commands.h"
#include "validators.h"
#include "kinema/image.h"

namespace kinema::cli {

void add_diff_command(CLI::App& app) {
  struct Options {
    std::string a_path, b_path, output_path;
    CompareThresholds thresholds;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "diff", "Compare two images (as OpenImageIO's idiff): exit 0 pass, 1 fail, 2 bad input");
  cmd->add_option("A", o->a_path, "First image")->required();
  cmd->add_option("B", o->b_path, "Second image")->required();
  cmd->add_option("--fail", o->thresholds.fail,
                  "A channel value fails when it differs by more than this (0..1)")
      ->check(non_negative_number())
      ->capture_default_str();
  cmd->add_option("--failpercent", o->thresholds.fail_percent,
                  "FAIL when more than this percent of the pixels fail")
      ->check(number_in(0.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--hardfail", o->thresholds.hard_fail,
                  "FAIL when a failing value differs by more than this, even within --failpercent "
                  "(default: no limit)")
      ->check(non_negative_number());
  cmd->add_option("-o,--output", o->output_path,
                  "Write a difference image: B as a grey ghost, differences amplified 4x, "
                  "values over --fail in magenta");
  cmd->callback([o] {
    const OIIO::ImageBuf a = read_image(o->a_path);
    const OIIO::ImageBuf b = read_image(o->b_path);
    const CompareResult result =
        compare_images(a, b, o->thresholds, "'" + o->a_path + "' and '" + o->b_path + "'");
    std::printf("Comparing \"%s\" and \"%s\"\n%s", o->a_path.c_str(), o->b_path.c_str(),
                format_comparison(result, o->thresholds).c_str());
    std::fflush(stdout);
    if (!o->output_path.empty()) {
      check_writable_format(o->output_path);
      write_image_atomic(o->output_path, difference_image(a, b, o->thresholds.fail));
    }
    exit_status = result.passed ? 0 : 1;
  });
}

}  // namespace kinema::cli
