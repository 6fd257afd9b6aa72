// One frame's cost per pipeline stage and what each stage worked on (docs/pipeline.md,
// "Cost per stage"). Diagnostics only: nothing reads these values to decide anything, so the
// poses never depend on them (docs/pipeline.md, Determinism).
#pragma once
#include <array>
#include <chrono>
#include <cstdint>

namespace gazeflow {

// In the order a frame passes them (Fig. 5.1). Whoever runs a stage times it: FaceTracker its
// own, the session graph decoding and the NCC kernel call, the output (host) writing and
// analytics; a stage nobody ran this frame stays 0.
enum class PipelineStage {
  kDecode,         // reading the stereo frame (graph: FrameSource::next / decode)
  kInitialise,     // model creation attempt: detection, stereo, model, atlas load (§4.1-4.2)
  kDetect,         // past rebuild_after: the detections that seed the old model's search
  kBaApply,        // §5.4.2 swap-in of a bundle adjustment due at this frame (may wait for it)
  kPrediction,     // constant-velocity prediction or the re-acquisition hypothesis (§5.1, §1.5)
  kWarp,           // visibility, windows, nearest textures, re-warps and their atlas uploads (§5.1.1)
  kNcc,            // the frame's NCC kernel call (graph; a batch's time when batched)
  kPeaks,          // correspondences: thresholds and the best texture per feature (eq. 5.7)
  kPose,           // RANSAC + LM, both cameras (§5.3)
  kHealth,         // residual history, usage, drops (FeatureHealth, FeatureUsage)
  kReregister,     // re-registering: texture capture and its atlas uploads (§5.2)
  kExtension,      // model extension and the model's bound (§5.4.1)
  kBaSchedule,     // keyframe decision and BA snapshot (§5.4.2; the solve runs off the path)
  kGaze,           // eye jobs and the gaze measurement (chapter 6)
  kAnalytics,      // distraction analytics of the row (host)
  kOutput,         // writing the row (host)
};
inline constexpr int kPipelineStages = static_cast<int>(PipelineStage::kOutput) + 1;

// Short names for tables and JSON, indexed by PipelineStage.
const char* pipeline_stage_name(PipelineStage s);

// Which NCC jobs: the face's features (tracking sizes) or the eyes (chapter 6 sizes).
enum class NccJobKind { kFace, kEye };
inline constexpr int kNccJobKinds = 2;

struct StageTimes {
  std::array<double, kPipelineStages> us{};  // wall time per stage, microseconds

  // Kernel work of the frame's tracking call, by job kind and camera {right, left}.
  std::array<std::array<int, 2>, kNccJobKinds> ncc_jobs{};
  // Candidate centres the kernel evaluated (clipped windows of the valid results).
  std::array<std::array<int64_t, 2>, kNccJobKinds> ncc_candidates{};
  int peaks_examined = 0;                 // face job results looked at for correspondences
  std::array<int, 2> features_tracked{};  // correspondences per camera (before demotion)
  std::array<int, 2> ransac_iterations{};  // hypotheses drawn per camera (§5.3)
  bool reacquire = false;                 // the windows were the wide re-acquisition ones

  double& operator[](PipelineStage s) { return us[static_cast<int>(s)]; }
  double operator[](PipelineStage s) const { return us[static_cast<int>(s)]; }
  double total_us() const {
    double t = 0;
    for (double v : us) t += v;
    return t;
  }
  int total_ncc_jobs() const {
    return ncc_jobs[0][0] + ncc_jobs[0][1] + ncc_jobs[1][0] + ncc_jobs[1][1];
  }
};

// Adds the time since the last mark (or construction) to a stage: one clock read per stage.
class StageClock {
 public:
  using Clock = std::chrono::steady_clock;
  explicit StageClock(StageTimes* times) : times_(times), last_(Clock::now()) {}
  void mark(PipelineStage s) {
    const Clock::time_point now = Clock::now();
    (*times_)[s] += std::chrono::duration<double, std::micro>(now - last_).count();
    last_ = now;
  }
  // Starts the next interval here without charging the time since the last mark to a stage.
  void skip() { last_ = Clock::now(); }

 private:
  StageTimes* times_;
  Clock::time_point last_;
};

}  // namespace gazeflow
