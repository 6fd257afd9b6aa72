// Synthetic truth tables and poses derived from them, shared by the evaluator tests.
#pragma once
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "engine/gaze/zones.h"
#include "engine/geometry/rotation.h"
#include "host/io/poses_csv.h"
#include "host/io/session_fingerprint.h"
#include "host/io/truth_csv.h"
#include "tests/host/temp_tree.h"

namespace gazeflow::testing {

// summary.json text of a complete run of `session` (which gets a stand-in rig.yml when it
// has none, so that it can be fingerprinted) with the JSON members `members` added, e.g.
// "\"frames\": 30, \"init_frame\": 3".
inline std::string run_summary_text(const std::filesystem::path& session, const std::string& members) {
  if (!std::filesystem::exists(session / "rig.yml")) std::ofstream(session / "rig.yml") << "%YAML:1.0\n";
  SessionFingerprint fp;
  if (!fingerprint_session(session.string(), &fp).ok()) return "";
  return "{\"input\": {\"fingerprint\": \"" + fp.hash + "\"}" +
         (members.empty() ? "" : ", " + members) + "}\n";
}

// A head that sweeps yaw over +-70, pitch over +-40 and roll over +-25 degrees at 30 fps
// while translating and moving the eyes, blinking every 3 s for 5 frames and looking at
// zones by yaw.
inline std::vector<TruthRow> make_truth(int n, double fps = 30.0) {
  std::vector<TruthRow> rows;
  for (int i = 0; i < n; ++i) {
    TruthRow r;
    r.frame = i;
    r.time_s = i / fps;
    const double s = static_cast<double>(i) / n;
    r.yaw_deg = 5 + 70 * std::sin(2 * M_PI * 3 * s);
    r.pitch_deg = -3 + 40 * std::sin(2 * M_PI * 5 * s + 0.3);
    r.roll_deg = 2 + 25 * std::sin(2 * M_PI * 7 * s + 1.1);
    r.tx_mm = 20 + 30 * std::sin(2 * M_PI * 2 * s);
    r.ty_mm = -10 + 15 * std::cos(2 * M_PI * 3 * s);
    r.tz_mm = 700 + 50 * std::sin(2 * M_PI * s);
    r.eye_yaw_deg = 15 * std::sin(2 * M_PI * 4 * s);
    r.eye_pitch_deg = -8 * std::cos(2 * M_PI * 6 * s);
    r.eye_open = (i % 90) >= 40 && (i % 90) < 45 ? 0.05 : 0.9;
    r.zone = r.yaw_deg > 30 ? "mirror_left" : r.yaw_deg < -30 ? "mirror_right" : "road_center";
    rows.push_back(r);
  }
  return rows;
}

// The true gaze direction of a truth row (absolute, right camera frame).
inline cv::Vec3d truth_gaze(const TruthRow& t) {
  return rotation_from_ypr({t.yaw_deg, t.pitch_deg, t.roll_deg}) *
         eye_direction_in_head(t.eye_yaw_deg, t.eye_pitch_deg);
}

// What a perfect tracker reports: rotation relative to init_frame, translation of a model
// centre at head-frame offset `offset_mm`, the true gaze (source "eyes"), no pose before
// init_frame.
inline std::vector<PoseRow> poses_from_truth(const std::vector<TruthRow>& truth, int init_frame,
                                             cv::Vec3d offset_mm = {0, 0, 0}) {
  const auto& t0 = truth[init_frame];
  const cv::Matx33d R_init = rotation_from_ypr({t0.yaw_deg, t0.pitch_deg, t0.roll_deg});
  std::vector<PoseRow> poses;
  for (const auto& t : truth) {
    PoseRow p;
    p.frame = t.frame;
    p.time_s = t.time_s;
    p.success = t.frame >= init_frame;
    if (p.success) {
      const cv::Matx33d R = rotation_from_ypr({t.yaw_deg, t.pitch_deg, t.roll_deg});
      const YawPitchRoll rel = ypr_from_rotation(R * R_init.t());
      p.yaw_deg = rel.yaw_deg, p.pitch_deg = rel.pitch_deg, p.roll_deg = rel.roll_deg;
      const cv::Vec3d c = cv::Vec3d(t.tx_mm, t.ty_mm, t.tz_mm) + R * offset_mm;
      p.tx_mm = c[0], p.ty_mm = c[1], p.tz_mm = c[2];
      p.confidence = 1;
      p.n_features = p.n_inliers = 30;
      p.reproj_px = 0.5;
      p.eye_open_right = p.eye_open_left = t.eye_open;
      p.zone = t.zone;
      const cv::Vec3d g = truth_gaze(t);
      p.gaze_o[0] = t.tx_mm, p.gaze_o[1] = t.ty_mm, p.gaze_o[2] = t.tz_mm;
      for (int k = 0; k < 3; ++k) p.gaze_d[k] = g[k];
      p.gaze_source = "eyes";
    }
    poses.push_back(p);
  }
  return poses;
}

// A fresh, empty directory under the system temp dir, unique per test and process,
// removed with everything in it when the object goes out of scope (test::TempTree).
class ScopedDir : public test::TempTree {
 public:
  explicit ScopedDir(const std::string& name) : TempTree("gazeflow_eval_" + name) {}
  const std::filesystem::path& path() const { return root(); }
};

}  // namespace gazeflow::testing
