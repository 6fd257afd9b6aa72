// Constant-velocity prediction of the head pose from the last two tracked poses (§5.1): where
// the tracker places its search windows and warps its textures to.
#pragma once
#include <utility>
#include <vector>

#include "engine/pose/pose.h"

namespace gazeflow {

class PosePredictor {
 public:
  // Forgets the history: the next predictions are `pose` until another one is added.
  void reset(int frame, const Pose& pose);
  // A tracked pose of `frame` (frames ascending).
  void add(int frame, const Pose& pose);
  bool empty() const { return history_.empty(); }
  // The last tracked pose and its frame; only when !empty().
  const Pose& last() const { return history_.back().second; }
  int last_frame() const { return history_.back().first; }

  // The pose at `frame`: the last pose moved on by the last inter-frame motion, scaled by
  // the frames elapsed (at most 3x: a longer gap is a loss, not a motion to extrapolate).
  Pose predict(int frame) const;

 private:
  std::vector<std::pair<int, Pose>> history_;  // at most the last two (frame, pose)
};

}  // namespace gazeflow
