// Which features the pose still uses, and which leave when extensions (§5.4.1) would grow the
// model past its bound: the extension features that add least to the model's coverage of the
// head, the closest to another feature first — the thesis' sessions are minutes long and never
// need this; an hour of head turns does.
#pragma once
#include <functional>
#include <span>
#include <vector>

#include "engine/model/face_model.h"
#include "engine/pose/stereo_pose.h"
#include "engine/track/tracked_features.h"

namespace gazeflow {

class FeatureUsage {
 public:
  void reset();  // a new model
  // After a tracked frame: the inliers of `pose` among `used` (the correspondences it was
  // estimated from) were used at `frame`.
  void record(int frame, const TrackedFeatures& used, const StereoPoseResult& pose);
  void forget(int feature_id);  // a feature that left the model

  // The features to remove so that `model` keeps at most max_features. Only extension
  // features leave: the creation features carry the rotation reference (BA holds them, §5.4.2)
  // and are bounded by the creation. Never one in `keep` (those just added). Demoted ones
  // first; then, one at a time, the one nearest to another remaining feature (a duplicate of
  // a surface point the model already covers), so that no view of the head loses its
  // features — least-recently-used order evicted the sides visited rarely, and they had to be
  // extended again, from poses already off (docs/soak.md). Of a close pair the less used
  // leaves: the least recently used (a feature counts as used at its creation), then the
  // fewest frames used, then the oldest id — deterministic.
  std::vector<int> over_budget(const FaceModel& model, int max_features,
                               const std::function<bool(int feature_id)>& demoted,
                               std::span<const int> keep) const;

  int last_used(int feature_id) const;   // -1 when never
  int frames_used(int feature_id) const;

 private:
  struct Use {
    int last = -1;
    int frames = 0;
  };
  std::vector<Use> by_id_;
};

}  // namespace gazeflow
