// `gazeflow demo`: the built-in default job. Renders a simulator session with ground truth,
// runs the pose pipeline on it (as `gazeflow run` does), prints the evaluator's table and the
// gaze scores and distraction summary of the run, and writes the run's HTML report.
#include <cstdio>
#include <filesystem>

#include "host/cli/args.h"
#include "host/cli/command.h"
#include "host/eval/eval_output.h"
#include "host/eval/evaluator.h"
#include "host/report/write_report.h"
#include "host/run/distraction_summary.h"
#include "host/run/session_runner.h"
#include "host/sim/simulator.h"

namespace gazeflow::cli {
namespace {

const char* const kUsage =
    "usage: gazeflow demo [--dir DIR] [--scenario NAME] [--seconds S] [--seed N]\n"
    "                     [--backend auto|vulkan|cpu] [--pose lm|posit]\n"
    "\n"
    "Renders a simulated stereo session (default: 10 s of `driving`) into DIR/session,\n"
    "tracks it into DIR/out (poses.csv, summary.json) and scores it against the ground\n"
    "truth (DIR/out/eval.json), printing the thesis' Table 7.1 layout, then the zone accuracy,\n"
    "the gaze error and a summary of the distraction statistics; the plots are in\n"
    "DIR/out/report.html (`gazeflow report`). DIR defaults to ./gazeflow-demo.\n"
    "Scenarios (full lengths; the demo renders --seconds of them):\n"
    "yaw_sweep (12 s), pitch_roll (12 s), driving (30 s), night (30 s), fast (10 s),\n"
    "talking (30 s), pitch_wide (15 s), sweep_repeat (30 s), drowsy (30 s).\n";

int run_demo(int argc, char** argv) {
  Args args({"dir", "scenario", "seconds", "seed", "backend", "pose"}, {});
  if (!args.parse(argc, argv)) {
    std::fprintf(stderr, "gazeflow demo: %s (see --help)\n", args.error().c_str());
    return kExitUsage;
  }
  if (args.help()) {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  SimOptions sim;
  sim.scenario = args.get_or("scenario", "driving");
  sim.seconds = 10;
  int seed = 1;
  if (!args.get_double("seconds", &sim.seconds) || !args.get_int("seed", &seed)) {
    std::fprintf(stderr, "gazeflow demo: %s\n", args.error().c_str());
    return kExitUsage;
  }
  sim.seed = static_cast<uint32_t>(seed);
  if (Status s = sim.Check(); !s.ok()) {
    std::fprintf(stderr, "gazeflow demo: %s\n", s.message().c_str());
    return kExitUsage;
  }
  RunOptions run;
  if (Status s = parse_run_options([&](const std::string& k) { return args.get(k); }, &run); !s.ok()) {
    std::fprintf(stderr, "gazeflow demo: %s\n", s.message().c_str());
    return kExitUsage;
  }
  const std::filesystem::path dir = args.get_or("dir", "gazeflow-demo");
  const std::string session = (dir / "session").string(), out = (dir / "out").string();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    std::fprintf(stderr, "gazeflow demo: %s: %s\n", dir.c_str(), ec.message().c_str());
    return kExitBadInput;
  }

  const bool tty = ProgressLine::stderr_is_tty();
  std::fprintf(stderr, "gazeflow demo: rendering %.0f s of '%s' into %s\n", sim.seconds,
               sim.scenario.c_str(), session.c_str());
  Status s = render_session(sim, session, [&](int f, int n) {
    if (tty && (f % 10 == 0 || f + 1 == n)) std::fprintf(stderr, "\r  frame %d/%d", f + 1, n);
  });
  if (tty) std::fprintf(stderr, "\n");
  if (!s.ok()) {
    std::fprintf(stderr, "gazeflow demo: %s\n", s.message().c_str());
    return kExitBadInput;
  }

  KernelSet kernels;
  if (Status k = make_kernel_set(KernelSetOptions::of(run.backend), &kernels); !k.ok()) {
    std::fprintf(stderr, "gazeflow demo: %s\n", k.message().c_str());
    return kExitBadInput;
  }
  std::fprintf(stderr, "gazeflow: %s\n", kernels.log.c_str());
  ProgressLine progress(stderr, tty);
  std::vector<SessionReport> reports;
  s = run_sessions({{session, out, ""}}, run, kernels, &progress, &reports);
  if (!s.ok() || reports.empty()) {
    std::fprintf(stderr, "gazeflow demo: %s\n", s.message().c_str());
    return kExitBadInput;
  }
  const SessionReport& r = reports.front();
  if (r.exit_code != kExitOk) {
    std::fprintf(stderr, "gazeflow demo: %s\n", r.message.c_str());
    return r.exit_code;
  }
  std::printf("tracked %d frames (%d with a pose) at %.1f fps with the %s backend -> %s\n",
              r.summary.frames, r.summary.frames_with_pose, r.summary.fps,
              backend_name(kernels.backend).data(), out.c_str());

  EvalReport report;
  if (Status e = evaluate(session, out, &report); !e.ok()) {
    std::fprintf(stderr, "gazeflow demo: %s\n", e.message().c_str());
    return kExitBadInput;
  }
  std::fputs(format_eval_table(report).c_str(), stdout);
  std::printf("scores written to %s/eval.json\n", out.c_str());
  // The chapter 6 outputs in brief: the full numbers are in eval.json and summary.json.
  if (report.zones.available && report.zones.frames > 0)
    std::printf("zone accuracy (eyes open): %.1f%% of %d frames\n", 100 * report.zones.accuracy,
                report.zones.frames);
  else
    std::printf("zone accuracy (eyes open): no frames to score\n");
  if (report.gaze.available && report.gaze.error_deg.count > 0)
    std::printf("mean gaze error: %.2f deg over %d frames\n", report.gaze.error_deg.mean,
                report.gaze.error_deg.count);
  else
    std::printf("mean gaze error: no frames to score\n");
  if (r.summary.statistics) std::fputs(distraction_summary(*r.summary.statistics).c_str(), stdout);
  report::SessionInputOptions report_options;
  report_options.session = session;
  report::WriteStats written;
  if (Status w = report::write_session_report(out, report_options, out + "/report.html", &written);
      !w.ok()) {
    std::fprintf(stderr, "gazeflow demo: %s\n", w.message().c_str());
    return kExitBadInput;
  }
  std::printf("plots: %s/report.html (open it in a browser)\n", out.c_str());
  return kExitOk;
}

}  // namespace

GAZEFLOW_COMMAND(demo, "demo", "render a simulated session, track it and score it (default job)",
                 run_demo);

}  // namespace gazeflow::cli
