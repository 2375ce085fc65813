// The kinema binary: info, positions, usage errors and input errors.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/mocap/io/read_clip.h"
#include "kinema/mocap/kinematics.h"
#include "support/prlimit_support.h"
#include "support/test_support.h"

namespace kinema {
namespace {

using test::sample_amc;
using test::sample_asf;

TEST(Cli, HelpListsCommands) {
  const auto r = test::run_kinema("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("info"), std::string::npos);
  EXPECT_NE(r.out.find("positions"), std::string::npos);
  const auto p = test::run_kinema("positions --help");
  EXPECT_EQ(p.status, 0);
  EXPECT_NE(p.out.find("--output"), std::string::npos);
}

TEST(Cli, UsageErrorsExitTwoWithOneLine) {
  for (const char* args : {"", "frobnicate", "positions --bogus a b", "info"}) {
    const auto r = test::run_kinema(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find("--help"), std::string::npos) << args;
  }
}

TEST(Cli, VersionIsTheProjectsWithItsBackends) {
  const auto r = test::run_kinema("--version");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("kinema " KINEMA_VERSION " (OpenGL backends: ", 0), 0u) << r.out;
  EXPECT_TRUE(r.out.find("egl") != std::string::npos || r.out.find("osmesa") != std::string::npos)
      << r.out;
}

TEST(Cli, HelpCommandAndUsageLinesSayKinema) {
  const auto all = test::run_kinema("help");
  EXPECT_EQ(all.status, 0) << all.err;
  EXPECT_EQ(all.out, test::run_kinema("--help").out);
  EXPECT_NE(all.out.find("Usage: kinema [OPTIONS] SUBCOMMAND"), std::string::npos) << all.out;
  const auto render = test::run_kinema("help render");
  EXPECT_EQ(render.status, 0) << render.err;
  EXPECT_EQ(render.out, test::run_kinema("render --help").out);
  EXPECT_NE(render.out.find("Usage: kinema render [OPTIONS] SKELETON [MOTION]"), std::string::npos)
      << render.out;
  // Not the path the binary was started by.
  EXPECT_EQ(render.out.find(KINEMA_BINARY), std::string::npos);
  const auto typo = test::run_kinema("help rendr");
  EXPECT_EQ(typo.status, 2);
  EXPECT_EQ(typo.err,
            "kinema help: unknown command 'rendr'; did you mean 'render'? (see "
            "'kinema help --help')\n");
}

// CLI11's own texts ("A subcommand is required", "Could not convert", "The following
// arguments were not expected: fixed --cam") become one line in kinema's words.
TEST(Cli, UsageErrorsInKinemasWords) {
  const std::string clip = "'" + sample_asf + "' '" + sample_amc + "' ";
  const std::pair<std::string, std::string> cases[] = {
      {"rende", "kinema: unknown command 'rende'; did you mean 'render'? (see 'kinema --help')"},
      {"postions " + clip, "kinema: unknown command 'postions'; did you mean 'positions'?"},
      {"frobnicate",
       "kinema: unknown command 'frobnicate' (the commands are help, info, "
       "positions, render, batch, diff, warp, strip, convert, still and align)"},
      {"", "kinema: no command given (the commands are help, info, positions"},
      {"render " + clip + "--sise 64x48",
       "kinema render: unknown option '--sise'; did you mean '--size'? (see 'kinema render "
       "--help')"},
      {"render " + clip + "--cam fixed",
       "kinema render: unknown option '--cam'; did you mean '--camera'?"},
      {"render " + clip + "--sizes=64x48",
       "kinema render: unknown option '--sizes'; did you mean '--size'?"},
      {"render " + clip + "--frobnicate", "kinema render: unknown option '--frobnicate' (see"},
      {"render " + clip + "--size abc",
       "kinema render: --size: expected WIDTHxHEIGHT (e.g. 640x480), got 'abc'"},
      {"render " + clip + "--size 0x48",
       "kinema render: --size: expected a width and height from 1 to 16384, got '0x48'"},
      {"render " + clip + "--threads 1.5",
       "kinema render: --threads: expected a whole number from 1 to 256, got '1.5'"},
      {"render " + clip + "--camera fixd",
       "kinema render: --camera: expected follow or fixed, got 'fixd'"},
      {"render " + clip + "--elevation 100",
       "kinema render: --elevation: expected a number from -90 to 90, got '100'"},
      {"render " + clip + "--fov nan", "kinema render: --fov: expected a finite number, got 'nan'"},
      {"render " + clip + "--size", "kinema render: --size: needs a value"},
      {"render", "kinema render: missing SKELETON (see 'kinema render --help')"},
      {"warp " + clip, "kinema warp: missing --output"},
      {"warp " + clip + "-o w.amc", "kinema warp: give one of --map, --map-file, --speed or --fps"},
      {"warp " + clip + "-o w.amc --speed 2 --fps 30",
       "kinema warp: give only one of --map, --map-file, --speed or --fps"},
      {"positions " + clip + "extra", "kinema positions: unexpected argument 'extra'"},
      {"info", "kinema info: missing SKELETON (or --gl)"},
      {"--max-input-size 10Q info " + clip,
       "kinema info: --max-input-size: '10Q' is not a size such as 4096, 500M or 4G"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = test::run_kinema(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(r.err.rfind(message, 0), 0u) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    for (const char* raw : {"Could not convert", "not expected", "is required", "Excludes",
                            "A subcommand", "not in range", "not in {"})
      EXPECT_EQ(r.err.find(raw), std::string::npos) << args << ": " << r.err;
  }
}

// The library says the quantity ("larger than the input limit of 999 bytes"); the command
// line adds the option that changes it.
TEST(Cli, TheOptionThatFixesALibraryErrorIsNamedByTheCli) {
  const auto r = test::run_kinema("--max-input-size 999 info '" + sample_asf + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "kinema: " + sample_asf +
                       ": larger than the input limit of 999 bytes (--max-input-size raises it)\n");
}

// '-' reads the motion (AMC) or the clip (BVH) from standard input; positions, warp and
// convert write to standard output with -o - (positions also without -o), and an error
// writes nothing there.
TEST(Cli, StandardInputAndOutput) {
  const std::string dir = test::make_temp_dir();
  const std::string expected =
      test::run_kinema("positions '" + sample_asf + "' '" + sample_amc + "'").out;
  ASSERT_GT(expected.size(), 1000u);
  const auto piped =
      test::run_kinema("positions '" + sample_asf + "' - -o - < '" + sample_amc + "'");
  EXPECT_EQ(piped.status, 0) << piped.err;
  EXPECT_EQ(piped.out, expected);

  const auto warped =
      test::run_kinema("warp '" + sample_asf + "' - --speed 2 -o - < '" + sample_amc + "'");
  ASSERT_EQ(warped.status, 0) << warped.err;
  ASSERT_EQ(test::run_kinema("warp '" + sample_asf + "' '" + sample_amc + "' --speed 2 -o '" + dir +
                             "/w.amc'")
                .status,
            0);
  EXPECT_EQ(warped.out, test::read_text(dir + "/w.amc"));
  EXPECT_NE(warped.out.find(":FULLY-SPECIFIED"), std::string::npos);

  // A BVH through both ends: convert writes it to stdout, warp and info read it from stdin.
  const auto bvh = test::run_kinema("convert '" + sample_asf + "' '" + sample_amc + "' -o -");
  ASSERT_EQ(bvh.status, 0) << bvh.err;
  EXPECT_EQ(bvh.out.rfind("HIERARCHY", 0), 0u);
  test::write_text(dir + "/c.bvh", bvh.out);
  const auto bvh_warped = test::run_kinema("warp - --speed 2 -o - < '" + dir + "/c.bvh'");
  ASSERT_EQ(bvh_warped.status, 0) << bvh_warped.err;
  EXPECT_EQ(bvh_warped.out.rfind("HIERARCHY", 0), 0u);
  const auto info = test::run_kinema("info - < '" + dir + "/c.bvh'");
  EXPECT_EQ(info.status, 0) << info.err;
  EXPECT_NE(info.out.find("frames   396"), std::string::npos) << info.out;

  // Errors name standard input and write nothing to standard output.
  test::write_text(dir + "/bad.amc",
                   ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0 0\nnosuchbone 1 2 3\n");
  for (const std::string command : {"positions", "warp --speed 2 -o -", "convert -o -"}) {
    const auto bad = test::run_kinema(command + " '" + sample_asf + "' - < '" + dir + "/bad.amc'");
    EXPECT_EQ(bad.status, 2) << command;
    EXPECT_EQ(bad.out, "") << command;
    EXPECT_EQ(bad.err.rfind("kinema: <stdin>:5: bone 'nosuchbone'", 0), 0u) << command << bad.err;
  }
  const auto twice = test::run_kinema("positions - - < '" + sample_amc + "'");
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.err.find("standard input can be read once"), std::string::npos) << twice.err;
  std::filesystem::remove_all(dir);
}

TEST(Cli, InfoDescribesSampleSkeletonAndMotion) {
  const auto r = test::run_kinema("info '" + sample_asf + "' '" + sample_amc + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("lfemur"), std::string::npos);
  EXPECT_NE(r.out.find("fps      120"), std::string::npos);
  // From the first frame to the last (Motion::duration_seconds): 395 / 120, not 396 / 120.
  EXPECT_NE(r.out.find("duration 3.292 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bounds"), std::string::npos);
}

// A Mixamo export's joints: namespaced names longer than the table's old 14 columns.
const char* const long_names_bvh =
    "HIERARCHY\nROOT mixamorig:Hips\n{\n\tOFFSET 0 3 0\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\tJOINT mixamorig:LeftUpLeg\n\t{\n\t\tOFFSET 9 -5 0\n"
    "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "\t\tJOINT mixamorig:LeftLeg\n\t\t{\n\t\t\tOFFSET 0 -42 0\n"
    "\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "\t\t\tEnd Site\n\t\t\t{\n\t\t\t\tOFFSET 0 -40 3\n\t\t\t}\n\t\t}\n\t}\n"
    "\tJOINT mixamorig:Spine\n\t{\n\t\tOFFSET 0 10 0\n"
    "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 50 0\n\t\t}\n\t}\n}\n"
    "MOTION\nFrames: 1\nFrame Time: 0.0333333\n0 92 0 0 0 0 0 0 0 0 0 0 0 0 0\n";

// The bone table of `info`'s output, a row of cells a line, and where each cell starts.
struct Table {
  std::vector<std::vector<std::string>> cells;
  std::vector<std::vector<std::size_t>> starts;
};
Table bone_table(const std::string& out) {
  Table table;
  std::istringstream in(out);
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("  #", 0) == 0) inside = true;
    if (!inside) continue;
    if (line.empty()) break;
    std::vector<std::string> cells;
    std::vector<std::size_t> starts;
    for (std::size_t i = 0; i < line.size();) {
      const std::size_t start = line.find_first_not_of(' ', i);
      if (start == std::string::npos) break;
      // The dof column is the rest of the line ("rx ry rz").
      const std::size_t end = cells.size() == 4 ? line.size() : line.find(' ', start);
      cells.push_back(line.substr(start, end - start));
      starts.push_back(start);
      i = end;
    }
    table.cells.push_back(cells);
    table.starts.push_back(starts);
  }
  return table;
}

// Columns as wide as the longest name; a BVH joint's offset column is its OFFSET's length,
// the bone from its parent joint.
TEST(Cli, InfosBoneTableFitsItsNames) {
  const std::string dir = test::make_temp_dir();
  test::write_text(dir + "/mixamo.bvh", long_names_bvh);
  const auto r = test::run_kinema("info '" + dir + "/mixamo.bvh'");
  ASSERT_EQ(r.status, 0) << r.err;
  const Table table = bone_table(r.out);
  ASSERT_EQ(table.cells.size(), 7u) << r.out;
  EXPECT_EQ(table.cells[0], (std::vector<std::string>{"#", "bone", "parent", "offset", "dof"}));
  for (std::size_t row = 1; row < table.cells.size(); ++row) {
    ASSERT_EQ(table.cells[row].size(), 5u) << r.out;
    for (std::size_t c : {0, 1, 2, 4})
      EXPECT_EQ(table.starts[row][c], table.starts[0][c]) << "row " << row << "\n" << r.out;
    // The numbers line up on the right, under the header's end.
    EXPECT_EQ(table.starts[row][3] + table.cells[row][3].size(),
              table.starts[0][3] + std::string("offset").size())
        << r.out;
  }
  const auto row_of = [&](const std::string& bone) {
    for (const auto& cells : table.cells)
      if (cells[1] == bone) return cells;
    return std::vector<std::string>{};
  };
  EXPECT_EQ(row_of("mixamorig:Hips"),
            (std::vector<std::string>{"0", "mixamorig:Hips", "-", "-", "tx ty tz rz rx ry"}));
  EXPECT_EQ(row_of("mixamorig:LeftUpLeg")[3], "10.3");  // |(9, -5, 0)|
  EXPECT_EQ(row_of("mixamorig:LeftLeg")[3], "42");
  EXPECT_EQ(
      row_of("mixamorig:LeftLeg_end"),
      (std::vector<std::string>{"3", "mixamorig:LeftLeg_end", "mixamorig:LeftLeg", "40.11", "-"}));

  // An ASF bone's own length, under "length"; short names keep the columns narrow.
  const auto asf = test::run_kinema("info '" + sample_asf + "'");
  ASSERT_EQ(asf.status, 0) << asf.err;
  const Table acclaim = bone_table(asf.out);
  ASSERT_GT(acclaim.cells.size(), 2u);
  EXPECT_EQ(acclaim.cells[0][3], "length");
  EXPECT_EQ(acclaim.cells[1][1], "root");
  EXPECT_EQ(acclaim.cells[1][3], "0");
  for (std::size_t row = 1; row < acclaim.cells.size(); ++row)
    EXPECT_EQ(acclaim.starts[row][4], acclaim.starts[0][4]) << asf.out;
  std::filesystem::remove_all(dir);
}

// Standard input is named as errors name it.
TEST(Cli, InfoNamesStandardInput) {
  const std::string dir = test::make_temp_dir();
  test::write_text(dir + "/mixamo.bvh", long_names_bvh);
  const auto bvh = test::run_kinema("info - < '" + dir + "/mixamo.bvh'");
  ASSERT_EQ(bvh.status, 0) << bvh.err;
  EXPECT_NE(bvh.out.find("skeleton <stdin>\n"), std::string::npos) << bvh.out;
  EXPECT_NE(bvh.out.find("motion   <stdin>\n"), std::string::npos) << bvh.out;
  EXPECT_NE(bvh.out.find("frames   1 (0 to 0)\n"), std::string::npos) << bvh.out;
  const auto amc = test::run_kinema("info '" + sample_asf + "' - < '" + sample_amc + "'");
  ASSERT_EQ(amc.status, 0) << amc.err;
  EXPECT_NE(amc.out.find("motion   <stdin>\n"), std::string::npos) << amc.out;
  std::filesystem::remove_all(dir);
}

// A file cut in the middle of a negative number ends its line in a lone '-': no value, and
// which frame it is in matters in a file of thousands.
TEST(Cli, AnAmcLineCutAtAMinusSaysSoAndNamesTheFrame) {
  const std::string dir = test::make_temp_dir();
  const std::string text = test::read_text(sample_amc);
  // The sample's first frames, and the third frame's root line cut after its minus sign.
  std::istringstream in(text);
  std::string line, cut;
  int frames = 0, lines = 0;
  while (std::getline(in, line)) {
    ++lines;
    if (!line.empty() && std::isdigit(static_cast<unsigned char>(line[0]))) ++frames;
    if (frames == 3 && line.rfind("root ", 0) == 0) {
      cut += "root 5.77392 -";
      break;
    }
    cut += line + "\n";
  }
  test::write_text(dir + "/cut.amc", cut);
  const auto r = test::run_kinema("info '" + sample_asf + "' '" + dir + "/cut.amc'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "kinema: " + dir + "/cut.amc:" + std::to_string(lines) +
                       ": frame 3: '-' is not a number\n");
  std::filesystem::remove_all(dir);
}

// Every colour option names itself when its value is no colour: render's, batch's (on its
// command line and in a manifest's column) and strip's.
TEST(Cli, ABadColourNamesItsOption) {
  const std::string dir = test::make_temp_dir();
  const std::string clip = "'" + sample_asf + "' '" + sample_amc + "'";
  const std::string bad = "bad colour 'nosuch': use #rrggbb, #rgb or a name such as white";
  for (const std::string& command : {"render " + clip + " --background nosuch -o out/f.png",
                                     "strip " + clip + " --background nosuch -o out/s.png",
                                     std::string("batch jobs.csv --background nosuch")}) {
    test::write_text(dir + "/jobs.csv", "skeleton,motion,output\n" + sample_asf + "," + sample_amc +
                                            ",out/f_%05d.png\n");
    const auto r = test::run_kinema(command, dir);
    EXPECT_EQ(r.status, 2) << command;
    const std::string name = command.substr(0, command.find(' '));
    EXPECT_EQ(r.err.rfind("kinema " + name + ": --background: " + bad, 0), 0u) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out")) << command;
  }
  test::write_text(dir + "/jobs.csv", "skeleton,motion,output,background\n" + sample_asf + "," +
                                          sample_amc + ",out/f_%05d.png,#12345\n");
  const auto cell = test::run_kinema("batch jobs.csv", dir);
  EXPECT_EQ(cell.status, 2);
  EXPECT_EQ(cell.err.rfind("kinema: jobs.csv:2: --background: bad colour '#12345'", 0), 0u)
      << cell.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
  std::filesystem::remove_all(dir);
}

TEST(Cli, BadInputGivesPathLineAndStatusTwo) {
  const std::string dir = test::make_temp_dir();
  test::write_text(dir + "/bad.amc",
                   ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0 0\nnosuchbone 1 2 3\n");
  const auto r = test::run_kinema("positions '" + sample_asf + "' '" + dir + "/bad.amc' -o '" +
                                  dir + "/out.csv'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("kinema: " + dir + "/bad.amc:5: bone 'nosuchbone'", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1) << "only bad.amc";
  const auto missing = test::run_kinema("info /nonexistent.asf");
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.err, "kinema: /nonexistent.asf: cannot open file: No such file or directory\n");
  std::filesystem::remove_all(dir);
}

// Runs `command` (a shell command line) with stderr captured; returns {status, stderr}.
std::pair<int, std::string> run_shell(const std::string& command) {
  const std::string dir = test::make_temp_dir();
  const int raw = std::system(("env -u DISPLAY " + command + " 2>'" + dir + "/err'").c_str());
  const std::string err = test::read_text(dir + "/err");
  std::filesystem::remove_all(dir);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, err};
}

// Output that cannot be written is an error, not exit 0 with the output lost: stdout is
// buffered, and a full disk shows only when it is flushed.
TEST(Cli, StandardOutputThatCannotBeWrittenIsAnError) {
  const std::string binary = "'" KINEMA_BINARY "' ";
  for (const std::string& arguments :
       {"info '" + sample_asf + "' '" + sample_amc + "'", std::string("--help"),
        std::string("render --help"), std::string("--version")}) {
    const auto [status, err] = run_shell(binary + arguments + " >/dev/full");
    EXPECT_EQ(status, 2) << arguments;
    // The reason, when the failing flush still has it (--version's was an earlier one).
    EXPECT_EQ(err.rfind("kinema: cannot write standard output", 0), 0u) << arguments << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    if (arguments[0] == 'i') {
      EXPECT_EQ(err, "kinema: cannot write standard output: No space left on device\n");
    }
  }
  const auto [status, err] = run_shell(binary + "info '" + sample_asf + "' >/dev/null");
  EXPECT_EQ(status, 0) << err;
}

// An empty path is named as one, not as "kinema: : cannot open file".
TEST(Cli, AnEmptyPathIsSaidToBeEmpty) {
  for (const std::string& arguments :
       {"positions '' '" + sample_amc + "'", "render '' '" + sample_amc + "' -o x.png",
        "convert '" + sample_asf + "' '" + sample_amc + "' -o ''"}) {
    const auto r = test::run_kinema(arguments);
    EXPECT_EQ(r.status, 2) << arguments;
    EXPECT_EQ(r.err, "kinema: a file name is empty (give the path of a file)\n") << arguments;
  }
}

// A file that is not what was expected gets a few characters of its start, never a whole
// token or line: a manifest can name any readable file, and CI logs are often public.
TEST(Cli, AForeignFileIsNotQuotedWhole) {
  const std::string dir = test::make_temp_dir();
  const std::string token = "https://user:ghp_0123456789abcdefSECRET@github.com";
  test::write_text(dir + "/git-credentials", token + "\n");
  test::write_text(dir + "/shadow", "root:$6$saltsalt$hashhashhash:19000:0:99999:7:::\n");
  const auto skeleton = test::run_kinema("info '" + dir + "/git-credentials'");
  EXPECT_EQ(skeleton.status, 2);
  EXPECT_EQ(skeleton.err, "kinema: " + dir +
                              "/git-credentials: this is not an ASF skeleton (it starts with "
                              "'https:\xE2\x80\xA6')\n");
  const auto motion = test::run_kinema("info '" + sample_asf + "' '" + dir + "/shadow'");
  EXPECT_EQ(motion.status, 2);
  EXPECT_EQ(motion.err,
            "kinema: " + dir +
                "/shadow: this is not an AMC motion (it starts with 'root:$\xE2\x80\xA6')\n");
  for (const auto& r : {skeleton, motion}) {
    EXPECT_EQ(r.err.find("ghp_"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("salt"), std::string::npos) << r.err;
  }
  std::filesystem::remove_all(dir);
}

// Escapes reach the terminal once: a quoted token's '\x1b' is not printed as '\\x1b', and
// C1 controls (CSI is U+009B) and bidi overrides in a path are escaped.
TEST(Cli, MessagesEscapeOnceAndEscapeC1AndBidiControls) {
  const std::string dir = test::make_temp_dir();
  test::write_text(dir + "/esc.asf", ":version 1.10\n:bad\x1b[2Jsection\n");
  const auto quoted = test::run_kinema("info '" + dir + "/esc.asf'");
  EXPECT_EQ(quoted.status, 2);
  EXPECT_EQ(quoted.err, "kinema: " + dir + "/esc.asf:2: unknown section ':bad\\x1b[2Jsection'\n");
  const auto path = test::run_kinema("info '" + dir +
                                     "/a\xC2\x9B"
                                     "2J\xE2\x80\xAE"
                                     "fsa.asf'");
  EXPECT_EQ(path.status, 2);
  EXPECT_EQ(path.err, "kinema: " + dir +
                          "/a\\xc2\\x9b2J\\xe2\\x80\\xaefsa.asf: cannot open file: No such file "
                          "or directory\n");
  std::filesystem::remove_all(dir);
}

// Standard input has no size to check first: what is plainly not text fails after its first
// 64 KiB instead of being read whole, up to the 2 GiB limit, first.
TEST(Cli, StandardInputThatIsNotTextFailsAtItsStart) {
  const auto [status, err] = run_shell("head -c 100000000 /dev/zero | '" KINEMA_BINARY "' info '" +
                                       sample_asf + "' - --max-input-size 20M");
  EXPECT_EQ(status, 2);
  EXPECT_EQ(err, "kinema: <stdin>: this looks like binary data, not text\n");
}

// Two images that differ in their channels say so in words that agree with the numbers,
// and a damaged PNG is reported on one line of kinema's, without libpng's own lines.
TEST(Cli, ImageMessagesAreOneLineOfKinemas) {
  const std::string dir = test::make_temp_dir();
  const std::string grey(
      "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x01\x00\x00"
      "\x00\x01\x08\x00\x00\x00\x00\x3a\x7e\x9b\x55\x00\x00\x00\x0a\x49\x44\x41\x54\x78\x9c"
      "\x63\x68\x00\x00\x00\x82\x00\x81\x77\xcd\x72\xb6\x00\x00\x00\x00\x49\x45\x4e\x44\xae"
      "\x42\x60\x82",
      67);
  const std::string rgb(
      "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x01\x00\x00"
      "\x00\x01\x08\x02\x00\x00\x00\x90\x77\x53\xde\x00\x00\x00\x0c\x49\x44\x41\x54\x78\x9c"
      "\x63\x68\x68\x68\x00\x00\x03\x04\x01\x81\x4b\xd3\xd2\x10\x00\x00\x00\x00\x49\x45\x4e"
      "\x44\xae\x42\x60\x82",
      69);
  test::write_text(dir + "/grey.png", grey);
  test::write_text(dir + "/rgb.png", rgb);
  const auto channels = test::run_kinema("diff rgb.png grey.png", dir);
  EXPECT_EQ(channels.status, 2) << channels.err;
  EXPECT_EQ(channels.err,
            "kinema: 'rgb.png' and 'grey.png' differ in size: 1x1 with 3 channels against 1x1 with "
            "1 channel\n");
  for (const std::size_t cut : {20, 40, 60}) {
    test::write_text(dir + "/cut.png", rgb.substr(0, cut));
    const auto r = test::run_kinema("diff rgb.png cut.png", dir);
    EXPECT_EQ(r.status, 2) << cut;
    EXPECT_EQ(r.err.rfind("kinema: cut.png: cannot read image: cut short in ", 0), 0u) << r.err;
    EXPECT_EQ(r.err.find("libpng"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  std::string damaged = rgb;
  damaged[45] ^= 0x20;  // in the IDAT data: its CRC no longer matches
  test::write_text(dir + "/damaged.png", damaged);
  const auto r = test::run_kinema("diff rgb.png damaged.png", dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(
      r.err,
      "kinema: damaged.png: cannot read image: chunk IDAT is damaged: its CRC does not match\n");
  std::filesystem::remove_all(dir);
}

TEST(Cli, OutputThroughSymlinksAndDevices) {
  const std::string dir = test::make_temp_dir();
  const std::string args = "positions '" + sample_asf + "' '" + sample_amc + "' -o ";
  // A symlink at the output name is replaced, never followed: whoever planted it cannot
  // make kinema overwrite the file it points to.
  test::write_text(dir + "/real.csv", "old");
  std::filesystem::create_symlink(dir + "/real.csv", dir + "/link.csv");
  ASSERT_EQ(test::run_kinema(args + "'" + dir + "/link.csv'").status, 0);
  EXPECT_FALSE(std::filesystem::is_symlink(dir + "/link.csv"));
  EXPECT_GT(std::filesystem::file_size(dir + "/link.csv"), 1000u);
  EXPECT_EQ(test::read_text(dir + "/real.csv"), "old");
  // A device is written to, not replaced (a copy of /dev/null, where mknod is allowed).
  const std::string device = dir + "/null";
  if (std::system(("mknod -m 666 '" + device + "' c 1 3 2>/dev/null").c_str()) == 0) {
    ASSERT_EQ(test::run_kinema(args + "'" + device + "'").status, 0);
    EXPECT_TRUE(std::filesystem::is_character_file(device));
  }
  const auto out = test::run_kinema(args + "/dev/stdout");
  EXPECT_EQ(out.status, 0);
  EXPECT_EQ(out.out.rfind("frame,bone,x,y,z\n1,root,", 0), 0u);
  std::filesystem::remove_all(dir);
}

TEST(Cli, PositionsCsvShape) {
  const std::string dir = test::make_temp_dir();
  const auto r = test::run_kinema("positions '" + sample_asf + "' '" + sample_amc + "' -o '" + dir +
                                  "/p.csv'");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(dir + "/p.csv");
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header, "frame,bone,x,y,z");
  EXPECT_EQ(first.rfind("1,root,", 0), 0u) << first;
  std::filesystem::remove_all(dir);
}

// Every coordinate, root rows and bone rows alike, reads back as the double forward
// kinematics computed (before: %.9g, 9 significant digits, so 1e-6 was lost beyond 1000
// length units, and the root's rows looked shorter than the bones').
TEST(Cli, PositionsAreWrittenExactly) {
  const auto r = test::run_kinema("positions '" + sample_asf + "' '" + sample_amc + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const Clip clip = read_clip(sample_asf, sample_amc);
  const Poses poses = forward_kinematics(clip.skeleton, clip.motion);
  const auto rows = test::parse_positions_csv(r.out);
  const std::size_t bones = clip.skeleton.bones.size();
  ASSERT_EQ(rows.size(), std::size_t(poses.frame_count()) * bones);
  int inexact = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Eigen::Vector3d& tip = poses.tips(int(i / bones))[i % bones];
    inexact += rows[i].x != tip.x() || rows[i].y != tip.y() || rows[i].z != tip.z();
  }
  EXPECT_EQ(inexact, 0) << "of " << rows.size() << " rows";
}

// `kinema positions` against the independent implementation, every frame and bone.
void expect_cli_matches_reference(const std::string& asf, const std::string& amc,
                                  const std::string& reference) {
  const auto r = test::run_kinema("positions '" + test::shared_path("mocap/cmu/" + asf) + "' '" +
                                  test::shared_path("mocap/cmu/" + amc) + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto expected =
      test::parse_positions_csv(test::read_text(test::shared_path("mocap/reference/" + reference)));
  const auto actual = test::parse_positions_csv(r.out);
  ASSERT_EQ(actual.size(), expected.size());
  ASSERT_GT(actual.size(), 1000u);
  // Same frames and bones in the same order; coordinates within 1e-4.
  double worst = 0;
  for (std::size_t i = 0; i < actual.size(); ++i) {
    ASSERT_EQ(actual[i].frame, expected[i].frame) << "row " << i;
    ASSERT_EQ(actual[i].bone, expected[i].bone) << "row " << i;
    worst =
        std::max({worst, std::abs(actual[i].x - expected[i].x),
                  std::abs(actual[i].y - expected[i].y), std::abs(actual[i].z - expected[i].z)});
  }
  EXPECT_LT(worst, 1e-4);
}

// An AMC of bare frame numbers: a valid motion in the rest pose (every bone at 0), of
// `frames` frames, for the sample skeleton's 24 bones and 51 channels.
std::string rest_pose_amc(int frames) {
  std::string amc = ":FULLY-SPECIFIED\n:DEGREES\n";
  for (int f = 1; f <= frames; ++f) amc += std::to_string(f) + "\n";
  return amc;
}

// info and positions work frame by frame with one Pose, as the renderer does: 200,000 frames
// (82 MB of channels) fit in 500 MB of address space, of which the program itself takes some
// 220 MB. Before, every frame's pose was made at once (2.9 KB a frame here: 4.18 GB for a
// million CMU frames), and the whole CSV on top; both ran out of memory.
TEST(Cli, InfoAndPositionsStreamTheirFrames) {
  KINEMA_SKIP_UNDER_SANITIZERS();
  const std::string dir = test::make_temp_dir();
  test::write_text(dir + "/rest.amc", rest_pose_amc(200000));
  constexpr std::uint64_t limit = 500'000'000;
  const auto info = test::run_kinema_within(limit, "info '" + sample_asf + "' rest.amc", dir);
  EXPECT_EQ(info.status, 0) << info.err;
  EXPECT_NE(info.out.find("frames   200000 (1 to 200000)"), std::string::npos) << info.out;
  // The rest pose's box, as from the skeleton alone.
  const Bounds rest = rest_bounds(read_asf(sample_asf));
  char expected[200];
  std::snprintf(expected, sizeof expected,
                "bounds   min (%.4g, %.4g, %.4g)  max (%.4g, %.4g, %.4g)", rest.min.x(),
                rest.min.y(), rest.min.z(), rest.max.x(), rest.max.y(), rest.max.z());
  EXPECT_NE(info.out.find(expected), std::string::npos) << info.out << "\nexpected " << expected;

  const auto positions =
      test::run_kinema_within(limit, "positions '" + sample_asf + "' rest.amc -o /dev/null", dir);
  EXPECT_EQ(positions.status, 0) << positions.err;
  std::filesystem::remove_all(dir);
}

// Written piece by piece, the CSV is still every row once, in order, with one header.
TEST(Cli, PositionsOfALongMotionComeWhole) {
  const std::string dir = test::make_temp_dir();
  test::write_text(dir + "/rest.amc", rest_pose_amc(20000));
  const auto r = test::run_kinema("positions '" + sample_asf + "' rest.amc -o p.csv", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = test::read_text(dir + "/p.csv");
  ASSERT_GT(csv.size(), std::size_t(3) << 20);  // several pieces
  const std::vector<test::PositionRow> rows = test::parse_positions_csv(csv);
  ASSERT_EQ(rows.size(), 20000u * 24u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].frame, int(i / 24) + 1) << "row " << i;
    ASSERT_EQ(rows[i].bone, rows[i % 24].bone) << "row " << i;
    ASSERT_EQ(rows[i].y, rows[i % 24].y) << "row " << i;  // the rest pose in every frame
  }
  std::filesystem::remove_all(dir);
}

// Names are CSV cells that every reader splits the same way (RFC 4180), and none is a
// spreadsheet formula (OWASP, CSV injection); read back here by Python's csv module.
TEST(Cli, PositionsQuoteNamesAndDisarmFormulas) {
  if (std::system("python3 -c 'import csv' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3 is not available";
  const std::string dir = test::make_temp_dir();
  const std::vector<std::string> names{
      "a,\"b\",c", "=HYPERLINK(\"http://x\")", "+1", "-1", "@SUM(A1)", "semi;colon", "two words"};
  std::string bvh = "HIERARCHY\nROOT root\n{\nOFFSET 0 0 0\nCHANNELS 1 Xposition\n";
  for (const std::string& name : names) bvh += "JOINT " + name + "\n{\nOFFSET 0 1 0\n";
  bvh += "End Site\n{\nOFFSET 0 1 0\n}\n";
  for (std::size_t i = 0; i <= names.size(); ++i) bvh += "}\n";
  bvh += "MOTION\nFrames: 2\nFrame Time: 1\n-2.5\n7\n";
  test::write_text(dir + "/names.bvh", bvh);
  const auto r = test::run_kinema("positions names.bvh -o p.csv", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  // Each record as its cell count, then its cells, one a line.
  const std::string script =
      "import csv, sys\n"
      "for row in csv.reader(open(sys.argv[1], newline='')):\n"
      "    print(len(row))\n"
      "    for cell in row: print(cell)\n";
  test::write_text(dir + "/read.py", script);
  ASSERT_EQ(std::system(("cd '" + dir + "' && python3 read.py p.csv > cells.txt").c_str()), 0);
  std::istringstream cells(test::read_text(dir + "/cells.txt"));
  std::vector<std::vector<std::string>> records;
  for (std::string count; std::getline(cells, count);) {
    records.emplace_back();
    for (int i = 0; i < std::stoi(count); ++i) {
      std::string cell;
      std::getline(cells, cell);
      records.back().push_back(cell);
    }
  }
  const std::size_t bones = names.size() + 2;
  ASSERT_EQ(records.size(), 1 + 2 * bones);
  EXPECT_EQ(records[0], (std::vector<std::string>{"frame", "bone", "x", "y", "z"}));
  std::vector<std::string> expected{"root",       "a,\"b\",c", "'=HYPERLINK(\"http://x\")",
                                    "'+1",        "'-1",       "'@SUM(A1)",
                                    "semi;colon", "two words", "two words_end"};
  for (int frame = 0; frame < 2; ++frame)
    for (std::size_t b = 0; b < bones; ++b) {
      const std::vector<std::string>& record = records[1 + std::size_t(frame) * bones + b];
      ASSERT_EQ(record.size(), 5u) << "frame " << frame << ", bone " << b;
      EXPECT_EQ(record[0], std::to_string(frame));
      EXPECT_EQ(record[1], expected[b]);
      EXPECT_EQ(record[2], frame == 0 ? "-2.5" : "7");  // a negative number stays a number
      EXPECT_EQ(std::stod(record[3]), double(b));
    }
  // A spreadsheet's separators (; and tab) inside a name are quoted too.
  EXPECT_NE(test::read_text(dir + "/p.csv").find(",\"semi;colon\","), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(CliCmu, PositionsWalk) {
  KINEMA_REQUIRE_SHARED();
  expect_cli_matches_reference("07-walk.asf", "07_05-walk.amc", "07_05-walk.positions.csv");
}

TEST(CliCmu, PositionsRun) {
  KINEMA_REQUIRE_SHARED();
  expect_cli_matches_reference("09-run.asf", "09_06-run.amc", "09_06-run.positions.csv");
}

// A camera distance or bone radius that leaves nothing to see is refused, relative to the
// figure (issue 22, finding 19): before, each of these wrote blank frames with exit 0.
TEST(Cli, DistancesAndRadiiThatShowNothingAreRefused) {
  const std::string dir = test::make_temp_dir();
  const std::string clip = "render '" + sample_asf + "' '" + sample_amc + "' --frames 1:2 -o ";
  const std::pair<const char*, const char*> cases[] = {
      {"--distance 1e308", "kinema render: --distance: the camera distance must be between"},
      {"--distance 1e-308", "kinema render: --distance: the camera distance must be between"},
      {"--distance 1e308 --ortho", "kinema render: --distance: the camera distance must be"},
      {"--bone-radius 1e308", "kinema render: --bone-radius: the bone radius must be between"},
      {"--bone-radius 1e-308", "kinema render: --bone-radius: the bone radius must be between"},
  };
  for (const auto& [options, message] : cases) {
    const auto r = test::run_kinema(clip + "'" + dir + "/f_%d.png' " + options);
    EXPECT_EQ(r.status, 2) << options;
    EXPECT_EQ(r.err.rfind(message, 0), 0u) << options << ": " << r.err;
    EXPECT_TRUE(std::filesystem::is_empty(dir)) << options;
  }
  // A close-up and a far view that still show the figure are rendered.
  for (const char* options : {"--distance 6 --fov 120", "--distance 300"}) {
    const auto r = test::run_kinema(clip + "'" + dir + "/f_%d.png' -q " + options);
    EXPECT_EQ(r.status, 0) << options << ": " << r.err;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace kinema
