// Constant-velocity pose prediction, rotation through axis-angle.
#include "engine/track/pose_predictor.h"

#include <algorithm>

#include <opencv2/calib3d.hpp>

namespace gazeflow {

void PosePredictor::reset(int frame, const Pose& pose) { history_.assign(1, {frame, pose}); }

void PosePredictor::add(int frame, const Pose& pose) {
  history_.emplace_back(frame, pose);
  if (history_.size() > 2) history_.erase(history_.begin());
}

Pose PosePredictor::predict(int frame) const {
  const auto& [f2, p2] = history_.back();
  if (history_.size() < 2) return p2;
  const auto& [f1, p1] = history_[history_.size() - 2];
  const double k = std::min(3.0, double(frame - f2) / std::max(1, f2 - f1));
  cv::Vec3d w;
  cv::Rodrigues(p2.R * p1.R.t(), w);
  cv::Matx33d dR;
  cv::Rodrigues(w * k, dR);
  return {dR * p2.R, p2.t + k * (p2.t - p1.t)};
}

}  // namespace gazeflow
