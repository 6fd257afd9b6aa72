// Gaze direction and eye-openness errors.
#include "host/eval/gaze_metrics.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "engine/gaze/zones.h"
#include "host/eval/rotation_metrics.h"

namespace gazeflow {

cv::Vec3d true_gaze_direction(const TruthRow& t) {
  return truth_rotation(t) * eye_direction_in_head(t.eye_yaw_deg, t.eye_pitch_deg);
}

double direction_angle_deg(const cv::Vec3d& a, const cv::Vec3d& b) {
  const double na = cv::norm(a), nb = cv::norm(b);
  if (!(na > 0 && nb > 0) || !std::isfinite(na) || !std::isfinite(nb)) return std::nan("");
  // atan2 of |a x b| and a.b stays accurate for small angles, where acos(a.b) does not.
  return std::atan2(cv::norm(a.cross(b)), a.dot(b)) * 180.0 / M_PI;
}

const char* gaze_vertical(double eye_pitch_deg) {
  if (std::isnan(eye_pitch_deg)) return nullptr;
  // eye_direction_in_head's y is sin(pitch), and the camera's y points down.
  if (eye_pitch_deg >= kGazeVerticalDeg) return "down";
  if (eye_pitch_deg <= -kGazeVerticalDeg) return "up";
  return "level";
}

GazeEval gaze_scores(const std::vector<GazeErrorSample>& samples) {
  GazeEval g;
  std::vector<double> all;
  std::map<std::string, std::vector<double>> by_source;
  // All three keys, even empty, so eval.json has the same shape for every session.
  std::map<std::string, std::vector<double>> by_vertical{{"down", {}}, {"level", {}}, {"up", {}}};
  for (const GazeErrorSample& s : samples) {
    all.push_back(s.error_deg);
    if (!s.source.empty()) by_source[s.source].push_back(s.error_deg);
    if (const char* v = gaze_vertical(s.true_eye_pitch_deg)) by_vertical[v].push_back(s.error_deg);
  }
  g.error_deg = summarize_errors(std::move(all));
  for (auto& [source, errors] : by_source) g.by_source[source] = summarize_errors(std::move(errors));
  for (auto& [dir, errors] : by_vertical) g.by_vertical[dir] = summarize_errors(std::move(errors));
  return g;
}

EyeOpenEval eye_open_error(const std::vector<double>& truth_open,
                           const std::vector<double>& est_open) {
  EyeOpenEval e;
  double sum = 0;
  const size_t n = std::min(truth_open.size(), est_open.size());
  for (size_t i = 0; i < n; ++i) {
    if (std::isnan(est_open[i])) continue;
    sum += std::fabs(est_open[i] - truth_open[i]);
    ++e.frames;
  }
  if (e.frames > 0) e.mean_abs_err = sum / e.frames;
  return e;
}

}  // namespace gazeflow
