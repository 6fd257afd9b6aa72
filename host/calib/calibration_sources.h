// Where calibration pairs come from: two glob(3) patterns of image files, paired by sorted
// file name, or two videos sampled every N-th frame. Each pair goes into BoardObservations.
#pragma once
#include <string>
#include <vector>

#include "host/calib/board_observations.h"
#include "base/status.h"

namespace gazeflow {

// Files matching `pattern`, sorted by name (byte order); an error when nothing matches.
Status glob_sorted(const std::string& pattern, std::vector<std::string>* files);

// Pairs the i-th left file with the i-th right file; an error when the counts differ or a
// file cannot be read.
Status add_image_pairs(const std::string& left_glob, const std::string& right_glob,
                       BoardObservations* obs);

// Uses frames 0, every, 2*every, ... of both videos until either ends. *fps gets the
// container's frame rate (0 when it reports none).
Status add_video_pairs(const std::string& left_video, const std::string& right_video, int every,
                       BoardObservations* obs, double* fps);

}  // namespace gazeflow
