// End-to-end helper for the accuracy tests: renders a simulator session in memory, runs the
// FaceTracker (pose and gaze, against the simulator's zones) on it with the CPU kernels and
// scores the poses with the evaluator.
#pragma once
#include <cstdio>
#include <functional>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "engine/pipeline/face_tracker.h"
#include "host/eval/eval_output.h"
#include "host/eval/evaluator.h"
#include "host/run/pose_row.h"
#include "host/sim/simulator.h"
#include "kernels/ncc.h"
#include "kernels/projections.h"

namespace gazeflow::e2e {

struct E2eRun {
  EvalReport report;
  TrackerStats stats;
  std::vector<PoseRow> poses;
  std::vector<TruthRow> truth;  // poses[i] and truth[i] are one frame
  int max_model_features = 0;   // the most features the model held after any frame
};

// Renders frames [first, last) of the session `so` and tracks them from `first` on; `alter`
// (when set) may change each rendered frame before it is tracked (a camera dropout).
inline E2eRun run_frames(const SimOptions& so, int first, int last, TrackerOptions options = {},
                         const std::function<void(StereoFrame*)>& alter = {}) {
  E2eRun run;
  std::unique_ptr<Simulator> sim;
  Status s = Simulator::Create(so, &sim);
  EXPECT_TRUE(s.ok()) << s.message();
  if (!s.ok()) return run;
  if (options.gaze.zones.empty()) options.gaze.zones = sim->zones();
  auto projections = make_projection_kernel_cpu();
  std::unique_ptr<FaceTracker> tracker;
  s = FaceTracker::Create(sim->rig(), options, projections.get(), &tracker);
  EXPECT_TRUE(s.ok()) << s.message();
  if (!s.ok()) return run;
  auto kernel = make_ncc_kernel_cpu();
  for (int f = first; f < std::min(last, sim->frame_count()); ++f) {
    StereoFrame frame;
    frame.index = f;
    frame.time_s = sim->time_of(f);
    TruthRow t;
    sim->render(f, &frame.left, &frame.right, &t);
    if (alter) alter(&frame);
    run.truth.push_back(t);
    TrackRequest req;
    s = tracker->prepare(frame, *kernel, &req);
    EXPECT_TRUE(s.ok()) << s.message();
    std::vector<NccResult> res(req.jobs.size());
    const std::vector<cv::Mat> images{frame.right, frame.left};
    EXPECT_TRUE(kernel->run(images, req.jobs, res).ok());
    FrameResult r;
    s = tracker->finish(frame, *kernel, req, res, &r);
    EXPECT_TRUE(s.ok()) << s.message();
    run.poses.push_back(to_pose_row(r));
    if (const FaceModel* m = tracker->model())
      run.max_model_features = std::max(run.max_model_features, static_cast<int>(m->features.size()));
  }
  run.stats = tracker->stats();
  s = evaluate_rows(run.truth, run.poses, run.stats.init_frame, EvalOptions{}, &run.report);
  EXPECT_TRUE(s.ok()) << s.message();
  std::printf("%s, frames %d-%d:\n%s", so.scenario.c_str(), first, last - 1,
              format_eval_table(run.report).c_str());
  return run;
}

// Renders `frames` frames of `scenario` (session length `seconds`) and tracks them.
inline E2eRun run_scenario(const std::string& scenario, double seconds, int frames,
                           TrackerOptions options = {}) {
  SimOptions so;
  so.scenario = scenario;
  so.seconds = seconds;
  return run_frames(so, 0, frames, std::move(options));
}

inline double bin_error(const std::vector<BinError>& bins, const std::string& name) {
  for (const auto& b : bins)
    if (b.bin == name) return b.mean_abs_err;
  return std::nan("");
}

}  // namespace gazeflow::e2e
