// The driver's state at a frame, from the fatigue and distraction measures (docs/analytics.md
// "Driver state").
#pragma once

namespace gazeflow {

enum class DriverState { kUnknown, kAlert, kDistracted, kDrowsy, kAsleep, kUnresponsive };

// "unknown", "alert", "distracted", "drowsy", "asleep", "unresponsive".
const char* driver_state_name(DriverState state);

}  // namespace gazeflow
