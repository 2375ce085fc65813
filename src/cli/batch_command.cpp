// kinema batch: many render jobs, one per line of a CSV manifest, in one process.
//
// A manifest is RFC 4180 CSV (kinema/base/csv.h) with a header row naming its columns:
// output, and skeleton or motion or both, are required, and any other column is a render
// option by its long name (size, frames, camera, speed, fps, label, png-level,
// bvh-translation, ...; a dash may be written _), its cell the value (for a flag: true/false,
// yes/no, 1/0). A line names its clip as render's arguments do: an ASF skeleton and its AMC motion,
// or one BVH file or joint positions (their chain in a chain or parents column), in either the
// skeleton or the motion cell with the other empty (or its column absent), so that a manifest
// mixes ASF/AMC, BVH and joint-position lines under one header. An empty option cell
// keeps the default: the option as given on batch's command line, or render's own. Relative paths
// are taken from the manifest's directory, so a manifest moves with its data. A line of
// several motions lists them in a 'motions' cell, separated by ';', and their sound files
// (render's --audio) and offsets in 'audio' and 'audio-offset' cells likewise.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "commands.h"
#include "gl_option.h"
#include "interrupt.h"
#include "kinema/base/csv.h"
#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/file_kind.h"
#include "kinema/base/frame_list.h"
#include "kinema/base/text.h"
#include "kinema/mocap/io/read_clip.h"
#include "kinema/mocap/joint_positions.h"
#include "kinema/render/sequence.h"
#include "render_options.h"
#include "usage.h"

