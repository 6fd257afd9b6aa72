// Translation score: the estimate is the model centre, a point fixed in the head at an
// unknown offset o from the true head centre, so t_est ~ t_gt + R_gt * o. o is fitted by
// least squares and removed before the residual is scored (docs/evaluation.md).
#pragma once
#include <vector>

#include <opencv2/core.hpp>

#include "host/eval/eval_report.h"

namespace gazeflow {

struct TranslationSample {
  cv::Matx33d R_gt;  // absolute true head rotation
  cv::Vec3d t_gt;    // true head centre, right camera frame, mm
  cv::Vec3d t_est;   // estimated model centre, mm
};

TranslationEval translation_errors(const std::vector<TranslationSample>& samples);

}  // namespace gazeflow
