// Fixation-zone score: accuracy over frames whose truth names a zone and whose eyes are open
// (and over every frame with a true zone), and the confusion matrix (truth rows x estimate
// columns) over all frames given.
#pragma once
#include <string>
#include <vector>

#include "host/eval/eval_report.h"

namespace gazeflow {

// truth[i], est[i], eyes_open[i] per timeline frame; "" means no zone. `accuracy` counts the
// frames with eyes_open[i], `accuracy_all_frames` all of them. `available` is left false.
ZoneEval zone_confusion(const std::vector<std::string>& truth, const std::vector<std::string>& est,
                        const std::vector<bool>& eyes_open);

}  // namespace gazeflow
