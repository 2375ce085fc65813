// The OpenGL backends (kinema/render/gl_backend.h): their names, what auto picks, one
// backend per process, `--gl` and `kinema info --gl`; that EGL and OSMesa draw the golden
// scenes to the same bytes; and that llvmpipe at SSE width on one thread stays within the
// golden thresholds. LlvmpipeVariance (disabled; docs/regression-testing.md) measures the
// whole matrix of vector widths and thread counts.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "kinema/oiio/image_oiio.h"
#include "kinema/render/renderer.h"
#include "support/render_support.h"
#include "support/test_support.h"

namespace kinema::render {
namespace {
namespace fs = std::filesystem;

using test::renderer;

bool built(GlBackend backend) { return gl_backend_built(backend); }

// Sets an environment variable for the kinema processes a test starts, and puts it back.
class ScopedEnvironment {
 public:
  ScopedEnvironment(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnvironment() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnvironment(const ScopedEnvironment&) = delete;
  ScopedEnvironment& operator=(const ScopedEnvironment&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST(GlBackend, NamesRoundTripAndOthersAreRejected) {
  for (GlBackend b :
       {GlBackend::automatic, GlBackend::egl, GlBackend::egl_gpu, GlBackend::osmesa}) {
    EXPECT_EQ(parse_gl_backend(gl_backend_name(b)), b);
  }
  for (const char* bad : {"", "EGL", "gl", "osmesa ", "egl_gpu"}) {
    EXPECT_FALSE(parse_gl_backend(bad)) << bad;
  }
}

TEST(GlBackend, AutoTriesEglBeforeOsmesa) {
  const std::vector<GlBackend> order = built_gl_backends();
  ASSERT_FALSE(order.empty());
  if (built(GlBackend::egl) && built(GlBackend::osmesa)) {
    EXPECT_EQ(order, (std::vector<GlBackend>{GlBackend::egl, GlBackend::osmesa}));
  }
  EXPECT_TRUE(built(GlBackend::automatic));
  EXPECT_EQ(built(GlBackend::egl_gpu), built(GlBackend::egl));
}

TEST(GlBackend, InfoNamesTheRendererAndTheMesaVersion) {
  const GlInfo& gl = renderer().gl_info();
  EXPECT_NE(gl.backend, GlBackend::automatic);
  EXPECT_NE(gl.renderer.find("llvmpipe"), std::string::npos) << gl.renderer;
  EXPECT_NE(gl.version.find("Mesa " + gl.mesa_version), std::string::npos) << gl.version;
  ASSERT_FALSE(gl.mesa_version.empty());
  EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(gl.mesa_version[0]))) << gl.mesa_version;
  const std::string summary = gl.summary();
  EXPECT_EQ(summary.rfind(std::string(gl_backend_name(gl.backend)) + " (" + gl.platform + "), ", 0),
            0u)
      << summary;
  EXPECT_NE(summary.find(gl.renderer), std::string::npos) << summary;
  EXPECT_NE(summary.find("Mesa " + gl.mesa_version), std::string::npos) << summary;
}

// gl.h's function pointers are the process's: a renderer of another dispatch would draw
// nothing, and is refused; auto joins the backend in use.
TEST(GlBackend, OneBackendPerProcess) {
  const GlBackend in_use = renderer().gl_info().backend;
  Renderer second(GlBackend::automatic);
  EXPECT_EQ(second.gl_info().backend, in_use);
  Scene small;
  small.width = 32;
  small.height = 24;
  EXPECT_EQ(second.render(small).rgba, renderer().render(small).rgba);
  const GlBackend other = in_use == GlBackend::osmesa ? GlBackend::egl : GlBackend::osmesa;
  if (!built(other)) GTEST_SKIP() << gl_backend_name(other) << " is not built";
  try {
    Renderer third(other);
    ADD_FAILURE() << "made a " << gl_backend_name(other) << " renderer beside "
                  << gl_backend_name(in_use);
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("one OpenGL backend per process"), std::string::npos)
        << e.what();
  }
}

TEST(GlBackend, GpuIsNeverAutoAndSaysWhyItFails) {
  if (!built(GlBackend::egl)) GTEST_SKIP() << "egl is not built";
  // On a machine with no GPU (this one, CI) egl-gpu finds only Mesa's software device.
  const test::RunResult r = test::run_kinema("info --gl=egl-gpu");
  if (r.status == 0) {
    EXPECT_NE(r.out.find("gl       egl-gpu (EGL_EXT_platform_device, device "), std::string::npos)
        << r.out;
    EXPECT_EQ(r.out.find("llvmpipe"), std::string::npos) << r.out;
  } else {
    EXPECT_NE(r.err.find("no hardware EGL device"), std::string::npos) << r.err;
  }
  EXPECT_EQ(test::run_kinema("info --gl").out.find("egl-gpu"), std::string::npos);
}

// --- the command line ----------------------------------------------------------------------

TEST(GlBackendCli, InfoGlPrintsWhatAutoPicks) {
  const test::RunResult r = test::run_kinema("info --gl");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string first(gl_backend_name(built_gl_backends().front()));
  const std::string platform = first == "egl" ? "EGL_MESA_platform_surfaceless" : "OSMesa";
  EXPECT_EQ(r.out.rfind("gl       " + first + " (" + platform + ")\nrenderer llvmpipe", 0), 0u)
      << r.out;
  EXPECT_NE(r.out.find("\nversion  "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nmesa     " + renderer().gl_info().mesa_version + "\n"), std::string::npos)
      << r.out;
  // With a skeleton as well, both; a skeleton after --gl is not taken for a backend.
  const test::RunResult both = test::run_kinema("info --gl '" + test::sample_asf + "'");
  EXPECT_EQ(both.status, 0) << both.err;
  EXPECT_NE(both.out.find("\nskeleton "), std::string::npos) << both.out;
}

TEST(GlBackendCli, EveryBuiltBackendRendersAndOthersAreUsageErrors) {
  for (GlBackend b : {GlBackend::egl, GlBackend::osmesa}) {
    const std::string name(gl_backend_name(b));
    const test::RunResult r = test::run_kinema("info --gl=" + name);
    if (built(b)) {
      EXPECT_EQ(r.status, 0) << name << ": " << r.err;
      EXPECT_EQ(r.out.rfind("gl       " + name + " (", 0), 0u) << r.out;
    } else {
      EXPECT_EQ(r.status, 2) << name;
      EXPECT_NE(r.err.find("this kinema was built without " + name), std::string::npos) << r.err;
    }
  }
  const test::RunResult bad = test::run_kinema("render '" + test::sample_asf + "' '" +
                                               test::sample_amc + "' --gl vulkan -o x.png");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("'vulkan' is not a backend"), std::string::npos) << bad.err;
  EXPECT_EQ(test::run_kinema("info").status, 2);  // neither a skeleton nor --gl
}

// --- the golden scenes from the command line -------------------------------------------------

// golden_test.cpp's scenes as `kinema` arguments ({out}: the output file). The strips'
// titles are the command line's, not "golden", so they are compared between backends and
// settings, never with golden/.
struct CliScene {
  std::string name;  // golden/<name>.png
  std::string arguments;
  bool cmu = false;
};

std::vector<CliScene> golden_scenes() {
  const std::string sample = "'" + test::sample_asf + "' '" + test::sample_amc + "'";
  const std::string render = "render " + sample + " -q -o {out} ";
  const std::string strip =
      "strip " + sample + " --columns 5 --cell 240x180 -o {out} --map 130:190";
  std::vector<CliScene> scenes = {
      {"sample_follow_640x480_f0001", render + "--frames 1"},
      {"sample_follow_640x480_f0034", render + "--frames 34"},
      {"sample_follow_640x480_f0200", render + "--frames 200"},
      {"sample_fixed_640x480_f0060", render + "--camera fixed --frames 60"},
      {"sample_fixed_640x480_f0330", render + "--camera fixed --frames 330"},
      {"sample_follow_320x240_label_f0100", render + "--size 320x240 --label --frames 100"},
      {"sample_fixed_320x240_label_f0396",
       render + "--size 320x240 --label --camera fixed --frames 396"},
      {"strip_sample_map_130_190", strip},
      {"overlay_sample_map_130_190", strip + " --overlay"},
  };
  if (!test::shared_path("").empty()) {
    const std::string cmu = test::shared_path("mocap/cmu/");
    const std::string walk = "'" + cmu + "07-walk.asf' '" + cmu + "07_05-walk.amc'";
    const std::string run = "'" + cmu + "09-run.asf' '" + cmu + "09_06-run.amc'";
    scenes.push_back({"cmu_07_05_walk_follow_640x480_label_f0250",
                      "render " + walk + " -q -o {out} --label --frames 250", true});
    scenes.push_back({"cmu_09_06_run_fixed_320x240_f0070",
                      "render " + run + " -q -o {out} --size 320x240 --camera fixed --frames 70",
                      true});
    scenes.push_back({"strip_cmu_07_05_walk_map_300_350",
                      "strip " + walk + " --columns 5 --cell 240x180 -o {out} --map 300:350",
                      true});
  }
  return scenes;
}

// Renders `scene` to `path` with `gl_arguments` (e.g. "--gl egl"); a test failure when
// kinema does not succeed.
bool render_scene(const CliScene& scene, const std::string& path, const std::string& gl_arguments) {
  std::string arguments = scene.arguments;
  arguments.replace(arguments.find("{out}"), 5, "'" + path + "'");
  const test::RunResult r = test::run_kinema(arguments + " " + gl_arguments);
  EXPECT_EQ(r.status, 0) << scene.name << ": " << r.err;
  return r.status == 0 && fs::exists(path);
}

TEST(GlBackends, EglAndOsmesaDrawTheGoldenScenesToTheSameBytes) {
  if (!built(GlBackend::egl) || !built(GlBackend::osmesa)) {
    GTEST_SKIP() << "needs both egl and osmesa; this build has " << built_gl_backends().size();
  }
  const std::string dir = test::make_temp_dir();
  int compared = 0;
  bool differed = false;
  for (const CliScene& scene : golden_scenes()) {
    const std::string egl = dir + "/" + scene.name + ".egl.png";
    const std::string osmesa = dir + "/" + scene.name + ".osmesa.png";
    if (!render_scene(scene, egl, "--gl egl") || !render_scene(scene, osmesa, "--gl osmesa")) {
      continue;
    }
    // The files' bytes: the same pixels through the same encoder.
    if (test::read_text(egl) != test::read_text(osmesa)) {
      CompareThresholds exact;
      exact.fail = 0.0;
      const CompareResult r = compare_images(read_image(egl), read_image(osmesa), exact);
      ADD_FAILURE() << scene.name << ": egl and osmesa differ (" << fs::file_size(egl) << " and "
                    << fs::file_size(osmesa) << " bytes, kept in " << dir << "):\n"
                    << format_comparison(r, exact);
      differed = true;
    }
    ++compared;
  }
  EXPECT_GE(compared, 9);
  std::printf("%d golden scenes drawn to the same bytes by egl and osmesa\n", compared);
  if (!differed) fs::remove_all(dir);
}

// How far llvmpipe's pixels move with its settings, against the same scene at the default
// settings: the largest channel difference and the share of pixels over the golden `fail`.
struct Variance {
  double max_error = 0;
  double percent_over = 0;
  bool passed = true;  // under the golden thresholds
};

Variance compare_with_golden_thresholds(const std::string& a, const std::string& b) {
  const CompareResult r = compare_images(read_image(a), read_image(b), test::golden_thresholds());
  return {r.max_error, r.percent_over(), r.passed};
}

// The cheap case of docs/regression-testing.md's measurement, run always: SSE-width code
// (an older CPU's) on one rasteriser thread, against the reference in golden/.
TEST(Llvmpipe, SseWidthOnOneThreadPassesTheGoldenThresholds) {
  const ScopedEnvironment width("LP_NATIVE_VECTOR_WIDTH", "128");
  const ScopedEnvironment threads("LP_NUM_THREADS", "1");
  // The settings took: llvmpipe says its width in GL_RENDERER.
  const test::RunResult info = test::run_kinema("info --gl");
  EXPECT_NE(info.out.find("128 bits"), std::string::npos) << info.out;
  const std::string dir = test::make_temp_dir();
  const CliScene scene = golden_scenes()[2];  // sample_follow_640x480_f0200
  const std::string path = dir + "/" + scene.name + ".png";
  ASSERT_TRUE(render_scene(scene, path, ""));
  const Variance v = compare_with_golden_thresholds(
      path, std::string(KINEMA_GOLDEN_DIR) + "/" + scene.name + ".png");
  EXPECT_TRUE(v.passed) << scene.name << " at 128 bits on 1 thread: max " << v.max_error << ", "
                        << v.percent_over << "% of pixels over " << test::golden_thresholds().fail;
  std::printf("%s at 128 bits, 1 thread: max difference %.4f, %.4f%% of pixels over %g\n",
              scene.name.c_str(), v.max_error, v.percent_over, test::golden_thresholds().fail);
  fs::remove_all(dir);
}

// The whole measurement behind docs/regression-testing.md, "How much llvmpipe moves between
// machines" (some minutes; run by hand):
//   build/tests/kinema_render_tests --gtest_also_run_disabled_tests
//     --gtest_filter='Llvmpipe.DISABLED_*'
TEST(Llvmpipe, DISABLED_VarianceOverVectorWidthsAndThreadCounts) {
  const std::string dir = test::make_temp_dir();
  const std::vector<CliScene> scenes = golden_scenes();
  // The baseline: this machine's defaults (its native width; LP_NUM_THREADS as kinema sets it).
  for (const CliScene& scene : scenes) {
    ASSERT_TRUE(render_scene(scene, dir + "/" + scene.name + ".base.png", ""));
  }
  std::printf("%-10s %-8s %-42s %10s %10s %s\n", "width", "threads", "worst scene", "max diff",
              "% over", "golden thresholds");
  Variance worst_overall;
  for (const char* width : {"", "128"}) {
    for (const char* threads : {"0", "1", "2", "8"}) {
      std::optional<ScopedEnvironment> w;
      if (*width) w.emplace("LP_NATIVE_VECTOR_WIDTH", width);
      const ScopedEnvironment t("LP_NUM_THREADS", threads);
      Variance worst;
      std::string worst_name = "-";
      bool all_passed = true;
      for (const CliScene& scene : scenes) {
        const std::string path = dir + "/" + scene.name + ".png";
        if (!render_scene(scene, path, "")) continue;
        const Variance v =
            compare_with_golden_thresholds(path, dir + "/" + scene.name + ".base.png");
        all_passed = all_passed && v.passed;
        EXPECT_TRUE(v.passed) << scene.name << " width " << width << " threads " << threads;
        if (v.max_error > worst.max_error) worst_name = scene.name;  // by the largest difference
        worst.max_error = std::max(worst.max_error, v.max_error);
        worst.percent_over = std::max(worst.percent_over, v.percent_over);
      }
      std::printf("%-10s %-8s %-42s %10.4f %9.4f%% %s\n", *width ? width : "native", threads,
                  worst_name.c_str(), worst.max_error, worst.percent_over,
                  all_passed ? "pass" : "FAIL");
      worst_overall.max_error = std::max(worst_overall.max_error, worst.max_error);
      worst_overall.percent_over = std::max(worst_overall.percent_over, worst.percent_over);
    }
  }
  std::printf("largest: max difference %.4f (%.1f of 255), %.4f%% of pixels over %g\n",
              worst_overall.max_error, worst_overall.max_error * 255, worst_overall.percent_over,
              test::golden_thresholds().fail);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace kinema::render
