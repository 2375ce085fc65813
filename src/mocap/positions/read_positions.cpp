#include "kinema/mocap/positions/read_positions.h"

#include "kinema/base/csv.h"
#include "kinema/base/error.h"
#include "kinema/base/line_reader.h"
#include "kinema/base/text.h"
#include "kinema/mocap/joint_positions.h"
#include "kinema/mocap/positions/npy.h"

namespace kinema {
namespace {

// The presets with `joints` joints, for a hint: " (the chain of 24 joints is smpl)".
std::string presets_of(std::size_t joints) {
  for (const Chain& c : chains())
    if (c.joints.size() == joints)
      return " (the preset of " + std::to_string(joints) + " joints is " + c.name + ")";
  return "";
}

// "a, b,c" → {"a", "b", "c"}: cells separated by commas, spaces around them dropped.
std::vector<std::string> split_list(std::string_view text) {
  std::vector<std::string> cells;
  if (text.find_first_not_of(" ") == std::string_view::npos) return cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    std::string_view cell = text.substr(start, comma - start);
    while (!cell.empty() && cell.front() == ' ') cell.remove_prefix(1);
    while (!cell.empty() && cell.back() == ' ') cell.remove_suffix(1);
    cells.emplace_back(cell);
    if (comma == text.size()) return cells;
    start = comma + 1;
  }
}

struct ResolvedChain {
  std::vector<int> parents;
  std::vector<std::string> names;
};

// The parents and names for a file of `joints` joints whose own names (a CSV's) are
// `file_names`.
ResolvedChain resolve_chain(const ChainOptions& options, std::size_t joints,
                            std::vector<std::string> file_names, const std::string& path) {
  ResolvedChain out;
  if (!options.chain.empty() && options.parents)
    fail_at(path, 0, "a chain is given twice: a preset and parents; give one", "chain");
  if (!options.chain.empty()) {
    const Chain* chain = find_chain(options.chain);
    if (!chain)
      fail_at(path, 0, "no chain is named " + quote(options.chain) + ": " + chain_names(), "chain");
    if (chain->joints.size() != joints)
      fail_at(path, 0,
              "the chain " + chain->name + " has " + std::to_string(chain->joints.size()) +
                  " joints, the file " + std::to_string(joints) + presets_of(joints),
              "chain");
    out.parents = chain->parents;
    out.names = file_names.empty() ? chain->joints : std::move(file_names);
  } else if (options.parents) {
    if (options.parents->size() != joints)
      fail_at(path, 0,
              std::to_string(options.parents->size()) + " parents for the file's " +
                  std::to_string(joints) + " joints",
              "parents");
    out.parents = *options.parents;
    out.names = std::move(file_names);
  } else {
    fail_at(path, 0,
            "joint positions need their chain: a preset (" + chain_names() +
                ") or a parent for each joint" + presets_of(joints),
            "chain");
  }
  if (!options.joint_names.empty()) out.names = options.joint_names;
  return out;
}

}  // namespace

std::vector<int> parse_parents(std::string_view text) {
  std::vector<int> parents;
  for (const std::string& cell : split_list(text)) {
    int parent = 0;
    if (!parse_number(cell, parent) || parent < -1)
      throw InputError(
          "parents: " + quote(cell) + " is not a joint index (0, 1, ...) or -1 for a root",
          "parents");
    parents.push_back(parent);
  }
  if (parents.empty()) throw InputError("the list of parents is empty", "parents");
  return parents;
}

std::vector<std::string> parse_joint_names(std::string_view text) {
  std::vector<std::string> names = split_list(text);
  if (names.empty()) throw InputError("the list of joint names is empty", "names");
  return names;
}

Clip parse_npy_clip(std::string_view bytes, const std::string& path, const ChainOptions& chain,
                    double frames_per_second) {
  NpyPositions array = parse_npy_positions(bytes, path);
  ResolvedChain resolved = resolve_chain(chain, std::size_t(array.joint_count), {}, path);
  return clip_from_positions(array.xyz, array.frame_count, std::move(resolved.parents),
                             std::move(resolved.names), frames_per_second, path);
}

