// rig.yml (docs/formats.md) <-> StereoRig, via cv::FileStorage. Errors name the file and key.
#pragma once
#include <string>

#include "engine/geometry/stereo_rig.h"
#include "base/status.h"

namespace gazeflow {

// Loads and checks (check_rig) a rig.
Status load_rig(const std::string& path, StereoRig* rig);
// Finite values, positive focal lengths, K's form, a proper rotation R and a plausible
// baseline; the error names `path` and the key.
Status check_rig(const StereoRig& rig, const std::string& path);
Status save_rig(const std::string& path, const StereoRig& rig);  // atomic

}  // namespace gazeflow
