// Session directories -> SessionGraph -> poses.csv, events.csv + summary.json.
#include "host/run/session_runner.h"

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>

#include "graph/locked_kernel.h"
#include "graph/session_graph.h"
#include "graph/tracker_processor.h"
#include "host/io/atomic_file.h"
#include "host/io/path_safety.h"
#include "host/io/session_reader.h"
#include "host/io/session_fingerprint.h"
#include "host/io/zones_yaml.h"
#include "host/run/interrupt.h"
#include "host/run/reader_source.h"
#include "host/run/session_output.h"

namespace gazeflow {

namespace {

using Clock = std::chrono::steady_clock;

int severity(int code) {
  switch (code) {
    case kExitOk: return 0;
    case kExitNoFace: return 1;
    case kExitBadInput: return 2;
    case kExitUsage: return 3;
    default: return 4;  // interrupted (128 + signal)
  }
}

// Everything one running session needs, alive until its summary is written.
struct Running {
  SessionReport* report = nullptr;
  std::string final_dir;  // SessionJob::final_dir
  SessionReader reader;
  std::unique_ptr<ReaderSource> source;
  std::unique_ptr<TrackerProcessor> processor;
  // The session's own kernels where the backend prefers them (CPU), else null: shared.
  std::unique_ptr<NccKernel> ncc;
  std::unique_ptr<ProjectionKernel> projections;
  SessionOutput output;
  int progress_id = -1;
  Clock::time_point started, ended;
  bool has_started = false;
  Status end_status;
  bool finalized = false;
};

}  // namespace

// zones.yml of the session, or the default cabin when it has none.
static Status session_zones(const std::string& session_dir, std::vector<Zone>* zones) {
  const std::string path = session_dir + "/zones.yml";
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    *zones = default_cabin_zones();
    return Status::Ok();
  }
  return load_zones(path, zones);
}

RunOptionsRecord options_record(const RunOptions& o) {
  RunOptionsRecord r;
  r.backend = std::string(backend_name(o.backend));
  r.pose = pose_solver_name(o.pose_solver);
  r.reregister = o.reregister == ReregisterPolicy::kMixedView ? "mixed" : "step";
  r.max_frames = o.max_frames;
  r.in_flight = o.in_flight;
  r.seed = o.seed;
  r.extension = o.extension;
  r.ba = o.bundle_adjustment;
  r.gaze = o.gaze;
  r.allow_gaps = o.allow_gaps;
  r.tasks_file = o.tasks_file;
  r.tasks_hash = o.tasks_hash;
  r.export_format = o.export_openface ? "openface" : "";
  return r;
}

void fill_tracking_summary(const TrackerStats& st, const SessionOutput& output,
                           const RunOptions& options, const KernelSet& kernels,
                           RunSummary* sum) {
  sum->init_frame = st.init_frame;
  sum->frames = output.frames();
  sum->frames_with_pose = output.frames_with_pose();
  sum->missing_frames = output.missing_frames();
  sum->success_rate_after_init = output.success_rate_after_init();
  sum->models_built = st.models_built;
  sum->losses = st.losses;
  sum->reacquired = st.reacquired;
  sum->model_features = st.features;
  sum->extensions = st.extensions;
  sum->ba_runs = st.ba.runs;
  sum->ba_keyframes = st.ba.keyframes;
  sum->ba_solve_ms = st.ba.solve_ms;
  sum->ba_last_rms_px = st.ba.last_rms_px;
  sum->ba_stopped = st.ba.stopped;
  sum->reregister = options.reregister == ReregisterPolicy::kMixedView ? "mixed" : "step";
  sum->backend = std::string(backend_name(kernels.backend));
  sum->device = kernels.device;
  sum->pose_solver = pose_solver_name(options.pose_solver);
  sum->seed = options.seed;
  sum->in_flight = options.in_flight;
  sum->options = options_record(options);
  if (const SessionAnalytics* a = output.analytics()) {
    sum->statistics = a->statistics();
    sum->gaze = a->gaze();
  }
}

// Ends one session: releases its kernel slots, closes its glances and events, writes its
// summary.json and, for a finished run with a final_dir, moves the output there. Called as
// the session ends (so a batch killed later keeps it), or after the graph for a session the
// graph never ended. `graph_status` is the graph's error, if any.
static void finalize(Running& r, NccKernel& shared_kernel, const RunOptions& options,
                     const KernelSet& kernels, const Status& graph_status) {
  if (r.finalized) return;
  r.finalized = true;
  const Status released = r.processor->tracker().release(r.ncc ? *r.ncc : shared_kernel);
  // The session is over however it ended: close its open glances and events.
  const Status finished = r.output.finish();
  SessionReport& rep = *r.report;
  const TrackerStats st = r.processor->tracker().stats();
  RunSummary& sum = rep.summary;
  sum.session = rep.session_dir;
  fill_tracking_summary(st, r.output, options, kernels, &sum);
  sum.wall_s = r.has_started ? std::chrono::duration<double>(r.ended - r.started).count() : 0;
  sum.fps = sum.wall_s > 0 ? sum.frames / sum.wall_s : 0;
  if (!graph_status.ok() && r.end_status.ok()) r.end_status = graph_status;
  if (!released.ok() && r.end_status.ok()) r.end_status = released;
  if (!finished.ok() && r.end_status.ok()) r.end_status = finished;
  if (!r.end_status.ok()) sum.error = r.end_status.message();
  if (const int sig = interrupt_signal()) sum.interrupted = interrupt_signal_name(sig);

  if (!sum.interrupted.empty()) {
    rep.exit_code = 128 + interrupt_signal();
    rep.message = rep.session_dir + ": interrupted by " + sum.interrupted + " after " +
                  std::to_string(sum.frames) + " frames (summary.json says so)";
  } else if (!sum.error.empty()) {
    rep.exit_code = kExitBadInput;
    rep.message = sum.error;
  } else if (sum.init_frame < 0) {
    rep.exit_code = kExitNoFace;
    rep.message = rep.session_dir + ": no face found in " + std::to_string(sum.frames) +
                  " frames (init_frame -1)";
  }
  // The session's first error is its message: a row that could not be written names
  // poses.csv even when summary.json then fails on the same full disk.
  if (Status s = r.output.commit(sum); !s.ok()) {
    rep.exit_code = worse_exit(rep.exit_code, kExitBadInput);
    if (rep.message.empty() || sum.error.empty()) rep.message = s.message();
  }
  rep.summary_written = r.output.committed();
  const bool finished_run = rep.exit_code == kExitOk || rep.exit_code == kExitNoFace;
  if (rep.summary_written && finished_run && !r.final_dir.empty()) {
    if (Status s = replace_output_directory(rep.out_dir, r.final_dir); !s.ok()) {
      rep.exit_code = kExitBadInput;
      rep.message = s.message();
    } else {
      rep.out_dir = r.final_dir;
    }
  }
}

