// Fixation-zone score: accuracy over frames whose truth names a zone, and the confusion
// matrix (truth rows x estimate columns) over all frames given.
#pragma once
#include <string>
#include <vector>

#include "host/eval/eval_report.h"

namespace gazeflow {

// truth[i], est[i] per timeline frame; "" means no zone. `available` is left false.
ZoneEval zone_confusion(const std::vector<std::string>& truth,
                        const std::vector<std::string>& est);

}  // namespace gazeflow