namespace kinema::cli {
namespace {

namespace fs = std::filesystem;

// The columns whose cells are paths rather than options.
constexpr const char* skeleton_column = "skeleton";
constexpr const char* motion_column = "motion";
constexpr const char* output_column = "output";
// Several motions drawn together (render's MORE...), separated by ';'.
constexpr const char* motions_column = "motions";
// Their sound files (render's --audio), and the offsets, separated by ';' likewise.
constexpr const char* audio_column = "audio";
constexpr const char* audio_offset_column = "audio-offset";

// "a;b;;c" as {"a", "b", "c"}: the cells that list one item per motion.
std::vector<std::string> split_list(const std::string& cell) {
  std::vector<std::string> items;
  std::string item;
  for (const char c : cell + ";") {
    if (c != ';') {
      item += c;
    } else if (!item.empty()) {
      items.push_back(item);
      item.clear();
    }
  }
  return items;
}

struct BatchJob {
  int line = 0;           // in the manifest
  render::RenderJob job;  // its source: the clip, when the manifest's checks read it
  std::optional<render::SceneJob> scene;  // a line of several motions: what runs
};

// The options a manifest line may set: render's, each by its long name.
std::vector<std::string> option_columns() {
  CLI::App app;
  RenderOptions options;
  WarpOptions warp;
  add_render_options(app, options, warp, /*with_output=*/true);
  SceneChoice scene;
  add_scene_options(app, scene, /*with_more=*/false);
  std::vector<std::string> names;
  const auto add = [&](const CLI::App& options_of) {
    for (const CLI::Option* option : options_of.get_options()) {
      for (const std::string& name : option->get_lnames())
        if (name != "help") names.push_back(name);
    }
  };
  add(app);
  // The warp options sit in their option group, which CLI11 keeps as a nameless subcommand.
  for (const CLI::App* group : app.get_subcommands({})) add(*group);
  return names;
}

// How many frames `list` names when that does not depend on the motion (every piece has
// both ends); nullopt when it does.
std::optional<long long> frames_named(const FrameList& list) {
  if (list.every_frame()) return std::nullopt;
  long long count = 0;
  for (const FramePiece& piece : list.pieces) {
    if (!piece.first || !piece.last) return std::nullopt;
    // At most 2^30 a piece and in all: the text may name absurd ranges.
    count = std::min(count + std::min((*piece.last - *piece.first) / piece.step + 1, 1LL << 30),
                     1LL << 30);
  }
  return count;
}

// What the checks of read_manifest can say of a line's frames with no %d field in its
// output: they name one file, so the line must render one frame. From the frames cell
// when it says; else the clip is read, and kept as the job's source for the run (a line of
// this kind is a still, so its clip is small: its motion has one frame, or the frames cell
// names one). A clip that cannot be read is left for the run to report, as on every other
// line.
void check_single_file_output(render::RenderJob& job) {
  std::optional<long long> count = frames_named(job.frames.list);
  if (!count) {
    try {
      job.source = std::make_shared<const Clip>(
          read_clip(job.skeleton_path, job.motion_path, job.read_options()));
      count = (long long)job.frames.resolve(job.read_clip().motion).size();
    } catch (const std::exception&) {
      job.source = nullptr;
      return;
    }
  }
  if (*count > 1)
    render::check_output_pattern(job.output_pattern, 1, int(std::min(*count, 1LL << 30)), false);
}

// The first bytes of the one file a line names, enough to tell its kind; nullopt when it
// cannot be read (the run reports that, as on every other line) or is standard input (which
// can be read once, by the run).
std::optional<std::string> start_of_file(const std::string& path) {
  if (path == "-") return std::nullopt;
  struct Enough {};  // the first bytes say it: the rest is not read
  std::string start;
  try {
    read_file(path, [&](std::string_view bytes) {
      start = bytes;
      throw Enough{};
    });
  } catch (const Enough&) {
  } catch (const InputError&) {
    return std::nullopt;
  }
  return start;
}

// The clip's files of a line, as render::RenderJob takes them, from its skeleton and motion
// cells (paths from the manifest's directory): both, or the one file of a line with one cell
// empty, a BVH file or joint positions (with their `chain`). InputError (without
// "manifest:line: ", which the caller adds) otherwise.
std::pair<std::string, std::string> clip_paths(const std::string& skeleton,
                                               const std::string& motion,
                                               const ChainOptions& chain) {
  if (skeleton.empty() && motion.empty())
    throw InputError(
        "no clip: the skeleton and motion cells are empty (give an ASF skeleton and its AMC "
        "motion, or one BVH file or joint positions)");
  if (!skeleton.empty() && !motion.empty()) {
    for (const std::string& path : {skeleton, motion}) {
      if (is_bvh(path, ""))
        throw InputError("a BVH file holds its own motion: give " + quote(path) +
                         " alone, with the other cell empty");
    }
    return {skeleton, motion};
  }
  const std::string& one = skeleton.empty() ? motion : skeleton;
  if (is_bvh(one, "")) return {one, ""};
  const std::optional<std::string> start = start_of_file(one);
  if (!start) return {one, ""};
  if (is_joint_positions(one, *start)) {
    if (!chain.given())
      throw InputError(quote(one) +
                       " holds joint positions: give their chain in a 'chain' column (a preset: " +
                       chain_names() + ") or a 'parents' column, or --chain on the command line");
    return {one, ""};
  }
  const FileKind kind = sniff_file_kind(*start);
  if (kind == FileKind::bvh) return {one, ""};
  const std::string_view name = file_kind_name(kind);
  throw InputError(std::string("the ") + (skeleton.empty() ? "skeleton" : "motion") +
                   " cell is empty, but " + quote(one) + " is " +
                   (name.empty() ? "neither a BVH file nor joint positions" : std::string(name)) +
                   ": only a BVH file or joint positions stand alone (an ASF skeleton goes with "
                   "its AMC motion)");
}

// The files a line writes, as one name for comparing lines: the output's name, with the
// directory's "." and ".." resolved as far as the text goes (a symlinked directory is not).
std::string output_key(const render::RenderJob& job) {
  const std::string& pattern = job.output_pattern;
  const std::string name = has_frame_field(pattern) ? pattern : format_frame_path(pattern, 0);
  return fs::path(name).lexically_normal().string();
}

// The cells reach system calls as C strings: "victim\0.png" would name "victim".
void refuse_nul_cells(const std::string& path, const std::vector<CsvRecord>& records) {
  for (const CsvRecord& record : records) {
    for (const std::string& cell : record.cells) {
      if (cell.find('\0') != std::string::npos)
        fail_at(path, record.line, "a cell holds a NUL byte (" + quote(cell, 40) + ")");
    }
  }
}

// The header row, an option's underscores made dashes (bvh_translation, png_level): every
// column known and named once, the output and a clip column among them.
CsvRecord manifest_header(const std::string& path, const CsvRecord& first,
                          const std::vector<std::string>& options) {
  CsvRecord header = first;
  for (std::string& column : header.cells) std::replace(column.begin(), column.end(), '_', '-');
  std::set<std::string> seen;
  for (const std::string& column : header.cells) {
    if (column.empty()) fail_at(path, header.line, "a column without a name in the header");
    const bool known = column == skeleton_column || column == motion_column ||
                       column == motions_column ||
                       std::find(options.begin(), options.end(), column) != options.end();
    if (!known) {
      std::string all = "skeleton, motion";
      for (const std::string& name : options) all += ", " + name;
      fail_at(path, header.line,
              "unknown column " + quote(column) + " (the columns are " + all + ")");
    }
    if (!seen.insert(column).second)
      fail_at(path, header.line, "column " + quote(column) + " appears twice");
  }
  if (!seen.count(output_column))
    fail_at(path, header.line, "the header has no 'output' column (it is required)");
  if (!seen.count(skeleton_column) && !seen.count(motion_column) && !seen.count(motions_column))
    fail_at(path, header.line,
            "the header has neither a 'skeleton' nor a 'motion' column (a line names an ASF "
            "skeleton and its AMC motion, or one BVH file in either)");
  return header;
}

// A line's cells: its clip's files (paths from the manifest's directory) and its options as
// command-line arguments.
struct LineCells {
  std::string skeleton, motion;
  std::vector<std::string> motions;    // the 'motions' cell's files
  std::vector<std::string> arguments;  // --name=value, in the columns' order
};

LineCells line_cells(const std::string& path, const CsvRecord& header, const CsvRecord& record) {
  const fs::path directory = fs::path(path).parent_path();
  const auto from_manifest = [&](const std::string& cell) {
    return fs::path(cell).is_absolute() || directory.empty() ? cell : (directory / cell).string();
  };
  LineCells line;
  for (std::size_t c = 0; c < header.cells.size(); ++c) {
    const std::string& column = header.cells[c];
    const std::string& cell = record.cells[c];
    if (column == output_column && cell.empty())
      fail_at(path, record.line, "the 'output' cell is empty (it is required)");
    if (column == skeleton_column) {
      if (!cell.empty()) line.skeleton = from_manifest(cell);
    } else if (column == motion_column) {
      if (!cell.empty()) line.motion = from_manifest(cell);
    } else if (column == motions_column) {
      for (const std::string& file : split_list(cell)) line.motions.push_back(from_manifest(file));
    } else if (column == audio_column || column == audio_offset_column) {
      // One per motion, in the 'motions' cell's order.
      for (const std::string& item : split_list(cell))
        line.arguments.push_back("--" + column + "=" +
                                 (column == audio_column ? from_manifest(item) : item));
    } else if (!cell.empty()) {
      // The --name=value form: a value may start with '-' or hold spaces.
      line.arguments.push_back("--" + column + "=" +
                               (column == output_column ? from_manifest(cell) : cell));
    }
  }
  return line;
}

// The line's warp, when it names one, replaces the command line's `warp`.
WarpRequest line_warp(const WarpRequest& warp, const WarpOptions& line_options) {
  WarpRequest choice = warp;
  const WarpRequest own = warp_choice(line_options);
  if (own.requested()) {
    choice.kind = own.kind;
    choice.map = own.map;
    choice.map_file = own.map_file;
    choice.speed = own.speed;
    choice.fps = own.fps;
  }
  if (own.fps_in) choice.fps_in = own.fps_in;
  return choice;
}

// The job of one line, its options parsed over `job` (the command line's) and checked as far
// as they can be without reading its clip. InputError without the line; `output_lines` (an
// output_key's line) tells two lines writing the same files.
BatchJob line_job(int line, LineCells cells, RenderOptions job, const WarpRequest& warp,
                  const SceneChoice& scene, std::map<std::string, int>& output_lines) {
  if (!cells.motions.empty() && (!cells.skeleton.empty() || !cells.motion.empty()))
    throw InputError(
        "a line names its motions in the 'motions' cell or its clip in the skeleton and "
        "motion cells, not both");
  // One motion in the 'motions' cell is a line as any other.
  const std::vector<render::SceneInput> named = pair_motion_files(cells.motions);
  if (named.size() == 1) {
    std::tie(cells.skeleton, cells.motion) =
        std::pair(named[0].skeleton_path, named[0].motion_path);
    cells.motions.clear();
  }
  if (cells.motions.empty())
    std::tie(job.skeleton_path, job.motion_path) =
        clip_paths(cells.skeleton, cells.motion, job.chain);
  BatchJob batch_job{line, make_render_job(job, warp), std::nullopt};
  if (!cells.motions.empty()) batch_job.scene = make_scene_job(cells.motions, scene, batch_job.job);
  // The format and alpha checks on the first frame's name, before any job runs, and a
  // name without a %d field for one frame only (otherwise the %d field is checked when
  // the motion says how many frames there are). A video's options were checked by
  // make_render_job.
  if (!batch_job.job.video()) {
    render::check_output_pattern(batch_job.job.output_pattern, 1, 1,
                                 batch_job.job.clip.transparent);
    // A scene's frames are counted once its motions are read (SceneJob::run checks).
    if (!has_frame_field(batch_job.job.output_pattern) && !batch_job.scene)
      check_single_file_output(batch_job.job);
  }
  // Two lines writing the same files would overwrite each other's, unannounced.
  const auto [earlier, first] = output_lines.emplace(output_key(batch_job.job), line);
  if (!first) {
    throw InputError("output " + quote(batch_job.job.output_pattern) + " is also line " +
                     std::to_string(earlier->second) +
                     "'s: the two jobs would write the same files");
  }
  return batch_job;
}

// Every job of the manifest, each checked as far as it can be without reading its clip
// (but for the first bytes of a line's one file, clip_paths, and a line whose one output
// name must be one frame: check_single_file_output).
// `defaults` and `warp` are the options of batch's command line. InputError
// "manifest:line: what is wrong" at the first bad line.
std::vector<BatchJob> read_manifest(const std::string& path, const RenderOptions& defaults,
                                    const WarpRequest& warp) {
  const std::vector<CsvRecord> records = parse_csv(read_file(path), path);
  if (records.empty())
    fail_at(path, 0,
            "no header row (skeleton,motion,output, or skeleton,output for BVH files, and "
            "options, e.g. size,camera)");
  refuse_nul_cells(path, records);
  const CsvRecord header = manifest_header(path, records.front(), option_columns());
  std::vector<BatchJob> jobs;
  std::map<std::string, int> output_lines;  // output_key -> the line that writes it
  for (std::size_t r = 1; r < records.size(); ++r) {
    const CsvRecord& record = records[r];
    if (record.cells.size() != header.cells.size()) {
      fail_at(path, record.line,
              std::to_string(record.cells.size()) + " cells, but the header has " +
                  std::to_string(header.cells.size()) + " columns");
    }
    RenderOptions job = defaults;
    WarpOptions job_warp;
    CLI::App app;
    app.set_help_flag();
    add_render_options(app, job, job_warp, /*with_output=*/true);
    SceneChoice scene;
    add_scene_options(app, scene, /*with_more=*/false);
    LineCells cells = line_cells(path, header, record);
    try {
      std::reverse(cells.arguments.begin(), cells.arguments.end());  // CLI11 takes them last first
      app.parse(cells.arguments);
    } catch (const CLI::ParseError& e) {
      fail_at(path, record.line, usage_message(app, e));
    }
    try {
      jobs.push_back(line_job(record.line, std::move(cells), job, line_warp(warp, job_warp), scene,
                              output_lines));
    } catch (const InputError& e) {
      fail_at(path, record.line, e.what());
    }
  }
  return jobs;
}

// Jobs in turn rather than in blocks (frames go in blocks, shard.h): neighbouring lines of
// a manifest tend to be alike (one subject's clips, one long take split up), so taking
// every N-th spreads the long ones over the shards; and a line appended to the manifest
// leaves every other job in its shard, so re-submitting resumes. The other shards' clips
// are let go.
std::vector<BatchJob*> jobs_of_shard(std::vector<BatchJob>& all, const Shard& shard) {
  std::vector<BatchJob*> mine;
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (int(k % std::size_t(shard.count)) == shard.index)
      mine.push_back(&all[k]);
    else
      all[k].job.source.reset();
  }
  return mine;
}

// The batch's totals: "kinema: batch: 40 of 41 jobs done, 20315 frames in ...".
void print_batch_summary(const WorkerProgress& done, double elapsed, const std::string& part) {
  const long long frames = done.frames_written;
  std::fprintf(stderr,
               "kinema: batch: %d of %s done, %s in %.1f s, %.1f frames/s, %.1f KB/frame%s\n",
               done.jobs - done.jobs_failed, counted(done.jobs, "job").c_str(),
               counted(frames, "frame").c_str(), elapsed, frames / std::max(elapsed, 1e-9),
               double(done.bytes_written) / 1000.0 / std::max(frames, 1LL), part.c_str());
}

// What follows the totals: the failures, the shard, the frames skipped, the workers.
std::string summary_part(const WorkerProgress& done, const RunOptions& options, const Shard& shard,
                         int workers) {
  std::string part;
  if (done.jobs_failed) part += ", " + std::to_string(done.jobs_failed) + " failed";
  if (!options.shard.empty())
    part += ", shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count);
  if (done.skipped) part += ", skipped " + counted(done.skipped, "frame") + " that existed";
  if (workers > 1) part += ", " + std::to_string(workers) + " workers (--jobs)";
  return part;
}

// Runs a shard's jobs one after another and says how each went: a progress line on a
// terminal, a line per job, the totals at the end; in a worker of a --jobs run, its counts
// to the parent instead (workers.h). One renderer, so one OpenGL context, for
// every job: its framebuffers are made again only when the size changes. A context per
// job, or a process per job, costs more (bench/RESULTS.md, "kinema batch: one renderer").
class BatchRunner {
 public:
  BatchRunner(const std::string& manifest_path, const RunOptions& options, int job_count,
              bool worker)
      : manifest_(escape_for_terminal(manifest_path)),
        options_(options),
        job_count_(job_count),
        progress_(!options.quiet && ::isatty(STDERR_FILENO)),
        worker_(worker) {}

