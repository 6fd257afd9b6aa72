// Names of the tracker states for progress lines and logs.
#include "engine/pipeline/frame_result.h"

namespace gazeflow {

const char* tracker_state_name(TrackerState s) {
  switch (s) {
    case TrackerState::kInitialising: return "initialising";
    case TrackerState::kTracking: return "tracking";
    case TrackerState::kLost: return "lost";
    case TrackerState::kReacquiring: return "re-acquiring";
  }
  return "?";
}

}  // namespace gazeflow
