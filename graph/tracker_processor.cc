// FaceTracker adapter for the session graph.
#include "graph/tracker_processor.h"

namespace gazeflow {

Status TrackerProcessor::Create(const StereoRig& rig, const TrackerOptions& options,
                                ProjectionKernel* projections,
                                std::unique_ptr<TrackerProcessor>* out) {
  std::unique_ptr<FaceTracker> tracker;
  if (Status s = FaceTracker::Create(rig, options, projections, &tracker); !s.ok()) return s;
  out->reset(new TrackerProcessor(std::move(tracker)));
  return Status::Ok();
}

}  // namespace gazeflow
