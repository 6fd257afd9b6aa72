// rig.yml (FORMATS.md) <-> StereoRig, via cv::FileStorage. Errors name the file and key.
#pragma once
#include <string>

#include "engine/geometry/stereo_rig.h"
#include "base/status.h"

namespace gazeflow {

Status load_rig(const std::string& path, StereoRig* rig);
Status save_rig(const std::string& path, const StereoRig& rig);  // atomic

}  // namespace gazeflow
