// Zone confusion matrix, accuracy and per-zone recall / precision.
#include "host/eval/zone_metrics.h"

#include <algorithm>
#include <cmath>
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
  auto open_confusion = z.confusion;  // the same over the eyes-open frames only
  const size_t n = std::min({truth.size(), est.size(), eyes_open.size()});
  for (size_t i = 0; i < n; ++i) {
    ++z.confusion[index(truth[i])][index(est[i])];
    // With the eyes closed the gaze is held or guessed: that is not what zone accuracy measures.
    if (eyes_open[i]) ++open_confusion[index(truth[i])][index(est[i])];
    if (truth[i].empty()) continue;
    const bool right = est[i] == truth[i];
    ++z.all_frames;
    z.all_correct += right;
    if (!eyes_open[i]) continue;
    ++z.frames;
    z.correct += right;
  }
  if (z.frames > 0) z.accuracy = static_cast<double>(z.correct) / z.frames;
  if (z.all_frames > 0) z.accuracy_all_frames = static_cast<double>(z.all_correct) / z.all_frames;
  zone_recall_precision(open_confusion, &z);
  return z;
}

void zone_recall_precision(const std::vector<std::vector<int>>& confusion, ZoneEval* z) {
  z->per_zone.clear();
  z->min_recall = std::nan("");
  z->min_recall_zone.clear();
  const size_t n = std::min(z->labels.size(), confusion.size());
  // The last label is kNoZone: "no zone" is not a class the classifier is scored on, but an
  // estimated zone on a true no-zone frame still counts against that zone's precision.
  for (size_t i = 0; i + 1 < n; ++i) {
    ZoneRecall& s = z->per_zone[z->labels[i]];
    for (size_t j = 0; j < confusion[i].size(); ++j) s.frames += confusion[i][j];
    for (size_t r = 0; r < n; ++r)
      if (i < confusion[r].size()) s.estimated += confusion[r][i];
    s.correct = i < confusion[i].size() ? confusion[i][i] : 0;
    if (s.frames > 0) s.recall = static_cast<double>(s.correct) / s.frames;
    if (s.estimated > 0) s.precision = static_cast<double>(s.correct) / s.estimated;
    // NaN (no zone yet) compares false; after that strictly lower, so a tie keeps the zone
    // first by name.
    if (s.frames >= kMinRecallFrames && !(s.recall >= z->min_recall)) {
      z->min_recall = s.recall;
      z->min_recall_zone = z->labels[i];
    }
  }
}

}  // namespace gazeflow
