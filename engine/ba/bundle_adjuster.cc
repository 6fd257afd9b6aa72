// The backend-independent part of the bundle adjuster: option checks and names.
#include "engine/ba/bundle_adjuster.h"

#include <cmath>

namespace gazeflow {

BundleAdjuster::~BundleAdjuster() = default;

Status BaOptions::Check() const {
  auto fail = [](const std::string& what) { return Status::Error("BaOptions: " + what); };
  if (loss != BaLoss::kTrivial && loss != BaLoss::kHuber && loss != BaLoss::kCauchy)
    return fail("unknown loss");
  if (loss != BaLoss::kTrivial && !(loss_scale_px > 0 && std::isfinite(loss_scale_px)))
    return fail("loss_scale_px must be finite and > 0 for a robust loss");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  for (const auto& [name, v] : {std::pair{"function_tolerance", function_tolerance},
                                std::pair{"gradient_tolerance", gradient_tolerance},
                                std::pair{"parameter_tolerance", parameter_tolerance}}) {
    if (!(v >= 0 && std::isfinite(v))) return fail(std::string(name) + " must be finite and >= 0");
  }
  if (linear_solver != BaLinearSolver::kDenseSchur && linear_solver != BaLinearSolver::kSparseSchur)
    return fail("unknown linear_solver");
  if (num_threads < 1) return fail("num_threads must be >= 1");
  if (min_observations_per_point < 1) return fail("min_observations_per_point must be >= 1");
  if (min_observations_per_keyframe < 1) return fail("min_observations_per_keyframe must be >= 1");
  return Status::Ok();
}

const char* to_string(BaTermination termination) {
  switch (termination) {
    case BaTermination::kConverged:
      return "converged";
    case BaTermination::kMaxIterations:
      return "max_iterations";
    case BaTermination::kFailed:
      return "failed";
  }
  return "unknown";
}

}  // namespace gazeflow