  // Job `j` (from 0); a failure is printed and counted, and the next job starts afresh.
  void run(BatchJob& job, int j) {
    const render::JobRun run = job_run(j);
    try {
      const render::JobSummary summary =
          job.scene ? job.scene->run(renderer_, run) : job.job.run(renderer_, run);
      frames_before_ += summary.frames_written;
      bytes_ += summary.bytes_written;
      skipped_ += summary.skipped;
      ++done_;
      if (!options_.quiet || worker_) print_done(job, summary);
    } catch (const std::exception& e) {
      // Anything one job's input or output can do to it.
      const auto* input_error = dynamic_cast<const InputError*>(&e);
      const std::string message = input_error ? message_naming_option(*input_error) : e.what();
      say("kinema: " + manifest_ + ":" + std::to_string(job.line) +
              ": job failed: " + escape_for_terminal(with_option_hint(message)),
          /*always=*/true);
      ++failed_;
      ++done_;
    }
    if (worker_) report_worker_progress(totals(0), /*last=*/true);
  }

  // The totals, unless quiet; `shard` named when the run was sharded.
  void finish(const Shard& shard) {
    clear_progress();
    if (options_.quiet) return;
    const WorkerProgress done = totals(0);
    print_batch_summary(done, seconds_since(started_), summary_part(done, options_, shard, 1));
  }

