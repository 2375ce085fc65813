// Shared helpers for the tests: the CMU clips in ../shared, running the kinema binary.
#pragma once

#include <gtest/gtest.h>
#include <sys/types.h>

#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace kinema::test {

// The sample skeleton and motion in data/, which most tests run on.
inline const std::string sample_asf = std::string(KINEMA_SOURCE_DIR) + "/data/sample.asf";
inline const std::string sample_amc = std::string(KINEMA_SOURCE_DIR) + "/data/sample.amc";

// Path of a file under ../shared, or "" when ../shared is absent.
std::string shared_path(const std::string& relative);

// Skips the test when ../shared is absent — or fails it when the environment variable CI
// is set, so that CI cannot silently pass without the real data.
#define KINEMA_REQUIRE_SHARED()                                                    \
  do {                                                                             \
    if (::kinema::test::shared_path("").empty()) {                                 \
      if (std::getenv("CI")) FAIL() << "../shared is missing and CI is set";       \
      GTEST_SKIP() << "../shared is absent: skipping the tests on real CMU clips"; \
    }                                                                              \
  } while (0)

// Time limits in tests are for an optimised build; a sanitizer build (KINEMA_SANITIZE) runs
// the same code several times slower, and its limits are this many times longer.
#ifdef KINEMA_SANITIZED
inline constexpr double time_limit_scale = 10.0;
#else
inline constexpr double time_limit_scale = 1.0;
#endif

struct RunResult {
  int status = -1;  // exit status
  std::string out, err;
};

// Runs the kinema binary with `arguments` (already shell-quoted as needed) in `directory`
// (the current one when empty), capturing standard output and standard error. `prefix` goes
// before the program on the command line (e.g. "prlimit --cpu=60").
RunResult run_kinema(const std::string& arguments, const std::string& directory = "",
                     const std::string& prefix = "");

// A fresh empty directory under the system's temporary directory.
std::string make_temp_dir();

// Unsets the job scheduler's variables that `--shard auto` reads (Slurm job arrays,
// Kubernetes Indexed Jobs): the kinema processes a test starts inherit the environment, and
// a test run inside a job array must not pass its own task ID on.
void unset_scheduler_variables();

// Every regular file under `dir` (name relative to it) with its bytes; empty when `dir` does
// not exist.
std::map<std::string, std::string> files_with_bytes(const std::string& dir);
// kinema started as a child process (fork and exec, not a shell, so that its pid is the
// binary's and a test can signal it) with `arguments` after the binary, without DISPLAY, its
// stderr in `err_path`.
pid_t start_kinema(const std::vector<std::string>& arguments, const std::string& err_path);
// The names of the entries of `dir` (not below it), in no order; none when it cannot be read.
std::vector<std::string> directory_entries(const std::string& dir);
// The names of `files`.
std::set<std::string> names_of(const std::map<std::string, std::string>& files);

// One row of a `frame,bone,x,y,z` positions CSV (kinema positions, shared/mocap/reference).
struct PositionRow {
  int frame = 0;
  std::string bone;
  double x = 0, y = 0, z = 0;
};

// The rows of a positions CSV, in file order; LF or CRLF line ends. A test failure (and no
// rows) when the header is not `frame,bone,x,y,z` (or `frame,joint,x,y,z`, the BVH references').
std::vector<PositionRow> parse_positions_csv(const std::string& text);

// The whole file's bytes ("" when it cannot be read).
std::string read_text(const std::string& path);

// Writes text to a file (for inline test inputs).
void write_text(const std::string& path, const std::string& text);

// Standard output and error of a shell command together, and its exit status.
std::pair<std::string, int> shell(const std::string& command);

// A test of the kinema program in a fresh directory of its own (`dir`, removed after).
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override { dir = make_temp_dir(); }
  void TearDown() override;
  RunResult run(const std::string& arguments) const { return run_kinema(arguments, dir); }
  // Exit status 2, and one line on standard error holding `text`.
  void expect_refused(const std::string& arguments, const std::string& text) const;
  std::string dir;
};

}  // namespace kinema::test