namespace {

constexpr std::string_view csv_header = "frame,bone,x,y,z";

// A name as positions_command wrote it, with the apostrophe csv.h puts before =, +, -, @,
// a tab or a CR taken off.
std::string unguarded(std::string name) {
  if (name.size() > 1 && name[0] == '\'' &&
      std::string_view("=+-@\t\r").find(name[1]) != std::string_view::npos)
    name.erase(0, 1);
  return name;
}

// The rows of a positions CSV: the joints' names (the first frame's), the values, frames.
struct CsvPositions {
  int first_frame = 0;
  int frame_count = 0;
  std::vector<std::string> names;
  std::vector<double> xyz;
};

CsvPositions read_csv_rows(std::string_view text, const std::string& path) {
  const std::vector<CsvRecord> records = parse_csv(text, path);
  CsvPositions out;
  if (records.empty() ||
      records[0].cells != std::vector<std::string>{"frame", "bone", "x", "y", "z"})
    fail_at(path, records.empty() ? 0 : records[0].line,
            "the first line is not the header " + std::string(csv_header));
  std::size_t joint = 0;  // the joint the next row gives, in its frame
  int frame = 0;
  for (std::size_t r = 1; r < records.size(); ++r) {
    const CsvRecord& row = records[r];
    if (row.cells.size() != 5)
      fail_at(path, row.line,
              std::to_string(row.cells.size()) + " cells, not 5 (frame,bone,x,y,z)");
    int number = 0;
    if (!parse_number(row.cells[0], number))
      fail_at(path, row.line, quote(row.cells[0]) + " is not a frame number");
    const std::string name = unguarded(row.cells[1]);
    if (r == 1) {
      out.first_frame = frame = number;
      out.frame_count = 1;
    } else if (number != frame) {
      if (number != frame + 1)
        fail_at(path, row.line,
                "frame " + std::to_string(number) + " after frame " + std::to_string(frame) +
                    ": frames go one after another");
      if (joint != out.names.size())
        fail_at(path, row.line,
                "frame " + std::to_string(frame) + " has " + std::to_string(joint) +
                    " joints, the first frame " + std::to_string(out.names.size()));
      frame = number;
      ++out.frame_count;
      joint = 0;
    }
    if (out.frame_count == 1) {
      out.names.push_back(name);
    } else if (joint >= out.names.size() || out.names[joint] != name) {
      fail_at(path, row.line,
              "joint " + quote(name) + " where the first frame has " +
                  (joint < out.names.size() ? quote(out.names[joint]) : "no more joints"));
    }
    for (int a = 0; a < 3; ++a) {
      double value = 0;
      if (!parse_number(row.cells[std::size_t(2 + a)], value))
        fail_at(path, row.line, quote(row.cells[std::size_t(2 + a)]) + " is not a number");
      out.xyz.push_back(value);
    }
    ++joint;
  }
  if (out.frame_count > 0 && joint != out.names.size())
    fail_at(path, records.back().line,
            "the last frame has " + std::to_string(joint) + " joints, the first frame " +
                std::to_string(out.names.size()));
  return out;
}

}  // namespace

bool is_positions_csv(std::string_view text) {
  text = without_byte_order_mark(text);
  if (text.substr(0, csv_header.size()) != csv_header) return false;
  text.remove_prefix(csv_header.size());
  return text.empty() || text[0] == '\n' || text.substr(0, 2) == "\r\n";
}

Clip parse_positions_csv(std::string_view text, const std::string& path, const ChainOptions& chain,
                         double frames_per_second) {
  CsvPositions rows = read_csv_rows(text, path);
  if (rows.names.empty()) fail_at(path, 0, "there are no rows of positions after the header");
  const std::size_t joints = rows.names.size();  // before the names are moved
  ResolvedChain resolved = resolve_chain(chain, joints, std::move(rows.names), path);
  Clip clip = clip_from_positions(rows.xyz, rows.frame_count, std::move(resolved.parents),
                                  std::move(resolved.names), frames_per_second, path);
  clip.motion.first_frame = rows.first_frame;
  return clip;
}

}  // namespace kinema
