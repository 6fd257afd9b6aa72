// Fixation-zone score: accuracy over frames whose truth names a zone and whose eyes are open
// (and over every frame with a true zone), the confusion matrix (truth rows x estimate
// columns) over all frames given, and each zone's recall and precision with the eyes open.
#pragma once
#include <string>
#include <vector>

#include "host/eval/eval_report.h"

namespace gazeflow {

// truth[i], est[i], eyes_open[i] per timeline frame; "" means no zone. `accuracy` counts the
// frames with eyes_open[i], `accuracy_all_frames` all of them; `per_zone` and `min_recall`
// come from the confusion of the eyes-open frames (zone_recall_precision). `available` is left
// false.
ZoneEval zone_confusion(const std::vector<std::string>& truth, const std::vector<std::string>& est,
                        const std::vector<bool>& eyes_open);

// Fills z->per_zone, min_recall and min_recall_zone from `confusion` (rows truth, columns
// estimate, indexed like z->labels with kNoZone last): a zone's recall is its diagonal cell
// over its row, its precision the same cell over its column, true kNoZone frames included.
void zone_recall_precision(const std::vector<std::vector<int>>& confusion, ZoneEval* z);

}  // namespace gazeflow
