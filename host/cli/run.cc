// `gazeflow run`: one session directory through the session graph -> OUT/poses.csv and
// OUT/events.csv (row by row) and OUT/summary.json (docs/graph.md, docs/formats.md).
#include <cstdio>
#include <string>

#include "host/cli/args.h"
#include "host/cli/command.h"
#include "host/io/path_safety.h"
#include "host/run/interrupt.h"
#include "host/run/session_runner.h"

namespace gazeflow::cli {
namespace {

const char* const kUsage =
    "usage: gazeflow run SESSION -o OUT [options]\n"
    "\n"
    "Tracks the head pose through a session directory (rig.yml + left/right frames or\n"
    "videos, see docs/formats.md). Writes OUT/poses.csv one row per frame as frames complete and\n"
    "OUT/summary.json at the end (init_frame, frame counts, tracker statistics, backend,\n"
    "timings). With the gaze stage (default) also OUT/events.csv, the distraction events\n"
    "as they complete, and the keys statistics and gaze in summary.json (docs/formats.md).\n"
    "A progress line is shown on stderr when it is a terminal.\n"
    "\n"
    "options:\n"
    "  -o, --out OUT          output directory, created if missing (required)\n"
    "  --backend B            NCC kernel backend: auto (default), vulkan or cpu\n"
    "  --pose P               pose solver inside RANSAC: lm (default) or posit\n"
    "  --max-frames N         process at most N frames\n"
    "  --seed N               RANSAC / model-fit random seed (default 1)\n"
    "  --in-flight N          frames read ahead of tracking (default 4)\n"
    "  --reregister R         texture re-registering (§5.2): mixed (default; the thesis'\n"
    "                         mixed camera views) or step (a texture every 10 deg of view)\n"
    "  --extension on|off     model extension on the exposed side (§5.4.1, default on)\n"
    "  --gaze on|off          eyes, gaze, fixation zones and distraction analytics (ch. 6,\n"
    "                         default on); off: no events.csv, no statistics/gaze keys in\n"
    "                         summary.json\n"
    "  --tasks FILE           task timeline CSV (label,start_s,end_s,zone; docs/analytics.md)\n"
    "                         for the per-task statistics; a bad file is an error (exit 1)\n"
    "  --ba on|off            bundle adjustment of the model off the frame path (§5.4.2,\n"
    "                         default on)\n"
    "  --export openface      also OUT/openface.csv: the rows in OpenFace 2.x's columns and\n"
    "                         conventions, for OpenFace users' scripts (docs/openface.md)\n"
    "  --allow-gaps           frames missing in the session's folders (in one camera or\n"
    "                         both) get rows with success 0 instead of being an error\n"
    "  --verbose              let OpenCV and the image codecs log to stderr\n"
    "\n"
    "exit codes:\n"
    "  0  ok\n"
    "  1  bad input: unreadable session, bad rig.yml, frame read error, unwritable output\n"
    "     (one-line error naming the file; rows already written are kept)\n"
    "  2  usage error\n"
    "  3  the session ended without ever finding a face (summary.json has init_frame -1)\n"
    "  130, 143  stopped by SIGINT / SIGTERM: the frames in flight finish, summary.json says\n"
    "     \"interrupted\" (a second signal stops at once)\n"
    "\n"
    "OUT is written as a transaction (docs/guarantees.md): an earlier run's outputs are removed\n"
    "first, rows are written whole, and summary.json comes last; `gazeflow eval` refuses an\n"
    "OUT without a complete summary.\n";

int run_run(int argc, char** argv) {
  std::set<std::string> names{"o", "out"};
  for (const auto& n : run_option_names()) names.insert(n);
  std::set<std::string> flags(run_flag_names().begin(), run_flag_names().end());
  Args args(names, flags);
  if (!args.parse(argc, argv)) {
    std::fprintf(stderr, "gazeflow run: %s (see --help)\n", args.error().c_str());
    return kExitUsage;
  }
  if (args.help()) {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  const auto out = args.has("out") ? args.get("out") : args.get("o");
  if (args.positional().size() != 1 || !out || out->empty()) {
    std::fprintf(stderr, "gazeflow run: needs one SESSION and -o OUT (see --help)\n");
    return kExitUsage;
  }
  RunOptions options;
  if (Status s = parse_run_options([&](const std::string& k) { return args.get(k); }, &options);
      !s.ok()) {
    std::fprintf(stderr, "gazeflow run: %s\n", s.message().c_str());
    return kExitUsage;
  }
  // OUT apart from everything the run reads: writing there must never replace an input.
  std::vector<std::string> inputs{args.positional()[0]};
  if (!options.tasks_file.empty()) inputs.push_back(options.tasks_file);
  if (Status s = check_output_apart(*out, "-o", inputs, "the input"); !s.ok()) {
    std::fprintf(stderr, "gazeflow run: %s\n", s.message().c_str());
    return kExitUsage;
  }
  // Read before any work starts, so a bad timeline fails at once (it names FILE:LINE).
  if (Status s = load_run_tasks(&options); !s.ok()) {
    std::fprintf(stderr, "gazeflow run: %s\n", s.message().c_str());
    return kExitBadInput;
  }

  KernelSet kernels;
  if (Status s = make_kernel_set(KernelSetOptions::of(options.backend), &kernels); !s.ok()) {
    std::fprintf(stderr, "gazeflow run: %s\n", s.message().c_str());
    return kExitBadInput;
  }
  std::fprintf(stderr, "gazeflow: %s\n", kernels.log.c_str());

  install_interrupt_handlers();
  ProgressLine progress(stderr, ProgressLine::stderr_is_tty());
  std::vector<SessionReport> reports;
  const Status s = run_sessions({{args.positional()[0], *out}}, options, kernels, &progress,
                                &reports);
  if (!s.ok()) {
    std::fprintf(stderr, "gazeflow run: %s\n", s.message().c_str());
    return kExitBadInput;
  }
  const SessionReport& r = reports.front();
  if (r.exit_code != kExitOk) std::fprintf(stderr, "gazeflow run: %s\n", r.message.c_str());
  if (r.summary_written) {
    const RunSummary& m = r.summary;
    std::printf("%s: %d frames, %d with pose, init_frame %d, %.1f fps -> %s\n",
                r.session_dir.c_str(), m.frames, m.frames_with_pose, m.init_frame, m.fps,
                r.out_dir.c_str());
  }
  return r.exit_code;
}

}  // namespace

GAZEFLOW_COMMAND(run, "run", "track the head pose through a session -> poses.csv, summary.json",
                 run_run);

}  // namespace gazeflow::cli
