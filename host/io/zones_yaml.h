// zones.yml (docs/formats.md) <-> fixation zones, and the default truck-cabin layout (§6.1.6,
// §7.5.1) used when a session has no zones.yml.
#pragma once
#include <string>
#include <vector>

#include "engine/gaze/zones.h"
#include "base/status.h"

namespace gazeflow {

// Default cabin: left-hand-drive truck, stereo rig over the dashboard behind the wheel,
// the driver's head about 750 mm from the right camera on its optical axis, the rig
// looking up at the head by kCabinCameraTiltDeg. Centres in the right camera frame.
constexpr double kCabinCameraTiltDeg = 18.0;
std::vector<Zone> default_cabin_zones();

// Reads a `zones` sequence; errors name the file and the offending item/key.
Status load_zones(const std::string& path, std::vector<Zone>* zones);
Status save_zones(const std::string& path, const std::vector<Zone>& zones);  // atomic

}  // namespace gazeflow
