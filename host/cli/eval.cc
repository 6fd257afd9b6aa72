// `gazeflow eval SESSION OUT`: scores OUT/poses.csv against SESSION/truth.csv and writes
// OUT/eval.json (docs/evaluation.md).
#include <cstdio>

#include "host/cli/args.h"
#include "host/cli/command.h"
#include "host/eval/eval_output.h"
#include "host/eval/evaluator.h"

namespace gazeflow::cli {
namespace {

constexpr const char* kUsage =
    "usage: gazeflow eval SESSION OUT [--lost-deg D] [--blink-below X] [--perclos-window S]\n"
    "                     [--quiet]\n"
    "  Scores OUT/poses.csv against SESSION/truth.csv relative to init_frame of\n"
    "  OUT/summary.json; writes OUT/eval.json and prints the thesis Table 7.1 layout, then\n"
    "  the zone, blink, eye-openness, gaze-direction, distraction and fatigue scores\n"
    "  (docs/evaluation.md).\n"
    "  --lost-deg D     geodesic error above which a frame counts as lost (default 10)\n"
    "  --blink-below X  eye_open below which the eye counts as closed (default 0.3)\n"
    "  --perclos-window S  PERCLOS compared over consecutive windows of S seconds\n"
    "                   (default 60)\n"
    "  --quiet          do not print the table\n";

int run_eval(int argc, char** argv) {
  Args args({"lost-deg", "blink-below", "perclos-window"}, {"quiet"});
  if (!args.parse(argc, argv)) {
    std::fprintf(stderr, "gazeflow eval: %s\n%s", args.error().c_str(), kUsage);
    return 2;
  }
  if (args.help()) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (args.positional().size() != 2) {
    std::fprintf(stderr, "gazeflow eval: expected SESSION and OUT\n%s", kUsage);
    return 2;
  }
  EvalOptions options;
  if (!args.get_double("lost-deg", &options.lost_geodesic_deg) ||
      !args.get_double("blink-below", &options.blink_eye_open_below) ||
      !args.get_double("perclos-window", &options.perclos_window_s)) {
    std::fprintf(stderr, "gazeflow eval: %s\n", args.error().c_str());
    return 2;
  }
  if (Status s = options.Check(); !s.ok()) {
    std::fprintf(stderr, "gazeflow eval: %s\n", s.message().c_str());
    return 2;
  }
  const std::string& session = args.positional()[0];
  const std::string& out = args.positional()[1];
  EvalReport report;
  const Status s = evaluate(session, out, &report, options);
  if (!s) {
    std::fprintf(stderr, "gazeflow eval: %s\n", s.message().c_str());
    return 1;
  }
  if (!args.has("quiet")) std::printf("%s", format_eval_table(report).c_str());
  std::printf("wrote %s/eval.json\n", out.c_str());
  return 0;
}

}  // namespace

GAZEFLOW_COMMAND(eval, "eval", "score poses.csv against truth.csv (thesis Table 7.1)", run_eval);

}  // namespace gazeflow::cli
