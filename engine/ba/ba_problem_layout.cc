// Problem validation for bundle adjustment: every check a solver would otherwise crash or
// silently misbehave on, reported as a Status that names the offending item.
#include "engine/ba/ba_problem_layout.h"

#include <cmath>
#include <set>
#include <sstream>
#include <tuple>
#include <unordered_map>

namespace gazeflow {
namespace {

// Tolerance on |R R^T - I| (max norm) for a matrix to count as a rotation. Poses come from LM
// and SVD projections, orthonormal to ~1e-12; 1e-6 only rejects what is not a rotation at all.
constexpr double kRotationTolerance = 1e-6;

template <int M, int N>
bool finite(const cv::Matx<double, M, N>& m) {
  for (int i = 0; i < M * N; ++i)
    if (!std::isfinite(m.val[i])) return false;
  return true;
}
bool finite(const cv::Vec3d& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

bool is_rotation(const cv::Matx33d& R) {
  if (!finite(R)) return false;
  return cv::norm(R * R.t() - cv::Matx33d::eye(), cv::NORM_INF) < kRotationTolerance &&
         cv::determinant(R) > 0;
}

const char* camera_name(Camera c) { return c == Camera::kRight ? "right" : "left"; }

Status check_camera(const CameraIntrinsics& cam, const char* name) {
  const std::string what = std::string("BaProblem: rig ") + name + " camera ";
  if (!finite(cam.K) || !finite(cam.D)) return Status::Error(what + "has non-finite K or D");
  if (!(cam.K(0, 0) > 0 && cam.K(1, 1) > 0))
    return Status::Error(what + "needs positive focal lengths fx, fy");
  if (cam.K(1, 0) != 0 || cam.K(2, 0) != 0 || cam.K(2, 1) != 0 || cam.K(2, 2) != 1)
    return Status::Error(what + "K must be upper triangular with K(2,2) = 1");
  return Status::Ok();
}

Status check_rig(const StereoRig& rig) {
  if (Status s = check_camera(rig.right, "right"); !s.ok()) return s;
  if (Status s = check_camera(rig.left, "left"); !s.ok()) return s;
  if (!is_rotation(rig.R)) return Status::Error("BaProblem: rig R is not a rotation");
  if (!finite(rig.T)) return Status::Error("BaProblem: rig T is not finite");
  return Status::Ok();
}

}  // namespace

std::string describe_observation(const BaProblem& problem, int index) {
  const BaObservation& o = problem.observations[index];
  std::ostringstream s;
  s << "observation " << index << " (point " << o.point_id << ", keyframe " << o.keyframe_id << ", "
    << (o.camera == Camera::kRight  ? "right"
        : o.camera == Camera::kLeft ? "left"
                                    : "?")
    << ")";
  return s.str();
}

Status layout_ba_problem(const BaProblem& problem, const BaOptions& options, BaLayout* layout) {
  if (!layout) return Status::Error("layout_ba_problem: null output");
  *layout = BaLayout{};
  auto fail = [](const std::string& what) { return Status::Error("BaProblem: " + what); };
  if (Status s = check_rig(problem.rig); !s.ok()) return s;

  std::unordered_map<int, int> point_index, keyframe_index;
  for (size_t i = 0; i < problem.points.size(); ++i) {
    const BaPoint& p = problem.points[i];
    if (!point_index.emplace(p.id, static_cast<int>(i)).second)
      return fail("duplicate point id " + std::to_string(p.id));
    if (!finite(p.X_model))
      return fail("point " + std::to_string(p.id) + " has a non-finite X_model");
  }
  bool any_fixed = false;
  for (size_t k = 0; k < problem.keyframes.size(); ++k) {
    const BaKeyframe& kf = problem.keyframes[k];
    if (!keyframe_index.emplace(kf.id, static_cast<int>(k)).second)
      return fail("duplicate keyframe id " + std::to_string(kf.id));
    if (!finite(kf.right_from_model.t))
      return fail("keyframe " + std::to_string(kf.id) + " has a non-finite translation");
    if (!is_rotation(kf.right_from_model.R))
      return fail("keyframe " + std::to_string(kf.id) + ": right_from_model.R is not a rotation");
    any_fixed = any_fixed || kf.fixed;
  }
  // §5.4.2 gauge: without a fixed keyframe a rigid motion of the whole model (and the inverse on
  // every pose) leaves eq. 5.21 unchanged, and the model's reference frame would drift.
  if (!any_fixed)
    return fail("no fixed keyframe: mark the creation keyframe fixed to anchor the model frame");
  if (problem.observations.empty()) return fail("no observations");

  const int n_obs = static_cast<int>(problem.observations.size());
  layout->observation_point.resize(n_obs);
  layout->observation_keyframe.resize(n_obs);
  std::vector<int> point_observations(problem.points.size(), 0);
  std::set<std::tuple<int, int, int>> seen;
  for (int j = 0; j < n_obs; ++j) {
    const BaObservation& o = problem.observations[j];
    if (o.camera != Camera::kRight && o.camera != Camera::kLeft)
      return fail(describe_observation(problem, j) + ": unknown camera");
    const auto pi = point_index.find(o.point_id);
    if (pi == point_index.end())
      return fail(describe_observation(problem, j) + ": unknown point id " +
                  std::to_string(o.point_id));
    const auto ki = keyframe_index.find(o.keyframe_id);
    if (ki == keyframe_index.end())
      return fail(describe_observation(problem, j) + ": unknown keyframe id " +
                  std::to_string(o.keyframe_id));
    if (!std::isfinite(o.pixel.x) || !std::isfinite(o.pixel.y))
      return fail(describe_observation(problem, j) + ": non-finite pixel");
    if (!seen.emplace(o.point_id, o.keyframe_id, static_cast<int>(o.camera)).second)
      return fail(describe_observation(problem, j) + ": duplicate of an earlier observation");
    const cv::Vec3d X_cam = to_camera_frame(
        problem.rig, o.camera,
        problem.keyframes[ki->second].right_from_model.apply(problem.points[pi->second].X_model));
    if (!(X_cam[2] > 0))
      return fail(describe_observation(problem, j) + ": the point is not in front of the " +
                  camera_name(o.camera) + " camera");
    layout->observation_point[j] = pi->second;
    layout->observation_keyframe[j] = ki->second;
    ++point_observations[pi->second];
  }

  // A free point with too few observations is left out entirely (BaOptions).
  std::vector<char> point_in(problem.points.size(), 0);
  for (size_t i = 0; i < problem.points.size(); ++i) {
    point_in[i] = problem.points[i].fixed
                      ? point_observations[i] > 0
                      : point_observations[i] >= options.min_observations_per_point;
  }
  layout->observation_used.assign(n_obs, 0);
  std::vector<int> keyframe_observations(problem.keyframes.size(), 0);
  for (int j = 0; j < n_obs; ++j) {
    if (!point_in[layout->observation_point[j]]) continue;
    layout->observation_used[j] = 1;
    ++layout->num_used_observations;
    ++keyframe_observations[layout->observation_keyframe[j]];
  }
  if (layout->num_used_observations == 0)
    return fail("no observation enters the problem: every free point has fewer than " +
                std::to_string(options.min_observations_per_point) + " observations");

  layout->point_free.assign(problem.points.size(), 0);
  for (size_t i = 0; i < problem.points.size(); ++i) {
    layout->point_free[i] = point_in[i] && !problem.points[i].fixed;
    layout->num_free_points += layout->point_free[i];
  }
  layout->keyframe_free.assign(problem.keyframes.size(), 0);
  for (size_t k = 0; k < problem.keyframes.size(); ++k) {
    layout->keyframe_free[k] = !problem.keyframes[k].fixed &&
                               keyframe_observations[k] >= options.min_observations_per_keyframe;
    layout->num_free_keyframes += layout->keyframe_free[k];
  }
  return Status::Ok();
}

}  // namespace gazeflow