  int failed() const { return failed_; }

 private:
  using Clock = std::chrono::steady_clock;

  void clear_progress() const {
    if (progress_) std::fprintf(stderr, "\r%*s\r", 72, "");
  }

  render::JobRun job_run(int j) {
    render::JobRun run;
    run.warn = [](const std::string& warning) { print_warnings({warning}); };
    run.gl = to_gl_backend(options_.gl);
    run.threads = options_.threads;
    run.started = [this](int frames_to_render) { job_frames_ = frames_to_render; };
    if (progress_ || worker_) {
      run.progress = [this, j](const render::SequenceProgress& now) {
        if (worker_) report_worker_progress(totals(now.frames_written, now.bytes_written));
        if (progress_) report(j, now);
      };
    }
    return run;
  }

  // The jobs finished, and their frames and bytes with those of the job under way.
  WorkerProgress totals(long long frames_now, long long bytes_now = 0) const {
    WorkerProgress p;
    p.frames_written = frames_before_ + frames_now;
    p.bytes_written = bytes_ + bytes_now;
    p.skipped = skipped_;
    p.jobs = job_count_;
    p.jobs_done = done_;
    p.jobs_failed = failed_;
    return p;
  }

  // The progress line, at most four times a second.
  void report(int j, const render::SequenceProgress& now) {
    if (seconds_since(last_report_) <= 0.25) return;
    last_report_ = Clock::now();
    const long long frames = frames_before_ + now.frames_written;
    std::fprintf(stderr, "\rkinema: job %d/%d  frame %d/%d  %s  %.1f frames/s   ", j + 1,
                 job_count_, now.frames_written, job_frames_, counted(frames, "frame").c_str(),
                 frames / std::max(seconds_since(started_), 1e-9));
    std::fflush(stderr);
  }

