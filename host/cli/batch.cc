// `gazeflow batch`: many session directories in one process and one graph (on Vulkan, the
// kernel jobs of concurrent sessions batched into shared dispatches), outputs in
// ROOT/<session name>/.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "host/cli/args.h"
#include "host/cli/command.h"
#include "host/io/output_files.h"
#include "host/io/path_safety.h"
#include "host/io/quote.h"
#include "host/run/batch_json.h"
#include "host/run/batch_share.h"
#include "host/run/complete_output.h"
#include "host/run/manifest.h"
#include "host/run/output_names.h"
#include "host/run/interrupt.h"
#include "host/run/session_runner.h"

namespace gazeflow::cli {
namespace {

const char* const kUsage =
    "usage: gazeflow batch [SESSION...] [--manifest FILE] -o ROOT [options]\n"
    "\n"
    "Runs `gazeflow run` on every SESSION in one process and one flow graph. On Vulkan the\n"
    "NCC kernel requests of sessions running at the same time share kernel dispatches; on\n"
    "the CPU each session has kernels of its own (docs/graph.md). Each session\n"
    "writes ROOT/<its directory name>/poses.csv, events.csv and summary.json (clashing\n"
    "names get a -2, -3, ... suffix; a name of ROOT's own entries, .partial, slurm,\n"
    "batch.json, sessions.csv, report.html, or one starting with '.', gets a leading '_').\n"
    "ROOT must not be, hold or lie inside a SESSION (exit 2). Prints one line per session at\n"
    "the end and writes ROOT/batch.json (per session: status, frames, fps, error).\n"
    "\n"
    "Resumable: a session whose ROOT/<name> already holds its finished run (summary.json of\n"
    "its current input, made with the same options, rows complete) is skipped. The others\n"
    "run into ROOT/.partial/<name>, moved to ROOT/<name> once finished, so ROOT/<name> only\n"
    "ever holds finished runs. After a kill, the same command again finishes the batch.\n"
    "\n"
    "options:\n"
    "  -o, --out ROOT         output root, created if missing (required)\n"
    "  --manifest FILE        sessions, one per line, or glob patterns (sessions/*); '#'\n"
    "                         starts a comment; relative paths are from FILE's directory\n"
    "  --redo                 run every session again, also those already finished\n"
    "  --share I/N            only part I (0..N-1) of N contiguous parts of the sessions\n"
    "                         (names are still made over all of them): a Slurm array task\n"
    "  --batch-json FILE      write batch.json there instead of ROOT/batch.json\n"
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
    "  --export openface      also OUT/openface.csv: the rows in OpenFace 2.x's columns and\n"
    "                         conventions, for OpenFace users' scripts (docs/openface.md)\n"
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

// A session skipped as complete: its entry from the summary.json there.
BatchEntry skipped_entry(const std::string& name, const std::string& session,
                         const std::string& out, const json::Value& summary) {
  BatchEntry e;
  e.name = name;
  e.session = session;
  e.status = "skipped";
  e.output = out;
  e.has_summary = true;
  // Range-checked already: is_complete_output ran check_run_summary on this summary.
  (void)run_numbers_of(summary, out + "/" + output_files::kSummary, &e);
  // A finished run that never found a face keeps its exit code: the batch ends as it would
  // have without the interruption.
  if (e.init_frame < 0) e.exit_code = kExitNoFace;
  return e;
}

BatchEntry ran_entry(const std::string& name, const SessionReport& r) {
  BatchEntry e;
  e.name = name;
  e.session = r.session_dir;
  e.status = batch_status(r.exit_code);
  e.exit_code = r.exit_code;
  e.output = r.out_dir;
  e.has_summary = r.summary_written;
  e.frames = r.summary.frames;
  e.frames_with_pose = r.summary.frames_with_pose;
  e.init_frame = r.summary.init_frame;
  e.wall_s = r.summary.wall_s;
  e.fps = r.summary.fps;
  e.error = r.message;
  return e;
}

int run_batch(int argc, char** argv) {
  std::set<std::string> names{"o", "out", "j", "manifest", "share", "batch-json"};
  for (const auto& n : run_option_names()) names.insert(n);
  std::set<std::string> flags(run_flag_names().begin(), run_flag_names().end());
  flags.insert("redo");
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
  std::vector<std::string> sessions = args.positional();
  if (const auto manifest = args.get("manifest")) {
    if (Status s = read_manifest(*manifest, &sessions); !s.ok()) {
      std::fprintf(stderr, "gazeflow batch: %s\n", s.message().c_str());
      return kExitBadInput;
    }
    if (sessions.empty()) {
      std::fprintf(stderr, "gazeflow batch: %s: names no session\n", manifest->c_str());
      return kExitBadInput;
    }
  }
  if (sessions.empty() || !root || root->empty()) {
    std::fprintf(stderr, "gazeflow batch: needs SESSION... or --manifest FILE, and -o ROOT (see --help)\n");
    return kExitUsage;
  }
  RunOptions options;
  if (Status s = parse_run_options([&](const std::string& k) { return args.get(k); }, &options);
      !s.ok()) {
    std::fprintf(stderr, "gazeflow batch: %s\n", s.message().c_str());
    return kExitUsage;
  }
  const std::string batch_json_path = args.get_or("batch-json", *root + "/batch.json");
  // ROOT (and batch.json) apart from every input: ROOT/<name> is replaced when a session
  // finishes, so a ROOT that holds a session would delete it (docs/guarantees.md).
  {
    std::vector<std::string> inputs = sessions;
    if (!options.tasks_file.empty()) inputs.push_back(options.tasks_file);
    Status s = check_output_apart(*root, "-o", inputs, "the input");
    if (s.ok()) s = check_output_apart(batch_json_path, "--batch-json", inputs, "the input");
    if (s.ok()) s = check_replaceable_batch_json(batch_json_path);
    if (!s.ok()) {
      std::fprintf(stderr, "gazeflow batch: %s\n", s.message().c_str());
      return kExitUsage;
    }
  }
  // Read before any work starts, so a bad timeline fails at once (it names FILE:LINE).
  if (Status s = load_run_tasks(&options); !s.ok()) {
    std::fprintf(stderr, "gazeflow batch: %s\n", s.message().c_str());
    return kExitBadInput;
  }
  std::error_code ec;
  std::filesystem::create_directories(*root, ec);
  if (ec || !std::filesystem::is_directory(*root, ec)) {
    std::fprintf(stderr, "gazeflow batch: %s: cannot create the output root\n", root->c_str());
    return kExitBadInput;
  }

  // Names over every session, so that the parts of a Slurm array never clash.
  std::vector<std::string> out_names = unique_output_names(sessions);
  if (const auto share = args.get("share")) {
    int part = 0, parts = 0;
    if (!parse_share(*share, &part, &parts)) {
      std::fprintf(stderr, "gazeflow batch: --share must be I/N with 0 <= I < N (got '%s')\n",
                   share->c_str());
      return kExitUsage;
    }
    const auto [begin, end] = share_range(sessions.size(), part, parts);
    sessions = std::vector<std::string>(sessions.begin() + begin, sessions.begin() + end);
    out_names = std::vector<std::string>(out_names.begin() + begin, out_names.begin() + end);
    if (sessions.empty()) {
      std::fprintf(stderr, "gazeflow batch: part %d of %d has no session\n", part, parts);
    }
  }

  // Finished sessions are skipped; the others run into ROOT/.partial/<name>.
  const std::string partial = *root + "/.partial";
  const RunOptionsRecord record = options_record(options);
  std::vector<BatchEntry> entries(sessions.size());
  std::vector<SessionJob> jobs;
  std::vector<size_t> job_entry;
  for (size_t i = 0; i < sessions.size(); ++i) {
    const std::string final_dir = *root + "/" + out_names[i];
    std::string why;
    json::Value summary;
    if (!args.has("redo") && is_complete_output(sessions[i], final_dir, record, &why, &summary)) {
      entries[i] = skipped_entry(out_names[i], sessions[i], final_dir, summary);
      continue;
    }
    jobs.push_back({sessions[i], partial + "/" + out_names[i], final_dir});
    job_entry.push_back(i);
  }
  if (jobs.size() < sessions.size())
    std::fprintf(stderr, "gazeflow batch: %zu of %zu sessions finished already, skipped (--redo runs them again)\n",
                 sessions.size() - jobs.size(), sessions.size());

  int code = kExitOk;
  Status s;
  BatchStats batch;
  KernelSet kernels;
  if (!jobs.empty()) {
    if (Status k = make_kernel_set(KernelSetOptions::of(options.backend), &kernels); !k.ok()) {
      std::fprintf(stderr, "gazeflow batch: %s\n", k.message().c_str());
      return kExitBadInput;
    }
    std::fprintf(stderr, "gazeflow: %s\n", kernels.log.c_str());
    install_interrupt_handlers();
    ProgressLine progress(stderr, ProgressLine::stderr_is_tty());
    std::vector<SessionReport> reports;
    s = run_sessions(jobs, options, kernels, &progress, &reports, &batch);
    if (!s.ok()) {
      std::fprintf(stderr, "gazeflow batch: %s\n", s.message().c_str());
      code = kExitBadInput;
    }
    for (size_t j = 0; j < reports.size(); ++j)
      entries[job_entry[j]] = ran_entry(out_names[job_entry[j]], reports[j]);
    std::filesystem::remove(partial, ec);  // only when empty: failed runs stay for a look
  }
  if (Status w = write_batch_json(batch_json_path, entries); !w.ok()) {
    std::fprintf(stderr, "gazeflow batch: %s\n", w.message().c_str());
    code = worse_exit(code, kExitBadInput);
  }

  // Names as the table shows them: a newline or a byte that is not UTF-8 in a folder name
  // would break the table's lines, so they are C-escaped here (the files keep the real ones).
  size_t width = 7;
  for (const auto& n : out_names) width = std::max(width, quote::c_escape(n).size());
  std::printf("%-*s  exit  frames    pose  init    fps  note\n", static_cast<int>(width), "session");
  for (const BatchEntry& e : entries) {
    const std::string note =
        e.status == "skipped" ? "skipped: finished already" : e.error;
    if (e.has_summary)
      std::printf("%-*s  %4d  %6d  %6d  %4d  %5.1f  %s\n", static_cast<int>(width),
                  quote::c_escape(e.name).c_str(), e.exit_code, e.frames, e.frames_with_pose, e.init_frame,
                  e.fps, note.c_str());
    else
      std::printf("%-*s  %4d  %6s  %6s  %4s  %5s  %s\n", static_cast<int>(width),
                  quote::c_escape(e.name).c_str(), e.exit_code, "-", "-", "-", "-", note.c_str());
    code = worse_exit(code, e.exit_code);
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
