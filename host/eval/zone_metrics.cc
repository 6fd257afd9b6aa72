// Zone confusion matrix and accuracy.
#include "host/eval/zone_metrics.h"

#include <algorithm>
#include <set>

namespace gazeflow {

ZoneEval zone_confusion(const std::vector<std::string>& truth, const std::vector<std::string>& est,
                        const std::vector<bool>& eyes_open) {
  ZoneEval z;
  std::set<std::string> names;
  for (const auto& n : truth)
    if (!n.empty()) names.insert(n);
  for (const auto& n : est)
    if (!n.empty()) names.insert(n);
  z.labels.assign(names.begin(), names.end());
  z.labels.push_back(kNoZone);
  auto index = [&](const std::string& n) {
    if (n.empty()) return static_cast<int>(z.labels.size()) - 1;
    return static_cast<int>(std::lower_bound(z.labels.begin(), z.labels.end() - 1, n) -
                            z.labels.begin());
  };
  z.confusion.assign(z.labels.size(), std::vector<int>(z.labels.size(), 0));
  const size_t n = std::min({truth.size(), est.size(), eyes_open.size()});
  for (size_t i = 0; i < n; ++i) {
    ++z.confusion[index(truth[i])][index(est[i])];
    if (truth[i].empty()) continue;
    const bool right = est[i] == truth[i];
    ++z.all_frames;
    z.all_correct += right;
    // With the eyes closed the gaze is held or guessed: that is not what zone accuracy measures.
    if (!eyes_open[i]) continue;
    ++z.frames;
    z.correct += right;
  }
  if (z.frames > 0) z.accuracy = static_cast<double>(z.correct) / z.frames;
  if (z.all_frames > 0) z.accuracy_all_frames = static_cast<double>(z.all_correct) / z.all_frames;
  return z;
}

}  // namespace gazeflow
