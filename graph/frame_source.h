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

  // Sources whose frames decode independently of each other (image folders) split next()
  // in two, so that the graph decodes several frames at once ahead of tracking: claim()
  // takes the next frame's place, called like next() (one thread at a time, in order, must
  // not throw) and cheap; decode() then reads that frame and may run on any thread,
  // concurrently for different claims. A source that does not split keeps the defaults and
  // is read through next() alone.
  virtual bool splits_decoding() const { return false; }
  // The next frame's claim (>= 0); false at the end or on an error (`status` set).
  virtual bool claim(int* /*claim*/, Status* status) {
    *status = Status::Error("this frame source does not split decoding");
    return false;
  }
  // Reads the claimed frame; an error names the file.
  virtual Status decode(int /*claim*/, StereoFrame* /*frame*/) {
    return Status::Error("this frame source does not split decoding");
  }
};

}  // namespace gazeflow
