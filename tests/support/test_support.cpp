#include "support/test_support.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace kinema::test {

#ifdef KINEMA_OIIO_MODULE_PATH
namespace {
// The OpenImageIO module (oiio_module.h) of this build, for the tests that write other
// formats in-process: a test program is not beside it, as the kinema program is.
const bool oiio_module_named = [] {
  return setenv("KINEMA_OIIO_MODULE", KINEMA_OIIO_MODULE_PATH, 0) == 0;
}();
}  // namespace
#endif

std::string shared_path(const std::string& relative) {
  const std::filesystem::path root = KINEMA_SHARED_DIR;
  if (!std::filesystem::is_directory(root / "mocap")) return "";
  return (root / relative).string();
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<PositionRow> parse_positions_csv(const std::string& text) {
  std::vector<PositionRow> rows;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const bool known = line == "frame,bone,x,y,z" || line == "frame,joint,x,y,z";
  EXPECT_TRUE(known) << "header " << line;
  if (!known) return rows;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    PositionRow row;
    fields >> row.frame >> row.bone >> row.x >> row.y >> row.z;
    EXPECT_FALSE(fields.fail()) << "bad row: " << line;
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string make_temp_dir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "kinema-test-XXXXXX").string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

RunResult run_kinema(const std::string& arguments, const std::string& directory,
                     const std::string& prefix) {
  const std::string dir = make_temp_dir();
  const std::string out = dir + "/stdout", err = dir + "/stderr";
  std::string command;
  if (!directory.empty()) command += "cd '" + directory + "' && ";
  // The program finds its modules (module.h) beside itself, as it does when installed.
  command += prefix +
             " env -u DISPLAY -u KINEMA_OIIO_MODULE -u KINEMA_VIDEO_MODULE '" KINEMA_BINARY "' " +
             arguments + " >'" + out + "' 2>'" + err + "'";
  const int raw = std::system(command.c_str());
  RunResult result;
  result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  result.out = read_text(out);
  result.err = read_text(err);
  std::filesystem::remove_all(dir);
  return result;
}

void unset_scheduler_variables() {
  for (const char* name : {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN",
                           "SLURM_ARRAY_TASK_MAX", "SLURM_ARRAY_TASK_STEP", "JOB_COMPLETION_INDEX"})
    unsetenv(name);
}

std::map<std::string, std::string> files_with_bytes(const std::string& dir) {
  namespace fs = std::filesystem;
  std::map<std::string, std::string> files;
  if (!fs::exists(dir)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.is_regular_file())
      files[fs::relative(entry.path(), dir).string()] = read_text(entry.path().string());
  return files;
}

pid_t start_kinema(const std::vector<std::string>& arguments, const std::string& err_path) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(err_path.c_str(), "w", stderr);
    ::unsetenv("DISPLAY");
    std::vector<char*> argv{const_cast<char*>(KINEMA_BINARY)};
    for (const std::string& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(KINEMA_BINARY, argv.data());
    ::_exit(127);
  }
  return pid;
}

std::vector<std::string> directory_entries(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error))
    names.push_back(entry.path().filename().string());
  return names;
}

std::set<std::string> names_of(const std::map<std::string, std::string>& files) {
  std::set<std::string> names;
  for (const auto& [name, bytes] : files) names.insert(name);
  return names;
}

std::pair<std::string, int> shell(const std::string& command) {
  std::string out;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return {"", -1};
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  const int raw = ::pclose(pipe);
  return {out, WIFEXITED(raw) ? WEXITSTATUS(raw) : -1};
}

void CliTest::TearDown() { std::filesystem::remove_all(dir); }

void CliTest::expect_refused(const std::string& arguments, const std::string& text) const {
  const RunResult r = run(arguments);
  EXPECT_EQ(r.status, 2) << arguments << "\n" << r.err;
  EXPECT_NE(r.err.find(text), std::string::npos) << arguments << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

}  // namespace kinema::test
