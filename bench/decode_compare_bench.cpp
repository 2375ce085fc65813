// The measurement behind directory comparisons (compare.h, png.h's decode_png): CPU time
// per 640x480 frame of each step of comparing two PNGs, on kinema's own frames. Frames
// come from two directories holding the same names, e.g. one rendered at --png-level 1
// and one at --png-level 2 (the same pixels, different bytes: every pair must be decoded):
//
//   taskset -c 1 build/bench/decode_compare_bench /tmp/frames-a /tmp/frames-b
//
// Prints a Markdown table of the median CPU time (this thread only) per frame.
#include <OpenImageIO/imagebufalgo.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "kinema/base/file.h"
#include "kinema/image/png.h"
#include "kinema/oiio/compare.h"
#include "kinema/oiio/image_oiio.h"

namespace {

double thread_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double median_ms(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : 1000.0 * v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: decode_compare_bench DIR_A DIR_B\n");
    return 2;
  }
  const std::string a_dir = argv[1], b_dir = argv[2];
  const std::vector<std::string> names = kinema::list_images(a_dir);
  std::vector<std::string> a_bytes, b_bytes;
  for (const std::string& name : names) {
    a_bytes.push_back(kinema::read_file(a_dir + "/" + name));
    b_bytes.push_back(kinema::read_file(b_dir + "/" + name));
  }
  struct Step {
    const char* name;
    std::function<void(std::size_t)> run;
    std::vector<double> seconds;
  };
  kinema::CompareThresholds thresholds;
  thresholds.fail = 0.02;
  std::vector<Step> steps;
  steps.push_back({"read_file (both files)",
                   [&](std::size_t i) {
                     kinema::read_file(a_dir + "/" + names[i]);
                     kinema::read_file(b_dir + "/" + names[i]);
                   },
                   {}});
  steps.push_back({"OpenImageIO read as float (read_image, one file)",
                   [&](std::size_t i) { kinema::read_image(a_dir + "/" + names[i]); },
                   {}});
  steps.push_back({"OpenImageIO read as uint8 (one file)",
                   [&](std::size_t i) {
                     OIIO::ImageBuf image(a_dir + "/" + names[i]);
                     image.read(0, 0, true, OIIO::TypeDesc::UINT8);
                   },
                   {}});
  std::vector<std::uint8_t> pixels;
  steps.push_back({"libspng decode_png (one file)",
                   [&](std::size_t i) {
                     kinema::PngLayout layout;
                     kinema::png_layout(a_bytes[i], layout);
                     pixels.resize(layout.size_bytes);  // reused, as compare_directories does
                     kinema::decode_png(a_bytes[i], layout, pixels.data());
                   },
                   {}});
  std::vector<OIIO::ImageBuf> a8, b8, af, bf;
  for (std::size_t i = 0; i < names.size(); ++i) {
    a8.push_back(kinema::decode_image(a_dir + "/" + names[i], a_bytes[i]));
    b8.push_back(kinema::decode_image(b_dir + "/" + names[i], b_bytes[i]));
    if (i < 50) {
      af.push_back(kinema::read_image(a_dir + "/" + names[i]));
      bf.push_back(kinema::read_image(b_dir + "/" + names[i]));
    }
  }
  steps.push_back({"compare_images, uint8 (kinema's loop)",
                   [&](std::size_t i) { kinema::compare_images(a8[i], b8[i], thresholds, "", 1); },
                   {}});
  steps.push_back({"compare_images, float (ImageBufAlgo::compare, 1 thread)",
                   [&](std::size_t i) {
                     kinema::compare_images(af[i % af.size()], bf[i % bf.size()], thresholds, "",
                                            1);
                   },
                   {}});
  std::vector<OIIO::ImageBuf> a8oiio;  // uint8 read by OpenImageIO: compare on its own
  for (std::size_t i = 0; i < 50 && i < names.size(); ++i) {
    a8oiio.emplace_back(a_dir + "/" + names[i]);
    a8oiio.back().read(0, 0, true, OIIO::TypeDesc::UINT8);
  }
  steps.push_back({"ImageBufAlgo::compare, uint8, 1 thread",
                   [&](std::size_t i) {
                     OIIO::ImageBufAlgo::compare(a8oiio[i % a8oiio.size()], b8[i % a8oiio.size()],
                                                 0.02f, 0.02f, OIIO::ROI(), 1);
                   },
                   {}});
  steps.push_back({"highlighted_difference_image",
                   [&](std::size_t i) { kinema::highlighted_difference_image(a8[i], b8[i], 0.02); },
                   {}});
  for (std::size_t i = 0; i < names.size(); ++i) {
    for (Step& step : steps) {  // round-robin: the steps share the machine's noise
      const double start = thread_seconds();
      step.run(i);
      step.seconds.push_back(thread_seconds() - start);
    }
  }
  std::printf("| step | ms per frame (median CPU, %zu frames) |\n|---|---|\n", names.size());
  for (const Step& step : steps) std::printf("| %s | %.2f |\n", step.name, median_ms(step.seconds));
}
