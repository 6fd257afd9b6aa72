// Where a session graph gets its stereo frames: a session directory (host/run), the simulator
// or frames held in memory. Called from one thread at a time, in frame order.
#pragma once
#include "engine/pipeline/stereo_frame.h"
#include "base/status.h"

namespace gazeflow {

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Produces the next frame; false at the end of the session, or on a read error with
  // `status` set (the message names the file). Must not throw.
  virtual bool next(StereoFrame* frame, Status* status) = 0;
  // Frames this source will produce, for progress (-1 when unknown, e.g. some videos).
  virtual int frame_count() const = 0;
};

}  // namespace gazeflow
