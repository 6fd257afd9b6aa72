// driver_state_name.
#include "engine/analytics/driver_state.h"

namespace gazeflow {

const char* driver_state_name(DriverState state) {
  switch (state) {
    case DriverState::kUnknown: return "unknown";
    case DriverState::kAlert: return "alert";
    case DriverState::kDistracted: return "distracted";
    case DriverState::kDrowsy: return "drowsy";
    case DriverState::kAsleep: return "asleep";
    case DriverState::kUnresponsive: return "unresponsive";
  }
  return "unknown";
}

}  // namespace gazeflow
