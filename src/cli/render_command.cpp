// kinema render: a skeleton and a motion to one image per frame, with no display.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "gl_option.h"
#include "interrupt.h"
#include "kinema/base/error.h"
#include "kinema/base/text.h"
#include "kinema/render/scene_job.h"
#include "kinema/render/sequence.h"
#include "kinema/render/video.h"
#include "render_options.h"
#include "still_options.h"
#include "validators.h"

namespace kinema::cli {
namespace {

// What `kinema render` was asked for: one job, and how to run it.
struct Options {
  RenderOptions job;
  WarpOptions warp;
  RunOptions run;
  SceneChoice scene;
  bool still = false;
  StillRequest still_choice;  // --style, --poses, --every
};

// The options `kinema still` has (and --still, and --transparent for its --background none):
// what `render --still` takes.
std::vector<std::string> still_option_names() {
  CLI::App app;
  StillRequest request;
  add_still_options(app, request);
  std::vector<std::string> names{"--still",  "--transparent", "--help",
                                 "SKELETON", "MOTION",        "MORE"};
  for (const CLI::Option* option : app.get_options()) names.push_back(option->get_name());
  return names;
}

// A command's options, those of its option groups (nameless subcommands to CLI11) too.
std::vector<const CLI::Option*> every_option(const CLI::App& cmd) {
  std::vector<const CLI::Option*> options = cmd.get_options();
  for (const CLI::App* group : cmd.get_subcommands({}))
    if (group->get_name().empty()) {
      const std::vector<const CLI::Option*> more = every_option(*group);
      options.insert(options.end(), more.begin(), more.end());
    }
  return options;
}

// `kinema render --still`: the still `kinema still` makes of the same options, through the
// same job. Only `kinema still`'s options go with it, so that the two cannot differ.
void render_still(const CLI::App& cmd, const Options& o) {
  const std::vector<std::string> allowed = still_option_names();
  for (const CLI::Option* option : every_option(cmd)) {
    const std::string name = option->get_name();
    if (option->count() > 0 && std::find(allowed.begin(), allowed.end(), name) == allowed.end())
      throw UsageError(name +
                       " does not go with --still, which takes what `kinema still` takes "
                       "(kinema still --help)");
  }
  if (cmd.count("--output") == 0) throw UsageError("--still: give the picture's file with -o");
  StillRequest still = o.still_choice;
  still.files = {o.job.skeleton_path};
  if (!o.job.motion_path.empty()) still.files.push_back(o.job.motion_path);
  still.files.insert(still.files.end(), o.scene.more.begin(), o.scene.more.end());
  still.output_path = o.job.output_pattern;
  if (cmd.count("--size")) still.size = o.job.size;
  still.frames = o.job.frames;
  still.trail = o.job.trail;
  still.names = o.scene.names;
  still.view = o.job.view;
  if (o.job.transparent)
    still.background = "none";
  else if (cmd.count("--background"))
    still.background = o.job.background;
  still.up = o.job.up;
  still.azimuth = o.job.azimuth;
  still.elevation = o.job.elevation;
  still.bone_radius = o.job.bone_radius;
  still.label = o.job.label;
  still.no_ground = o.job.no_ground;
  still.bvh_translation = o.job.bvh_translation;
  still.chain = o.job.chain;
  still.gl = o.run.gl;
  run_still(still);
}

// What a video run wrote (or that it skipped the video that was there).
void print_video_summary(const render::VideoOptions& video, const render::RenderJob& job,
                         const render::JobSummary& summary) {
  const int done = summary.frames_written;
  if (summary.skipped) {
    std::fprintf(stderr, "kinema: %s exists; skipped it (--skip-existing)\n",
                 escape_for_terminal(video.path).c_str());
    return;
  }
  const double rate = video.frames_per_second;
  std::fprintf(stderr,
               "kinema: wrote %s (%s, %dx%d, %s at %g frames/s, %.3f s) in %.1f s, %.1f "
               "frames/s, %.1f KB\n",
               escape_for_terminal(video.path).c_str(), render::video_format_name(video.format),
               job.clip.width, job.clip.height, counted(done, "frame").c_str(), rate, done / rate,
               summary.seconds, done / std::max(summary.seconds, 1e-9),
               double(summary.bytes_written) / 1000.0);
}

// What a run of frames wrote; `shard` named when the run was sharded.
void print_frames_summary(const render::RenderJob& job, const render::JobSummary& summary,
                          const std::optional<Shard>& shard, int workers = 1) {
  const int done = summary.frames_written;
  const double elapsed = summary.seconds;
  std::string part;
  if (shard) part += ", shard " + std::to_string(shard->index) + "/" + std::to_string(shard->count);
  if (workers > 1) part += ", " + std::to_string(workers) + " workers (--jobs)";
  if (job.skip_existing) part += ", skipped " + std::to_string(summary.skipped) + " that existed";
  std::fprintf(stderr,
               "kinema: wrote %s (%dx%d) to %s in %.1f s, %.1f frames/s, "
               "%.1f KB/frame%s\n",
               counted(done, "frame").c_str(), job.clip.width, job.clip.height,
               escape_for_terminal(job.output_pattern).c_str(), elapsed,
               done / std::max(elapsed, 1e-9),
               double(summary.bytes_written) / 1000.0 / std::max(done, 1), part.c_str());
}

// The progress line on a terminal (frames done, the rate, the time left), and the counts
// the interrupt handler reports (interrupt.h).
struct ProgressLine {
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_report = started;
  int todo = 0;
};

// The progress line, at most every 0.25 s.
void show_progress(ProgressLine& line, int done) {
  if (seconds_since(line.last_report) <= 0.25) return;
  line.last_report = std::chrono::steady_clock::now();
  const double rate = done / std::max(seconds_since(line.started), 1e-9);
  std::fprintf(stderr, "\rkinema: frame %d/%d  %.1f frames/s  %s left   ", done, line.todo, rate,
               rate > 0 ? clock_text((line.todo - done) / rate).c_str() : "?:??");
  std::fflush(stderr);
}

// A worker of a --jobs run reports to the parent what one process shows.
void watch_progress(render::JobRun& run, ProgressLine& line, bool show, bool video, bool worker) {
  run.started = [&line, worker](int frames_to_render) {
    line.todo = frames_to_render;
    frames_total = frames_to_render;
    line.started = line.last_report = std::chrono::steady_clock::now();
    if (worker) report_worker_progress({frames_to_render, 0, 0, 0});
  };
  if (video) video_frames_encoded = 0;
  if (!show && !video && !worker) return;
  run.progress = [&line, show, video, worker](const render::SequenceProgress& now) {
    if (video) video_frames_encoded = now.frames_written;
    if (worker) report_worker_progress({line.todo, now.frames_written, now.bytes_written, 0});
    if (show) show_progress(line, now.frames_written);
  };
}

// The parent of a --jobs run: the workers' progress on one line, and one process's summary
// of the frames they wrote.
void run_render_workers(const RunOptions& options, const render::RenderJob& job, int jobs) {
  const bool show = !options.quiet && ::isatty(STDERR_FILENO);
  ProgressLine line;
  const WorkersRun run =
      run_as_workers(options, WorkerSplit::blocks, jobs, [&](const WorkerProgress& now) {
        line.todo = now.frames_to_render;
        if (show) show_progress(line, now.frames_written);
      });
  if (run.status != 0 || options.quiet) return;
  render::JobSummary summary;
  summary.frames_written = int(run.done.frames_written);
  summary.bytes_written = run.done.bytes_written;
  summary.skipped = int(run.done.skipped);
  summary.seconds = run.seconds;
  print_frames_summary(job, summary,
                       options.shard.empty()
                           ? std::nullopt
                           : std::optional(resolve_shard(options.shard, options.shard_count)),
                       jobs);
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Render a motion to one image per frame (OpenGL in software, no display needed)");
  add_clip_arguments(*cmd, o->job.skeleton_path, o->job.motion_path);
  add_scene_options(*cmd, o->scene);
  add_render_options(*cmd, o->job, o->warp, /*with_output=*/true);
  add_run_options(*cmd, o->run,
                  "Render only shard I of N (from 0) of the frames: a contiguous block of the "
                  "--frames list, the same pixels as in a single run");
  CLI::Option_group* still = cmd->add_option_group(
      "Still",
      "--still: one picture of the whole motion, as `kinema still` makes it (the same job and "
      "bytes). It takes what `kinema still` takes and no other option: the motions, -o, "
      "--size (default 1200x400, 300 high a row for more motions), --frames, --trail, "
      "--label, --names, --background (--transparent for none), --view, --azimuth, "
      "--elevation, --bone-radius, --up, --no-ground, the reading options, --gl, and these");
  still->add_flag("--still", o->still, "One picture of the whole motion instead of frames");
  add_still_choice_options(*cmd, o->still_choice, still);
  cmd->callback([cmd, o] {
    if (o->still) return render_still(*cmd, *o);
    for (const char* name : {"--style", "--poses", "--every"})
      if (cmd->count(name)) throw UsageError(std::string(name) + " goes with --still");
    const bool worker = take_worker_assignment(o->run);
    const render::RenderJob job = make_render_job(o->job, warp_choice(o->warp));
    const std::optional<render::SceneJob> scene =
        make_scene_job(o->job.skeleton_path, o->job.motion_path, o->scene, job);
    const std::optional<render::VideoOptions> video = job.video();
    const int jobs = resolve_jobs(o->run);
    if (!worker && jobs > 1 && !video) return run_render_workers(o->run, job, jobs);
    render::JobRun run;
    run.warn = [](const std::string& warning) { print_warnings({warning}); };
    run.gl = to_gl_backend(o->run.gl);
    run.shard = resolve_shard(o->run.shard, o->run.shard_count);
    run.threads = o->run.threads;

    const bool progress = !o->run.quiet && ::isatty(STDERR_FILENO);
    ProgressLine line;
    watch_progress(run, line, progress, video.has_value(), worker);
    std::unique_ptr<render::Renderer> renderer;
    render::JobSummary summary;
    try {
      summary = scene ? scene->run(renderer, run) : job.run(renderer, run);
    } catch (const InputError& e) {
      rethrow_naming_option(e);
    }
    if (progress) std::fprintf(stderr, "\r%*s\r", 60, "");
    if (worker) {
      report_worker_progress({summary.frames_to_render, summary.frames_written,
                              summary.bytes_written, summary.skipped},
                             /*last=*/true);
    }
    if (!o->run.quiet && video) {
      print_video_summary(*video, job, summary);
    } else if (!o->run.quiet) {
      print_frames_summary(job, summary,
                           o->run.shard.empty() ? std::nullopt : std::optional(run.shard));
    }
  });
}

}  // namespace kinema::cli
