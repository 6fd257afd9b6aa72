// Session directory frames for the session graph.
#include "host/run/reader_source.h"

#include <algorithm>

#include "host/run/interrupt.h"

namespace gazeflow {

bool ReaderSource::next(StereoFrame* frame, Status* status) {
  *status = Status::Ok();
  if (max_frames_ >= 0 && produced_ >= max_frames_) return false;
  // SIGINT / SIGTERM: the session ends here; the frames already read still finish.
  if (interrupt_signal()) return false;
  if (!reader_.next(frame, status)) return false;
  ++produced_;
  return true;
}

bool ReaderSource::claim(int* claim, Status* status) {
  *status = Status::Ok();
  if (max_frames_ >= 0 && produced_ >= max_frames_) return false;
  if (interrupt_signal()) return false;
  if (!reader_.claim(claim)) return false;
  ++produced_;
  return true;
}

Status ReaderSource::decode(int claim, StereoFrame* frame) {
  return reader_.read_frame(claim, frame);
}

int ReaderSource::frame_count() const {
  const int n = reader_.frame_count();
  if (max_frames_ < 0) return n;
  return n < 0 ? -1 : std::min(n, max_frames_);
}

}  // namespace gazeflow
