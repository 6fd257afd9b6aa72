// `gazeflow report OUT` / `gazeflow report --batch ROOT`: self-contained HTML reports with
// plots of a run or of a batch (docs/report.md).
#include <cstdio>

#include "host/cli/args.h"
#include "host/cli/command.h"
#include "host/io/json.h"
#include "host/report/report_target.h"
#include "host/report/write_report.h"

namespace gazeflow::cli {
namespace {

constexpr const char* kUsage =
    "usage: gazeflow report OUT [-o FILE] [--session DIR] [--no-eval]\n"
    "       gazeflow report --batch ROOT [-o FILE] [--no-eval]\n"
    "\n"
    "Writes one self-contained HTML file (charts drawn in the browser by Vega-Lite, which is\n"
    "inlined: it opens offline) for the run in OUT: head yaw/pitch/roll over time, tracking\n"
    "success and losses, the gaze-zone timeline (thesis Fig. 7.19), dwell and PRC per task\n"
    "(Fig. 7.22), the distraction events, the run's settings and speed, and, when the session\n"
    "has a truth.csv, the evaluator's table and error plots (docs/report.md).\n"
    "\n"
    "  -o FILE        where to write (default OUT/report.html, or ROOT/report.html)\n"
    "  --session DIR  the session whose truth.csv is scored (default: the session named in\n"
    "                 OUT/summary.json; a missing truth.csv is then only noted in the report)\n"
    "  --no-eval      leave the evaluation out\n"
    "  --batch ROOT   the overview of a `gazeflow batch -o ROOT` (from ROOT/batch.json), and\n"
    "                 ROOT/NAME/report.html for each finished session\n";

int run_report(int argc, char** argv) {
  Args args({"o", "session", "batch"}, {"no-eval"});
  if (!args.parse(argc, argv)) {
    std::fprintf(stderr, "gazeflow report: %s\n%s", args.error().c_str(), kUsage);
    return 2;
  }
  if (args.help()) {
    std::printf("%s", kUsage);
    return 0;
  }
  const bool batch = args.has("batch");
  if (batch ? !args.positional().empty() : args.positional().size() != 1) {
    std::fprintf(stderr, "gazeflow report: expected OUT, or --batch ROOT\n%s", kUsage);
    return 2;
  }
  if (batch && args.has("session")) {
    std::fprintf(stderr, "gazeflow report: --session is for one run (each session of a batch "
                         "is scored against its own)\n");
    return 2;
  }
  report::SessionInputOptions options;
  options.session = args.get_or("session", "");
  options.eval = !args.has("no-eval");
  const std::string dir = batch ? args.get_or("batch", "") : args.positional()[0];
  const std::string html = args.get_or("o", dir + "/report.html");
  // The page never lands inside the session it scores, over a file it reads, or over a file
  // that is not a report (a usage error: nothing has been read yet).
  std::string session = options.session;
  if (session.empty() && !batch) {
    json::Value summary;
    if (json::parse_file(dir + "/summary.json", &summary).ok())
      if (const json::Value* v = summary.find("session"); v && v->type == json::Value::Type::kString)
        session = v->string;
  }
  if (Status s = report::check_report_target(html, dir, session); !s) {
    std::fprintf(stderr, "gazeflow report: %s\n", s.message().c_str());
    return 2;
  }
  report::WriteStats stats;
  const Status s =
      batch ? report::write_batch_report(dir, options, html, &stats,
                                         [](const std::string& name) {
                                           std::fprintf(stderr, "gazeflow report: %s\n", name.c_str());
                                         })
            : report::write_session_report(dir, options, html, &stats);
  if (!s) {
    std::fprintf(stderr, "gazeflow report: %s\n", s.message().c_str());
    return 1;
  }
  // The reason there is no evaluation, unless the user asked for none.
  if (options.eval && !stats.note.empty())
    std::fprintf(stderr, "gazeflow report: %s\n", stats.note.c_str());
  if (batch)
    std::printf("wrote %s (%d session reports) in %.2f s\n", html.c_str(), stats.sessions,
                stats.seconds);
  else
    std::printf("wrote %s (%.1f MB) in %.2f s\n", html.c_str(), stats.bytes / 1e6, stats.seconds);
  return 0;
}

}  // namespace

GAZEFLOW_COMMAND(report, "report", "self-contained HTML report with plots of a run or a batch",
                 run_report);

}  // namespace gazeflow::cli
