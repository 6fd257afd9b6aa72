// Reads a session directory (docs/formats.md): rig.yml plus left/right frames, either as numbered
// PNG folders or as two cv::VideoCapture-readable videos. Frames come out grey, in order;
// a folder frame's number is the one in its file name (000031.png is frame 31).
#pragma once
#include <memory>
#include <string>

#include <opencv2/videoio.hpp>

#include "engine/geometry/stereo_rig.h"
#include "engine/pipeline/stereo_frame.h"
#include "base/status.h"

namespace gazeflow {

class SessionReader {
 public:
  // Validates rig.yml and both frame sources (the same frame numbers in both folders, no gap
  // in them, sizes equal to the rig's). Errors name the file and the problem. With
  // `allow_gaps` a frame missing in one or both folders is skipped instead (the frames read
  // keep their numbers; missing_frames() counts the skipped ones).
  Status open(const std::string& session_dir, bool allow_gaps = false);

  const StereoRig& rig() const { return rig_; }
  const std::string& dir() const { return dir_; }
  // Frame count (-1 when a video does not report one).
  int frame_count() const { return frames_; }
  bool is_video() const { return video_; }
  // Frame numbers between the first and the last folder frame that are not read (missing in
  // one or both cameras; only with allow_gaps).
  int missing_frames() const { return missing_; }

  // Reads the next frame; false at the end. A read error sets `status` and returns false.
  bool next(StereoFrame* frame, Status* status);

  // Folder sessions only: the next frame's position (false at the end), and reading the
  // frame at a position, safe from several threads at once (each call reads its own files).
  bool claim(int* position);
  Status read_frame(int position, StereoFrame* frame) const;

 private:
  Status read_image(const std::string& path, cv::Mat* grey) const;

  std::string dir_;
  StereoRig rig_;
  bool video_ = false;
  std::vector<std::string> right_files_, left_files_;
  std::vector<int> numbers_;  // frame number of each folder frame
  cv::VideoCapture right_cap_, left_cap_;
  int frames_ = 0;
  int next_ = 0;
  int missing_ = 0;
};

}  // namespace gazeflow
