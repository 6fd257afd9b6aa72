// Rotation scores: the ground truth made relative to the model-creation pose, and the
// per-angle binned mean absolute error of thesis Table 7.1 (§7.4.4).
#pragma once
#include <vector>

#include <opencv2/core.hpp>

#include "engine/geometry/rotation.h"
#include "host/eval/eval_report.h"
#include "host/io/truth_csv.h"

namespace gazeflow {

// Absolute head rotation of a truth row (head frame -> right camera).
cv::Matx33d truth_rotation(const TruthRow& r);
// R_gt_rel(t) = R_gt(t) * R_gt(init)^T: the rotation since model creation, which is what
// poses.csv reports (docs/formats.md).
cv::Matx33d relative_rotation(const cv::Matx33d& R_t, const cv::Matx33d& R_init);

// Empty Table 7.1 rows (bins and thesis values with BA) for each angle.
std::vector<BinError> thesis_yaw_bins();
std::vector<BinError> thesis_pitch_bins();
std::vector<BinError> thesis_roll_bins();

// Accumulates one frame: |true_deg| picks the bin, |est_deg - true_deg| (wrapped) is the
// error. Angles outside every bin are not counted.
// Return to frontal after the widest excursion (FrontalReturnEval): true_angle_deg[i] is the
// true relative rotation of frame i after init, err_deg[i] its geodesic error (NaN: no pose).
FrontalReturnEval frontal_return(const std::vector<double>& true_angle_deg,
                                 const std::vector<double>& err_deg, const EvalOptions& options);

class BinAccumulator {
 public:
  explicit BinAccumulator(std::vector<BinError> bins);
  void add(double true_deg, double est_deg);
  std::vector<BinError> result() const;

 private:
  std::vector<BinError> bins_;
  std::vector<double> sums_;
};

}  // namespace gazeflow
