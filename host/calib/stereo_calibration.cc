// Mono then stereo calibration, epipolar error, and the rig.yml output.
#include "host/calib/stereo_calibration.h"

#include <cmath>

#include <opencv2/calib3d.hpp>

#include "host/calib/calibration_sources.h"
#include "host/calib/chessboard.h"
#include "host/io/rig_yaml.h"

namespace gazeflow {
namespace {

constexpr double kDefaultImageFps = 30.0;

// Mean |a x + b y + c| of `points` to the lines (normalised by computeCorrespondEpilines)
// induced by their matches `from` in the other image (1 = the first stereoCalibrate camera).
double mean_epipolar_distance(const std::vector<cv::Point2f>& from, int which_image,
                              const cv::Mat& F, const std::vector<cv::Point2f>& points) {
  std::vector<cv::Vec3f> lines;
  cv::computeCorrespondEpilines(from, which_image, F, lines);
  double sum = 0;
  for (size_t i = 0; i < points.size(); ++i)
    sum += std::fabs(lines[i][0] * points[i].x + lines[i][1] * points[i].y + lines[i][2]);
  return sum / static_cast<double>(points.size());
}

std::vector<cv::Point2f> undistort(const std::vector<cv::Point2f>& pts, const cv::Mat& K,
                                   const cv::Mat& D) {
  std::vector<cv::Point2f> out;
  cv::undistortPoints(pts, out, K, D, cv::noArray(), K);  // back to pixels of an ideal camera
  return out;
}

template <int R, int C>
cv::Matx<double, R, C> to_matx(const cv::Mat& m) {
  cv::Mat d;
  m.convertTo(d, CV_64F);
  return cv::Matx<double, R, C>(reinterpret_cast<const double*>(d.reshape(1, R).clone().data));
}

}  // namespace

Status StereoCalibrationOptions::Check() const {
  if (board.width < 2 || board.height < 2)
    return Status::Error("board must have at least 2x2 inner corners");
  if (!(square_mm > 0) || !std::isfinite(square_mm))
    return Status::Error("--square must be a finite size > 0 mm");
  if (every < 1) return Status::Error("--every must be >= 1");
  if (!(fps >= 0) || !std::isfinite(fps)) return Status::Error("--fps must be a finite rate >= 0");
  return Status::Ok();
}

Status calibrate_stereo(const BoardObservations& obs, const StereoCalibrationOptions& options,
                        StereoCalibrationResult* result) {
  if (Status s = options.Check(); !s.ok()) return s;
  StereoCalibrationResult r;
  r.pairs_seen = obs.pairs_seen();
  r.used = obs.used();
  r.bad = obs.bad();
  const int n = static_cast<int>(obs.used().size());
  if (n < kMinCalibrationPairs)
    return Status::Error("only " + std::to_string(n) + " of " + std::to_string(r.pairs_seen) +
                         " pairs show the " + std::to_string(obs.inner().width) + "x" +
                         std::to_string(obs.inner().height) + " board in both views; need " +
                         std::to_string(kMinCalibrationPairs));
  const std::vector<std::vector<cv::Point3f>> object(
      n, chessboard_object_points(obs.inner(), options.square_mm));
  const cv::Size size = obs.image_size();

  // Initial intrinsics per camera; stereoCalibrate's own initialisation is less robust.
  cv::Mat K_r, D_r, K_l, D_l, rv, tv;
  try {
    r.rms_right_px = cv::calibrateCamera(object, obs.right(), size, K_r, D_r, rv, tv);
    r.rms_left_px = cv::calibrateCamera(object, obs.left(), size, K_l, D_l, rv, tv);
    // The right camera first, so that X_left = R X_right + T (docs/formats.md rig.yml).
    cv::Mat R, T, E, F, per_view;
    r.rms_px = cv::stereoCalibrate(
        object, obs.right(), obs.left(), K_r, D_r, K_l, D_l, size, R, T, E, F, per_view,
        cv::CALIB_USE_INTRINSIC_GUESS,
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-6));
    for (int i = 0; i < per_view.rows; ++i) {
      const double a = per_view.at<double>(i, 0), b = per_view.at<double>(i, 1);
      r.pair_rms_px.push_back(std::sqrt(0.5 * (a * a + b * b)));
    }
    double epi = 0;
    for (int i = 0; i < n; ++i) {
      const auto ur = undistort(obs.right()[i], K_r, D_r);
      const auto ul = undistort(obs.left()[i], K_l, D_l);
      epi += mean_epipolar_distance(ur, 1, F, ul) + mean_epipolar_distance(ul, 2, F, ur);
    }
    r.epipolar_px = epi / (2.0 * n);
    r.rig.image_width = size.width;
    r.rig.image_height = size.height;
    r.rig.right.K = to_matx<3, 3>(K_r);
    r.rig.right.D = to_matx<1, 5>(D_r);
    r.rig.left.K = to_matx<3, 3>(K_l);
    r.rig.left.D = to_matx<1, 5>(D_l);
    r.rig.R = to_matx<3, 3>(R);
    const auto t = to_matx<3, 1>(T);
    r.rig.T = cv::Vec3d(t(0), t(1), t(2));
    r.baseline_mm = cv::norm(r.rig.T);
  } catch (const cv::Exception& e) {
    return Status::Error(std::string("calibration failed: ") + e.what());
  }
  if (!std::isfinite(r.rms_px) || !std::isfinite(r.baseline_mm) || r.baseline_mm <= 0)
    return Status::Error("calibration failed: degenerate solution (boards too similar?)");
  r.rig.fps = options.fps > 0 ? options.fps : kDefaultImageFps;
  *result = std::move(r);
  return Status::Ok();
}

Status calibrate_to_file(const StereoCalibrationInput& input,
                         const StereoCalibrationOptions& options, const std::string& out_path,
                         StereoCalibrationResult* result) {
  if (Status s = options.Check(); !s.ok()) return s;
  const bool images = !input.left_glob.empty() || !input.right_glob.empty();
  const bool videos = !input.left_video.empty() || !input.right_video.empty();
  if (images == videos)
    return Status::Error("give either --left and --right image globs or --left-video and "
                         "--right-video");
  if (images && (input.left_glob.empty() || input.right_glob.empty()))
    return Status::Error("both --left and --right are needed");
  if (videos && (input.left_video.empty() || input.right_video.empty()))
    return Status::Error("both --left-video and --right-video are needed");
  BoardObservations obs(options.board);
  StereoCalibrationOptions opts = options;
  Status s;
  if (images) {
    s = add_image_pairs(input.left_glob, input.right_glob, &obs);
  } else {
    double video_fps = 0;
    s = add_video_pairs(input.left_video, input.right_video, options.every, &obs, &video_fps);
    if (opts.fps <= 0) opts.fps = video_fps;
  }
  if (!s) return s;
  if (!(s = calibrate_stereo(obs, opts, result))) return s;
  return save_rig(out_path, result->rig);
}

}  // namespace gazeflow