  void print_done(const BatchJob& job, const render::JobSummary& summary) const {
    const std::string part = job.job.skip_existing
                                 ? ", skipped " + std::to_string(summary.skipped) + " that existed"
                                 : "";
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.1f", summary.seconds);
    say("kinema: " + manifest_ + ":" + std::to_string(job.line) + ": wrote " +
            counted(summary.frames_written, "frame") + " (" + std::to_string(job.job.clip.width) +
            "x" + std::to_string(job.job.clip.height) + ") to " +
            escape_for_terminal(job.job.output_pattern) + " in " + seconds + " s" + part,
        /*always=*/false);
  }

  // A line of the run's output: a worker's to its parent, which prints it as it comes.
  void say(const std::string& line, bool always) const {
    if (worker_ && report_worker_line(line, always)) return;
    clear_progress();
    std::fprintf(stderr, "%s\n", line.c_str());
  }

  const std::string manifest_;
  const RunOptions& options_;
  const int job_count_;
  const bool progress_;
  const bool worker_;
  const Clock::time_point started_ = Clock::now();
  Clock::time_point last_report_ = started_;
  long long frames_before_ = 0, bytes_ = 0, skipped_ = 0;  // of the jobs finished
  int failed_ = 0, done_ = 0, job_frames_ = 0;
  std::unique_ptr<render::Renderer> renderer_;
};

// The parent of a --jobs run: the workers' progress on one line and the batch's totals.
// Each job's own line and failure are the workers' (their messages, at the end).
void run_batch_workers(const RunOptions& options, const Shard& shard, int jobs) {
  const bool show = !options.quiet && ::isatty(STDERR_FILENO);
  const auto started = std::chrono::steady_clock::now();
  auto last_report = started;
  const WorkersRun run =
      run_as_workers(options, WorkerSplit::in_turn, jobs, [&](const WorkerProgress& now) {
        if (!show || seconds_since(last_report) <= 0.25) return;
        last_report = std::chrono::steady_clock::now();
        std::fprintf(stderr, "\rkinema: %d of %s done  %s  %.1f frames/s   ", now.jobs_done,
                     counted(now.jobs, "job").c_str(), counted(now.frames_written, "frame").c_str(),
                     now.frames_written / std::max(seconds_since(started), 1e-9));
        std::fflush(stderr);
      });
  if (options.quiet || run.stopped) return;
  print_batch_summary(run.done, run.seconds, summary_part(run.done, options, shard, jobs));
}

}  // namespace