int worse_exit(int a, int b) { return severity(a) >= severity(b) ? a : b; }

Status run_sessions(const std::vector<SessionJob>& jobs, const RunOptions& options,
                    KernelSet& kernels, ProgressLine* progress,
                    std::vector<SessionReport>* reports, BatchStats* batch_stats) {
  if (Status s = options.Check(); !s.ok()) return s;
  reports->assign(jobs.size(), SessionReport{});
  const TrackerOptions tracker = tracker_options(options);

  // Without kernels of their own, the sessions' gaze stages share the set's projection kernel.
  LockedProjectionKernel projections(*kernels.projections);
  const bool own_kernels = kernels.make_session_ncc && kernels.make_session_projections;
  std::vector<std::unique_ptr<Running>> running;
  for (size_t i = 0; i < jobs.size(); ++i) {
    SessionReport& rep = (*reports)[i];
    rep.session_dir = jobs[i].session_dir;
    rep.out_dir = jobs[i].out_dir;
    auto r = std::make_unique<Running>();
    r->report = &rep;
    r->final_dir = jobs[i].final_dir;
    // Every front end checks this first (a usage error); here it guards the library's
    // callers too (the Python module, the demo): no output over or inside its input.
    Status s = check_output_apart(jobs[i].out_dir, "the output", jobs[i].session_dir, "the session");
    if (s.ok() && !jobs[i].final_dir.empty())
      s = check_output_apart(jobs[i].final_dir, "the output", jobs[i].session_dir, "the session");
    if (s.ok()) s = fingerprint_session(jobs[i].session_dir, &rep.summary.input);
    if (s.ok()) s = r->reader.open(jobs[i].session_dir, options.allow_gaps);
    // Chapter 6 classifies the gaze against the session's zones (or the default cabin).
    TrackerOptions session_tracker = tracker;
    if (s.ok()) s = session_zones(jobs[i].session_dir, &session_tracker.gaze.zones);
    if (s.ok() && own_kernels) {
      r->ncc = kernels.make_session_ncc();
      r->projections = kernels.make_session_projections();
    }
    ProjectionKernel* gaze_kernel = nullptr;
    if (options.gaze) gaze_kernel = r->projections ? r->projections.get() : &projections;
    if (s.ok())
      s = TrackerProcessor::Create(r->reader.rig(), session_tracker, gaze_kernel, &r->processor);
    // Without the gaze stage there are no zones or eyes to analyse (docs/formats.md).
    std::optional<AnalyticsSetup> analytics;
    if (options.gaze) analytics = AnalyticsSetup{AnalyticsOptions{}, options.tasks};
    if (s.ok())
      s = r->output.open(jobs[i].out_dir, analytics, r->reader.rig().fps, options.export_openface);
    if (!s.ok()) {
      rep.exit_code = kExitBadInput;
      rep.message = s.message();
      continue;
    }
    r->source = std::make_unique<ReaderSource>(r->reader, options.max_frames);
    if (progress) r->progress_id = progress->add_session(r->source->frame_count());
    running.push_back(std::move(r));
  }

  SessionGraph graph(*kernels.ncc, graph_options(options, static_cast<int>(running.size())));
  for (auto& rp : running) {
    Running* r = rp.get();
    SessionSpec spec;
    spec.source = r->source.get();
    spec.processor = r->processor.get();
    spec.kernel = r->ncc.get();
    spec.on_start = [r] {
      r->started = Clock::now();
      r->has_started = true;
    };
    spec.on_result = [r, progress](const FrameResult& res) {
      Status s = r->output.write(res);
      if (progress) progress->update(r->progress_id, r->output.frames(), res.state);
      return s;
    };
    spec.on_end = [r, progress, &graph, &options, &kernels](const Status& s) {
      r->ended = Clock::now();
      r->end_status = s;
      // Its last row is written: the session's outputs are final now, not at the batch's end.
      // (A bundle adjustment still running counts only once applied, so the summary does
      // not depend on when it finishes.)
      finalize(*r, graph.shared_kernel(), options, kernels, Status::Ok());
      if (progress) progress->session_done(r->progress_id);
    };
    graph.add_session(std::move(spec));
  }
  if (progress) progress->start();
  const Status graph_status = graph.run();
  if (progress) progress->finish();
  if (batch_stats) *batch_stats = graph.batch_stats();

  for (auto& rp : running) finalize(*rp, graph.shared_kernel(), options, kernels, graph_status);
  return graph_status;
}

}  // namespace gazeflow
