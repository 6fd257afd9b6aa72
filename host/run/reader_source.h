// FrameSource over a session directory (SessionReader), optionally cut after N frames.
#pragma once
#include "graph/frame_source.h"
#include "host/io/session_reader.h"

namespace gazeflow {

class ReaderSource final : public FrameSource {
 public:
  // `reader` must be open and outlive this source. max_frames < 0: every frame.
  ReaderSource(SessionReader& reader, int max_frames) : reader_(reader), max_frames_(max_frames) {}

  bool next(StereoFrame* frame, Status* status) override;
  int frame_count() const override;
  // Folder sessions decode several frames at once (the PNG decoder is the CPU path's limit).
  bool splits_decoding() const override { return !reader_.is_video(); }
  bool claim(int* claim, Status* status) override;
  Status decode(int claim, StereoFrame* frame) override;

 private:
  SessionReader& reader_;
  int max_frames_;
  int produced_ = 0;
};

}  // namespace gazeflow
