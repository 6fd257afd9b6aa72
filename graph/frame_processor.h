// The per-session stateful stage a session graph drives, split around the NCC kernel like
// FaceTracker (engine/pipeline/face_tracker.h) so that kernel work can be batched across
// sessions. TrackerProcessor adapts FaceTracker; tests use fakes.
#pragma once
#include <memory>
#include <span>

#include "engine/pipeline/background_job.h"
#include "engine/pipeline/face_tracker.h"
#include "engine/pipeline/frame_result.h"
#include "engine/pipeline/stereo_frame.h"
#include "kernels/ncc.h"

namespace gazeflow {

// The graph calls prepare(n), then (after the kernel ran request->jobs on the images
// {frame.right, frame.left}) finish(n), then prepare(n + 1): never concurrently, always in
// frame order. `kernel` is either shared with other sessions (thread-safe, see LockedKernel)
// or the session's own (SessionSpec::kernel), the same one on every call. A
// Status error (kernel, atlas) stops the session with that error, as does an exception.
class FrameProcessor {
 public:
  virtual ~FrameProcessor() = default;
  virtual Status prepare(const StereoFrame& frame, NccKernel& kernel, TrackRequest* request) = 0;
  virtual Status finish(const StereoFrame& frame, NccKernel& kernel, const TrackRequest& request,
                        std::span<const NccResult> results, FrameResult* result) = 0;
  // Work the last finish() handed off the frame path (bundle adjustment); the graph runs it
  // on its background node. Null when none.
  virtual std::shared_ptr<BackgroundJob> take_background_job() { return nullptr; }
};

}  // namespace gazeflow
