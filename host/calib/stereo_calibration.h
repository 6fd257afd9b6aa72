// `gazeflow calibrate`: stereo rig calibration from chessboard pairs (docs/calibration.md).
// Per-camera cv::calibrateCamera gives initial intrinsics, then cv::stereoCalibrate with the
// RIGHT camera first refines everything and gives X_left = R * X_right + T (docs/formats.md).
#pragma once
#include <string>
#include <vector>

#include "base/status.h"
#include "engine/geometry/stereo_rig.h"
#include "host/calib/board_observations.h"

namespace gazeflow {

struct StereoCalibrationOptions {
  cv::Size board{9, 6};    // inner corners, columns x rows
  double square_mm = 25;   // side of one square; sets the unit of T
  int every = 10;          // video input: use every N-th frame
  double fps = 0;          // rig.yml fps; 0 = the video's rate, or 30 for images
  Status Check() const;
};

// Where the pairs come from: both globs, or both videos.
struct StereoCalibrationInput {
  std::string left_glob, right_glob;
  std::string left_video, right_video;
};

inline constexpr int kMinCalibrationPairs = 3;

struct StereoCalibrationResult {
  StereoRig rig;
  int pairs_seen = 0;
  std::vector<std::string> used;  // good pairs, in input order
  std::vector<std::string> bad;   // skipped pairs and why
  double rms_right_px = 0, rms_left_px = 0;  // per-camera calibrateCamera RMS
  double rms_px = 0;                         // stereoCalibrate RMS over both views
  std::vector<double> pair_rms_px;           // per used pair, both views
  // Mean distance (px) of undistorted corners to the epipolar line of their match in the
  // other view, over both directions (cv::computeCorrespondEpilines).
  double epipolar_px = 0;
  double baseline_mm = 0;  // |T|
};

// Calibrates from collected observations; an error below kMinCalibrationPairs good pairs.
Status calibrate_stereo(const BoardObservations& obs, const StereoCalibrationOptions& options,
                        StereoCalibrationResult* result);

// Reads the input, calibrates, and writes rig.yml atomically to out_path; on any error
// nothing is written and an existing file is left as it was.
Status calibrate_to_file(const StereoCalibrationInput& input,
                         const StereoCalibrationOptions& options, const std::string& out_path,
                         StereoCalibrationResult* result);

}  // namespace gazeflow
