// Validation and indexing of a BaProblem, shared by every backend: ids to indices, and which
// points, keyframes and observations take part (BaOptions' minimum-observation rules).
#pragma once
#include <string>
#include <vector>

#include "base/status.h"
#include "engine/ba/bundle_adjuster.h"

namespace gazeflow {

struct BaLayout {
  std::vector<int> observation_point;     // per observation: index into BaProblem::points
  std::vector<int> observation_keyframe;  // per observation: index into BaProblem::keyframes
  std::vector<char> observation_used;     // 1: its residual enters eq. 5.21
  std::vector<char> point_free;           // 1: the point is a variable of the problem
  std::vector<char> keyframe_free;        // 1: the keyframe pose is a variable of the problem
  int num_used_observations = 0;
  int num_free_points = 0;
  int num_free_keyframes = 0;
};

// Checks everything a solver relies on and returns an error naming the first offence: the rig
// (finite, positive focal lengths, R a rotation), unique point / keyframe ids, finite values,
// keyframe rotations, at least one fixed keyframe (the gauge), at least one observation, known
// ids and cameras, no duplicate (point, keyframe, camera), every observed point in front of its
// camera, and at least one used observation after the minimum-observation rules.
Status layout_ba_problem(const BaProblem& problem, const BaOptions& options, BaLayout* layout);

// "observation 12 (point 5, keyframe 3, left)": how errors and logs name an observation.
std::string describe_observation(const BaProblem& problem, int index);

}  // namespace gazeflow