void add_batch_command(CLI::App& app) {
  struct Options {
    std::string manifest_path;
    RenderOptions defaults;
    WarpOptions warp;
    RunOptions run;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "batch",
      "Render every job of a manifest: CSV with a header row, columns skeleton,motion,output "
      "and any render option by its long name (size,camera,frames,speed,label,...). A line "
      "names an ASF skeleton and its AMC motion, or one BVH file or joint positions (.npy, "
      "positions CSV; their chain in a chain or parents column) in the skeleton or the "
      "motion cell with the other empty (a manifest of such files alone may have no motion "
      "column); relative paths from the manifest's directory. The options below are every "
      "job's defaults");
  cmd->add_option("MANIFEST", o->manifest_path, "The jobs (.csv)")->required();
  add_render_options(*cmd, o->defaults, o->warp, /*with_output=*/false);
  add_lenient_flag(*cmd);  // how every job's motion is read; not a manifest column
  add_run_options(*cmd, o->run,
                  "Run only shard I of N (from 0) of the jobs: job k (from 0, in manifest order) "
                  "goes to shard k mod N");

  cmd->callback([o] {
    // The whole manifest is checked before the first job runs: a typing error on line 900
    // fails now, not after hours of rendering.
    const bool worker = take_worker_assignment(o->run);
    const Shard shard = resolve_shard(o->run.shard, o->run.shard_count);
    const int jobs = resolve_jobs(o->run);
    std::vector<BatchJob> all = read_manifest(o->manifest_path, o->defaults, warp_choice(o->warp));
    if (!worker && jobs > 1) return run_batch_workers(o->run, shard, jobs);
    const std::vector<BatchJob*> mine = jobs_of_shard(all, shard);
    const int job_count = int(mine.size());
    jobs_total = job_count;
    BatchRunner runner(o->manifest_path, o->run, job_count, worker);
    for (int j = 0; j < job_count; ++j) {
      runner.run(*mine[std::size_t(j)], j);
      ++jobs_finished;
    }
    runner.finish(shard);
    if (runner.failed()) exit_status = 1;
  });
}

}  // namespace kinema::cli
