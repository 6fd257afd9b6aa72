// `gazeflow batch`: many session directories in one process and one graph (on Vulkan, the
// kernel jobs of concurrent sessions batched into shared dispatches), outputs in
// ROOT/<session name>/.
#include <algorithm>
#include <cstdio>
#include <string>

#include "host/cli/args.h"
#include "host/cli/command.h"
#include "host/run/output_names.h"
#include "host/run/interrupt.h"
#include "host/run/session_runner.h"

namespace gazeflow::cli {
namespace {

const char* const kUsage =
    "usage: gazeflow batch SESSION... -o ROOT [options]\n"
    "\n"
    "Runs `gazeflow run` on every SESSION in one process and one flow graph. On Vulkan the\n"
    "NCC kernel requests of sessions running at the same time share kernel dispatches; on\n"
    "the CPU each session has kernels of its own (docs/graph.md). Each session\n"
    "writes ROOT/<its directory name>/poses.csv, events.csv and summary.json (clashing\n"
    "names get a -2, -3, ... suffix). Prints one line per session at the end.\n"
    "\n"
    "options:\n"
    "  -o, --out ROOT         output root, created if missing (required)\n"
    "  -j N                   sessions running at the same time (default: all, at most\n"
    "                         twice the CPU cores and at least 4)\n"
    "  --backend B            NCC kernel backend: auto (default), vulkan or cpu\n"
    "  --pose P               pose solver inside RANSAC: lm (default) or posit\n"
    "  --max-frames N         process at most N frames per session\n"
    "  --seed N               RANSAC / model-fit random seed (default 1)\n"
    "  --in-flight N          frames read ahead of tracking per session (default 4)\n"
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
    "  --allow-gaps           frames missing in the session's folders (in one camera or\n"
    "                         both) get rows with success 0 instead of being an error\n"
    "  --verbose              let OpenCV and the image codecs log to stderr\n"
    "\n"
    "exit codes: the worst over the sessions, bad input (1) > no face (3) > ok (0); 2 for\n"
    "a usage error; 130 / 143 when stopped by SIGINT / SIGTERM (every running session writes\n"
    "its summary, marked interrupted). Per session as for `gazeflow run`:\n"
    "  0  ok\n"
    "  1  bad input: unreadable session, bad rig.yml, frame read error, unwritable output\n"
    "  2  usage error\n"
    "  3  the session ended without ever finding a face (summary.json has init_frame -1)\n";

int run_batch(int argc, char** argv) {
  std::set<std::string> names{"o", "out", "j"};
  for (const auto& n : run_option_names()) names.insert(n);
  std::set<std::string> flags(run_flag_names().begin(), run_flag_names().end());
  Args args(names, flags);
  if (!args.parse(argc, argv)) {
    std::fprintf(stderr, "gazeflow batch: %s (see --help)\n", args.error().c_str());
    return kExitUsage;
  }
  if (args.help()) {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  const auto root = args.has("out") ? args.get("out") : args.get("o");
  if (args.positional().empty() || !root || root->empty()) {
    std::fprintf(stderr, "gazeflow batch: needs SESSION... and -o ROOT (see --help)\n");
    return kExitUsage;
  }
  RunOptions options;
  if (Status s = parse_run_options([&](const std::string& k) { return args.get(k); }, &options);
      !s.ok()) {
    std::fprintf(stderr, "gazeflow batch: %s\n", s.message().c_str());
    return kExitUsage;
  }
  // Read before any work starts, so a bad timeline fails at once (it names FILE:LINE).
  if (Status s = load_run_tasks(&options); !s.ok()) {
    std::fprintf(stderr, "gazeflow batch: %s\n", s.message().c_str());
    return kExitBadInput;
  }

  KernelSet kernels;
  if (Status s = make_kernel_set(KernelSetOptions::of(options.backend), &kernels); !s.ok()) {
    std::fprintf(stderr, "gazeflow batch: %s\n", s.message().c_str());
    return kExitBadInput;
  }
  std::fprintf(stderr, "gazeflow: %s\n", kernels.log.c_str());

  const std::vector<std::string>& sessions = args.positional();
  const std::vector<std::string> out_names = unique_output_names(sessions);
  std::vector<SessionJob> jobs;
  for (size_t i = 0; i < sessions.size(); ++i)
    jobs.push_back({sessions[i], *root + "/" + out_names[i]});

  install_interrupt_handlers();
  ProgressLine progress(stderr, ProgressLine::stderr_is_tty());
  std::vector<SessionReport> reports;
  BatchStats batch;
  const Status s = run_sessions(jobs, options, kernels, &progress, &reports, &batch);
  if (!s.ok()) std::fprintf(stderr, "gazeflow batch: %s\n", s.message().c_str());

  size_t width = 7;
  for (const auto& n : out_names) width = std::max(width, n.size());
  std::printf("%-*s  exit  frames    pose  init    fps  note\n", static_cast<int>(width), "session");
  int code = s.ok() ? kExitOk : kExitBadInput;
  for (size_t i = 0; i < reports.size(); ++i) {
    const SessionReport& r = reports[i];
    const RunSummary& m = r.summary;
    if (r.summary_written)
      std::printf("%-*s  %4d  %6d  %6d  %4d  %5.1f  %s\n", static_cast<int>(width),
                  out_names[i].c_str(), r.exit_code, m.frames, m.frames_with_pose, m.init_frame,
                  m.fps, r.message.c_str());
    else
      std::printf("%-*s  %4d  %6s  %6s  %4s  %5s  %s\n", static_cast<int>(width),
                  out_names[i].c_str(), r.exit_code, "-", "-", "-", "-", r.message.c_str());
    code = worse_exit(code, r.exit_code);
  }
  if (batch.requests > 0)
    std::fprintf(stderr, "gazeflow batch: %lld kernel requests in %lld dispatches (at most %d per dispatch)\n",
                 static_cast<long long>(batch.requests), static_cast<long long>(batch.dispatches),
                 batch.max_requests);
  else if (kernels.make_session_ncc)
    std::fprintf(stderr, "gazeflow batch: each session called kernels of its own (%s backend)\n",
                 std::string(backend_name(kernels.backend)).c_str());
  return code;
}

}  // namespace

GAZEFLOW_COMMAND(batch, "batch", "run many sessions in one process and one flow graph",
                 run_batch);

}  // namespace gazeflow::cli
