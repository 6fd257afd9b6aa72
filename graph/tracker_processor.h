// FrameProcessor over the real per-session pipeline, FaceTracker (chapters 4-5).
#pragma once
#include <memory>

#include "engine/pipeline/face_tracker.h"
#include "graph/frame_processor.h"

namespace gazeflow {

class TrackerProcessor final : public FrameProcessor {
 public:
  // projections: for the gaze stage (null = no gaze); shared sessions pass a locked one.
  static Status Create(const StereoRig& rig, const TrackerOptions& options,
                       ProjectionKernel* projections, std::unique_ptr<TrackerProcessor>* out);

  Status prepare(const StereoFrame& frame, NccKernel& kernel, TrackRequest* request) override {
    return tracker_->prepare(frame, kernel, request);
  }
  Status finish(const StereoFrame& frame, NccKernel& kernel, const TrackRequest& request,
                std::span<const NccResult> results, FrameResult* result) override {
    return tracker_->finish(frame, kernel, request, results, result);
  }
  std::shared_ptr<BackgroundJob> take_background_job() override {
    return tracker_->take_background_job();
  }

  FaceTracker& tracker() { return *tracker_; }
  const FaceTracker& tracker() const { return *tracker_; }

 private:
  explicit TrackerProcessor(std::unique_ptr<FaceTracker> t) : tracker_(std::move(t)) {}
  std::unique_ptr<FaceTracker> tracker_;
};

}  // namespace gazeflow
