// Validation of the RANSAC options.
#include "engine/pose/ransac.h"

namespace gazeflow {

Status RansacOptions::Check() const {
  auto fail = [](const char* what) { return Status::Error(std::string("RansacOptions: ") + what); };
  if (!(max_residual > 0)) return fail("max_residual must be > 0");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (min_iterations < 0 || min_iterations > max_iterations)
    return fail("min_iterations must be in [0, max_iterations]");
  if (!(confidence > 0 && confidence < 1)) return fail("confidence must be in (0, 1)");
  if (min_inliers < 0) return fail("min_inliers must be >= 0");
  if (!(time_budget_ms >= 0)) return fail("time_budget_ms must be >= 0 (0 = off)");
  return Status::Ok();
}

}  // namespace gazeflow
