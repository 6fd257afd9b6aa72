// `gazeflow slurm`: writes (and with --submit submits) a Slurm job array over a manifest, and
// with --collect merges what its tasks wrote (docs/scaling.md).
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <filesystem>
#include <string>

#include "host/cli/args.h"
#include "host/cli/command.h"
#include "host/io/path_safety.h"
#include "host/io/quote.h"
#include "host/run/batch_collect.h"
#include "host/run/manifest.h"
#include "host/run/run_options.h"
#include "host/run/session_runner.h"
#include "host/run/slurm_job.h"

namespace gazeflow::cli {
namespace {

const char* const kUsage =
    "usage: gazeflow slurm --manifest FILE -o ROOT [options] [run options]\n"
    "       gazeflow slurm --collect ROOT\n"
    "\n"
    "Writes ROOT/slurm/job.sbatch, a Slurm job array: one task per K sessions of the\n"
    "manifest, each task a resumable `gazeflow batch` over its share, into ROOT/<name> as\n"
    "batch writes them. Submitting the script again redoes only what is not finished (a\n"
    "cancelled or failed task). --collect ROOT then merges the tasks' results into\n"
    "ROOT/batch.json and ROOT/sessions.csv (one row per session: frames, PRC, eyes-off-road\n"
    "time, events by kind).\n"
    "\n"
    "options:\n"
    "  --manifest FILE          sessions, one per line, or glob patterns (as for batch)\n"
    "  -o, --out ROOT           output root (made absolute: the tasks may run elsewhere)\n"
    "  --sessions-per-task K    sessions per array task (default 1)\n"
    "  --cpus-per-task C        CPUs per task, its sessions run at once (default 2)\n"
    "  --partition P            the partition (default: the cluster's)\n"
    "  --time T                 the tasks' time limit, in sbatch's format (e.g. 2:00:00)\n"
    "  --submit                 submit with sbatch and print the job id\n"
    "  --collect ROOT           merge the tasks' batch-<i>.json of ROOT/slurm/ and exit\n"
    "  run options              passed on to every task: --backend, --max-frames, --gaze, ...\n"
    "                           (see gazeflow batch --help)\n"
    "\n"
    "exit codes: 0 ok; 1 bad input (manifest, unwritable ROOT, sbatch failed), and for\n"
    "--collect when a session failed or is missing; 2 usage error, also a ROOT, --partition\n"
    "or --time that cannot be written into an #SBATCH line (whitespace, a control character,\n"
    "a quote, a backslash, '#', and in ROOT '%').\n";

std::string self_path() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  return n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string();
}

int collect(const std::string& root) {
  std::vector<BatchEntry> entries;
  if (Status s = collect_slurm_batch(root, &entries); !s.ok()) {
    std::fprintf(stderr, "gazeflow slurm: %s\n", s.message().c_str());
    return kExitBadInput;
  }
  int bad = 0;
  std::printf("%-20s  %-11s  frames    pose     fps\n", "session", "status");
  for (const BatchEntry& e : entries) {
    if (e.has_summary)
      std::printf("%-20s  %-11s  %6d  %6d  %6.1f\n", quote::c_escape(e.name).c_str(), e.status.c_str(), e.frames,
                  e.frames_with_pose, e.fps);
    else
      std::printf("%-20s  %-11s  %6s  %6s  %6s  %s\n", quote::c_escape(e.name).c_str(), e.status.c_str(), "-",
                  "-", "-", e.error.c_str());
    bad += e.status == "failed" || e.status == "missing" || e.status == "interrupted" ||
           e.status == "stale";
  }
  std::fprintf(stderr, "gazeflow slurm: %zu sessions, %d not finished; wrote %s/batch.json and %s/sessions.csv\n",
               entries.size(), bad, root.c_str(), root.c_str());
  return bad ? kExitBadInput : kExitOk;
}

int run_slurm(int argc, char** argv) {
  std::set<std::string> names{"o",         "out",  "manifest", "sessions-per-task",
                              "partition", "time", "collect",  "cpus-per-task"};
  for (const auto& n : run_option_names()) names.insert(n);
  std::set<std::string> flags(run_flag_names().begin(), run_flag_names().end());
  flags.insert("submit");
  Args args(names, flags);
  if (!args.parse(argc, argv)) {
    std::fprintf(stderr, "gazeflow slurm: %s (see --help)\n", args.error().c_str());
    return kExitUsage;
  }
  if (args.help()) {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  if (const auto root = args.get("collect")) return collect(*root);

  const auto root = args.has("out") ? args.get("out") : args.get("o");
  const auto manifest = args.get("manifest");
  if (!manifest || !root || root->empty() || !args.positional().empty()) {
    std::fprintf(stderr, "gazeflow slurm: needs --manifest FILE and -o ROOT (see --help)\n");
    return kExitUsage;
  }
  SlurmJobSpec spec;
  if (!args.get_int("sessions-per-task", &spec.sessions_per_task) ||
      !args.get_int("cpus-per-task", &spec.cpus_per_task)) {
    std::fprintf(stderr, "gazeflow slurm: %s\n", args.error().c_str());
    return kExitUsage;
  }
  if (spec.sessions_per_task < 1 || spec.cpus_per_task < 1) {
    std::fprintf(stderr, "gazeflow slurm: --sessions-per-task and --cpus-per-task must be >= 1\n");
    return kExitUsage;
  }
  // The run options are checked here, so a typo fails now and not in every task.
  RunOptions options;
  if (Status s = parse_run_options([&](const std::string& k) { return args.get(k); }, &options);
      !s.ok()) {
    std::fprintf(stderr, "gazeflow slurm: %s\n", s.message().c_str());
    return kExitUsage;
  }
  for (const auto& n : run_option_names())
    if (const auto v = args.get(n)) {
      // --tasks names a file the tasks read: absolute, as the sessions.
      const std::string value = n == "tasks" ? std::filesystem::absolute(*v).string() : *v;
      spec.batch_args.insert(spec.batch_args.end(), {"--" + n, value});
    }
  for (const auto& f : run_flag_names())
    if (args.has(f)) spec.batch_args.push_back("--" + f);

  std::vector<std::string> sessions;
  if (Status s = read_manifest(*manifest, &sessions); !s.ok()) {
    std::fprintf(stderr, "gazeflow slurm: %s\n", s.message().c_str());
    return kExitBadInput;
  }
  if (sessions.empty()) {
    std::fprintf(stderr, "gazeflow slurm: %s: names no session\n", manifest->c_str());
    return kExitBadInput;
  }
  // ROOT apart from every input: the tasks replace ROOT/<name> as sessions finish.
  {
    std::vector<std::string> inputs = sessions;
    if (!options.tasks_file.empty()) inputs.push_back(options.tasks_file);
    if (Status s = check_output_apart(*root, "-o", inputs, "the input"); !s.ok()) {
      std::fprintf(stderr, "gazeflow slurm: %s\n", s.message().c_str());
      return kExitUsage;
    }
  }
  for (const std::string& s : sessions) spec.sessions.push_back(std::filesystem::absolute(s).string());
  spec.root = std::filesystem::absolute(*root).lexically_normal().string();
  while (spec.root.size() > 1 && spec.root.back() == '/') spec.root.pop_back();
  spec.gazeflow = self_path();
  spec.partition = args.get_or("partition", "");
  spec.time_limit = args.get_or("time", "");
  // A value that cannot be written into the script safely (a newline in --partition, a space
  // in ROOT: #SBATCH lines cannot be quoted) is a usage error, before anything is written.
  if (Status s = check_slurm_spec(spec); !s.ok()) {
    std::fprintf(stderr, "gazeflow slurm: %s\n", s.message().c_str());
    return kExitUsage;
  }
  std::string script;
  int tasks = 0;
  if (Status s = write_slurm_job(spec, &script, &tasks); !s.ok()) {
    std::fprintf(stderr, "gazeflow slurm: %s\n", s.message().c_str());
    return kExitBadInput;
  }
  std::fprintf(stderr, "gazeflow slurm: %zu sessions in %d tasks: %s\n", spec.sessions.size(),
               tasks, script.c_str());
  if (!args.has("submit")) {
    std::printf("%s\n", script.c_str());
    return kExitOk;
  }
  std::string job;
  if (Status s = submit_slurm_job(script, &job); !s.ok()) {
    std::fprintf(stderr, "gazeflow slurm: %s\n", s.message().c_str());
    return kExitBadInput;
  }
  std::printf("%s\n", job.c_str());
  std::fprintf(stderr, "gazeflow slurm: submitted job %s (%d tasks); when it has ended: gazeflow slurm --collect %s\n",
               job.c_str(), tasks, spec.root.c_str());
  return kExitOk;
}

}  // namespace

GAZEFLOW_COMMAND(slurm, "slurm", "run a manifest of sessions as a Slurm job array (and collect it)",
                 run_slurm);

}  // namespace gazeflow::cli
