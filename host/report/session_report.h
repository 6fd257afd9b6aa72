// The report page of one session (`gazeflow report OUT`): head pose, tracking, the zone
// timeline (thesis Fig. 7.19), dwell and PRC per task (Fig. 7.22), the distraction and fatigue
// events, fatigue (lid closure, PERCLOS, driver state, blink parameters), the evaluation when
// truth is at hand, and the run's settings and speed.
#pragma once
#include "host/report/report_page.h"
#include "host/report/session_inputs.h"

namespace gazeflow::report {

Page session_page(const SessionInputs& in);

}  // namespace gazeflow::report
