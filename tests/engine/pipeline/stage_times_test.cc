// The per-frame stage-time record (engine/pipeline/stage_times.h): filled by FaceTracker on a
// few simulated frames, consistent with what the frame did, and never a cause of any result.
#include "engine/pipeline/stage_times.h"

#include <chrono>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "engine/pipeline/face_tracker.h"
#include "host/sim/simulator.h"
#include "kernels/ncc.h"
#include "kernels/projections.h"

namespace gazeflow {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kFrames = 8;  // the model frame and a few tracked ones

struct Frames {
  StereoRig rig;
  std::vector<Zone> zones;
  std::vector<StereoFrame> frames;
};

const Frames& driving_frames() {
  static const Frames f = [] {
    Frames out;
    SimOptions so;
    so.scenario = "driving";
    std::unique_ptr<Simulator> sim;
    const Status s = Simulator::Create(so, &sim);
    EXPECT_TRUE(s.ok()) << s.message();
    if (!s.ok()) return out;
    out.rig = sim->rig();
    out.zones = sim->zones();
    for (int i = 0; i < kFrames; ++i) {
      StereoFrame frame;
      frame.index = i;
      frame.time_s = sim->time_of(i);
      TruthRow truth;
      sim->render(i, &frame.left, &frame.right, &truth);
      out.frames.push_back(frame);
    }
    return out;
  }();
  return f;
}

struct Tracked {
  std::vector<FrameResult> results;
  std::vector<double> wall_us;  // prepare + kernel + finish, measured around the calls
  std::vector<size_t> jobs, face_jobs, eye_jobs;
  std::vector<FrameDiagnostics> diagnostics;
};

// Tracks the frames with the CPU kernels; `time_kernel` times the NCC call into the record
// as the session graph does, otherwise the kernel stage is left untouched.
Tracked track(bool time_kernel) {
  const Frames& in = driving_frames();
  Tracked out;
  TrackerOptions options;
  options.gaze.zones = in.zones;
  auto projections = make_projection_kernel_cpu();
  auto kernel = make_ncc_kernel_cpu();
  std::unique_ptr<FaceTracker> tracker;
  Status s = FaceTracker::Create(in.rig, options, projections.get(), &tracker);
  EXPECT_TRUE(s.ok()) << s.message();
  if (!s.ok()) return out;
  for (const StereoFrame& frame : in.frames) {
    const auto t0 = Clock::now();
    TrackRequest req;
    s = tracker->prepare(frame, *kernel, &req);
    EXPECT_TRUE(s.ok()) << s.message();
    std::vector<NccResult> res(req.jobs.size());
    const std::vector<cv::Mat> images{frame.right, frame.left};
    const auto k0 = Clock::now();
    EXPECT_TRUE(kernel->run(images, req.jobs, res).ok());
    if (time_kernel)
      req.times[PipelineStage::kNcc] =
          std::chrono::duration<double, std::micro>(Clock::now() - k0).count();
    FrameResult r;
    s = tracker->finish(frame, *kernel, req, res, &r);
    EXPECT_TRUE(s.ok()) << s.message();
    out.wall_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    out.results.push_back(r);
    out.jobs.push_back(req.jobs.size());
    out.face_jobs.push_back(req.slots.size());
    out.eye_jobs.push_back(req.eye_slots.size());
    out.diagnostics.push_back(tracker->diagnostics());
  }
  EXPECT_TRUE(tracker->release(*kernel).ok());
  return out;
}

TEST(StageTimes, FilledPerStageAndBoundedByTheFrameTime) {
  const Tracked t = track(/*time_kernel=*/true);
  ASSERT_EQ(t.results.size(), static_cast<size_t>(kFrames));
  ASSERT_TRUE(t.results[0].model_created) << "the driving session starts frontal";
  const StageTimes& init = t.results[0].times;
  EXPECT_GT(init[PipelineStage::kInitialise], 0);
  EXPECT_EQ(init.total_ncc_jobs(), 0) << "the model frame has no tracking jobs";
  int tracked = 0;
  for (size_t i = 1; i < t.results.size(); ++i) {
    const StageTimes& st = t.results[i].times;
    SCOPED_TRACE(i);
    EXPECT_EQ(st[PipelineStage::kInitialise], 0);
    EXPECT_EQ(st[PipelineStage::kDecode], 0) << "nobody decoded: the frames were in memory";
    for (PipelineStage s : {PipelineStage::kWarp, PipelineStage::kNcc, PipelineStage::kPeaks,
                            PipelineStage::kPose})
      EXPECT_GT(st[s], 0) << pipeline_stage_name(s);
    for (double us : st.us) EXPECT_GE(us, 0);
    // The stages are disjoint intervals inside prepare + kernel + finish.
    EXPECT_LE(st.total_us(), t.wall_us[i]);
    EXPECT_GT(st.total_us(), 0.5 * t.wall_us[i]) << "most of the frame is in some stage";
    // Counts match the request and what finish saw.
    EXPECT_EQ(static_cast<size_t>(st.total_ncc_jobs()), t.jobs[i]);
    EXPECT_EQ(static_cast<size_t>(st.ncc_jobs[0][0] + st.ncc_jobs[0][1]), t.face_jobs[i]);
    EXPECT_EQ(static_cast<size_t>(st.ncc_jobs[1][0] + st.ncc_jobs[1][1]), t.eye_jobs[i]);
    EXPECT_GT(st.ncc_jobs[0][0], 0);
    EXPECT_GT(st.ncc_jobs[0][1], 0);
    EXPECT_EQ(static_cast<size_t>(st.peaks_examined), t.face_jobs[i]);
    EXPECT_GE(st.ncc_candidates[0][0], st.ncc_jobs[0][0]) << "at least one centre per job";
    const FrameDiagnostics& d = t.diagnostics[i];
    for (int c = 0; c < 2; ++c) {
      EXPECT_EQ(static_cast<size_t>(st.features_tracked[c]), d.tracked.feature_ids[c].size());
    }
    EXPECT_EQ(st.ransac_iterations[0], d.pose.right.ransac_iterations);
    EXPECT_EQ(st.ransac_iterations[1], d.pose.left.ransac_iterations);
    tracked += t.results[i].success;
  }
  EXPECT_EQ(tracked, kFrames - 1) << "every frame after the model's is tracked";
}

// The record is diagnostics only: timing the kernel or not, and whatever the clocks read,
// every result is the same.
TEST(StageTimes, TimingNeverChangesAResult) {
  const Tracked a = track(/*time_kernel=*/true);
  const Tracked b = track(/*time_kernel=*/false);
  ASSERT_EQ(a.results.size(), b.results.size());
  for (size_t i = 0; i < a.results.size(); ++i) {
    SCOPED_TRACE(i);
    const FrameResult& x = a.results[i];
    const FrameResult& y = b.results[i];
    EXPECT_EQ(x.success, y.success);
    EXPECT_EQ(x.state, y.state);
    EXPECT_EQ(x.n_features, y.n_features);
    EXPECT_EQ(x.n_inliers, y.n_inliers);
    // Bit for bit: poses.csv must be byte-identical (docs/pipeline.md, Determinism).
    EXPECT_EQ(x.rotation.yaw_deg, y.rotation.yaw_deg);
    EXPECT_EQ(x.rotation.pitch_deg, y.rotation.pitch_deg);
    EXPECT_EQ(x.rotation.roll_deg, y.rotation.roll_deg);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(x.translation_mm[k], y.translation_mm[k]);
    EXPECT_EQ(x.reproj_px, y.reproj_px);
    EXPECT_EQ(x.confidence, y.confidence);
    EXPECT_EQ(x.times.ncc_jobs, y.times.ncc_jobs);
    EXPECT_EQ(x.times.ncc_candidates, y.times.ncc_candidates);
    EXPECT_EQ(x.times.ransac_iterations, y.times.ransac_iterations);
    if (i > 0) {
      EXPECT_EQ(y.times[PipelineStage::kNcc], 0) << "an untimed kernel stays 0";
    }
  }
}

TEST(StageTimes, StageClockChargesDisjointIntervals) {
  StageTimes t;
  StageClock clock(&t);
  const auto t0 = Clock::now();
  // Busy work of a measurable length (no sleep): a stage must be charged the time it took.
  volatile double sink = 0;
  for (int i = 0; i < 200000; ++i) sink = sink + i * 1e-9;
  clock.mark(PipelineStage::kPose);
  clock.skip();
  clock.mark(PipelineStage::kPeaks);
  const double elapsed = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  EXPECT_GT(t[PipelineStage::kPose], 0);
  EXPECT_LE(t[PipelineStage::kPose] + t[PipelineStage::kPeaks], elapsed);
  EXPECT_LT(t[PipelineStage::kPeaks], t[PipelineStage::kPose]) << "skip() starts afresh";
  EXPECT_EQ(t.total_us(), t[PipelineStage::kPose] + t[PipelineStage::kPeaks]);
  for (int k = 0; k < kPipelineStages; ++k)
    EXPECT_STRNE(pipeline_stage_name(static_cast<PipelineStage>(k)), "?");
}

}  // namespace
}  // namespace gazeflow
