// Reads and writes rig.yml; every key of docs/formats.md "rig.yml" is required on read.
#include "host/io/rig_yaml.h"

#include <cmath>
#include <exception>

#include <opencv2/core/persistence.hpp>

#include "host/io/atomic_file.h"
#include "host/io/yaml_file.h"

namespace gazeflow {
namespace {

template <int R, int C>
Status read_matrix(const cv::FileStorage& fs, const std::string& path, const char* key,
                   cv::Matx<double, R, C>* out) {
  cv::FileNode n = fs[key];
  if (n.empty()) return Status::Error(path + ": missing key '" + key + "'");
  const std::string shape = std::to_string(R) + "x" + std::to_string(C);
  // The shape before OpenCV allocates it: `rows: 100000 cols: 100000` would be 80 GB.
  if (!n.isMap() || !n["rows"].isInt() || !n["cols"].isInt() || !n["data"].isSeq() ||
      !n["sizes"].empty())
    return Status::Error(path + ": key '" + key + "' is not a matrix");
  const int rows = static_cast<int>(n["rows"]), cols = static_cast<int>(n["cols"]);
  if (rows < 1 || cols < 1 || rows > R * C || cols > R * C || rows * cols != R * C ||
      n["data"].size() != static_cast<size_t>(R * C))
    return Status::Error(path + ": key '" + key + "' must be " + shape);
  cv::Mat m;
  try {
    n >> m;
  } catch (const cv::Exception&) {
    return Status::Error(path + ": key '" + key + "' is not a matrix");
  }
  if (m.empty() || m.total() != static_cast<size_t>(R * C) || m.channels() != 1)
    return Status::Error(path + ": key '" + key + "' must be " + shape);
  m.convertTo(m, CV_64F);
  m = m.reshape(1, R);
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) (*out)(r, c) = m.at<double>(r, c);
  return Status::Ok();
}

// Image sizes: whole numbers of pixels (converting 1e300 to int would be undefined).
constexpr double kMaxImageSide = 100000;

Status read_int(const cv::FileStorage& fs, const std::string& path, const char* key, int* out) {
  cv::FileNode n = fs[key];
  if (n.empty() || (!n.isReal() && !n.isInt()))
    return Status::Error(path + ": missing or non-numeric key '" + key + "'");
  const double v = n.real();
  if (!(v >= 1 && v <= kMaxImageSide && v == std::floor(v)))
    return Status::Error(path + ": key '" + key + "' must be a positive whole number of pixels (at most " +
                         std::to_string(static_cast<int>(kMaxImageSide)) + ")");
  *out = static_cast<int>(v);
  return Status::Ok();
}

Status read_rig(const cv::FileStorage& fs, const std::string& path, StereoRig* rig) {
  // A document whose root is not a map (empty, a sequence): FileStorage::operator[] would
  // throw.
  if (!fs.root().isMap()) return Status::Error(path + ": expected a map of the rig.yml keys");
  StereoRig r;
  Status s;
  if (!(s = read_int(fs, path, "image_width", &r.image_width))) return s;
  if (!(s = read_int(fs, path, "image_height", &r.image_height))) return s;
  cv::FileNode fps = fs["fps"];
  if (fps.empty() || !(fps.isReal() || fps.isInt()) || !(std::isfinite(fps.real()) && fps.real() > 0))
    return Status::Error(path + ": missing, non-positive or non-finite key 'fps'");
  r.fps = fps.real();
  if (!(s = read_matrix(fs, path, "K_right", &r.right.K))) return s;
  if (!(s = read_matrix(fs, path, "D_right", &r.right.D))) return s;
  if (!(s = read_matrix(fs, path, "K_left", &r.left.K))) return s;
  if (!(s = read_matrix(fs, path, "D_left", &r.left.D))) return s;
  if (!(s = read_matrix(fs, path, "R", &r.R))) return s;
  cv::Matx<double, 3, 1> T;
  if (!(s = read_matrix(fs, path, "T", &T))) return s;
  r.T = cv::Vec3d(T(0), T(1), T(2));
  if (!(s = check_rig(r, path))) return s;
  *rig = r;
  return Status::Ok();
}

}  // namespace

Status load_rig(const std::string& path, StereoRig* rig) {
  cv::FileStorage fs;
  if (Status s = open_yaml(path, &fs); !s.ok()) return s;
  // Reading nodes can throw too, not only open() (perf/fuzz/regressions/rig_yaml/).
  try {
    return read_rig(fs, path, rig);
  } catch (const std::exception&) {
    return Status::Error(path + ": not a valid OpenCV YAML file");
  }
}

Status check_rig(const StereoRig& r, const std::string& path) {
  auto finite = [](const auto& m) {
    for (int i = 0; i < m.rows * m.cols; ++i)
      if (!std::isfinite(m.val[i])) return false;
    return true;
  };
  for (const auto& [name, cam] : {std::pair<const char*, const CameraIntrinsics*>{"right", &r.right},
                                  {"left", &r.left}}) {
    const cv::Matx33d& K = cam->K;
    const std::string key = std::string("K_") + name;
    if (!finite(K)) return Status::Error(path + ": key '" + key + "' has a non-finite value");
    if (!(K(0, 0) > 0) || !(K(1, 1) > 0))
      return Status::Error(path + ": key '" + key + "': focal lengths must be positive");
    if (K(1, 0) != 0 || K(2, 0) != 0 || K(2, 1) != 0 || K(2, 2) != 1)
      return Status::Error(path + ": key '" + key + "' must be [fx s cx; 0 fy cy; 0 0 1]");
    if (!finite(cam->D))
      return Status::Error(path + ": key 'D_" + name + "' has a non-finite value");
  }
  if (!finite(r.R)) return Status::Error(path + ": key 'R' has a non-finite value");
  // A proper rotation: orthonormal with determinant +1 (calibration output to ~1e-6).
  if (cv::norm(r.R.t() * r.R - cv::Matx33d::eye()) > 1e-3 || cv::determinant(r.R) < 0.999)
    return Status::Error(path + ": key 'R' is not a rotation matrix");
  if (!std::isfinite(r.T[0]) || !std::isfinite(r.T[1]) || !std::isfinite(r.T[2]))
    return Status::Error(path + ": key 'T' has a non-finite value");
  // Stereo rigs for a driver's face: a few cm (a single housing) to about a metre.
  const double baseline = cv::norm(r.T);
  if (baseline < 10 || baseline > 2000)
    return Status::Error(path + ": key 'T': baseline " + std::to_string(baseline) +
                         " mm is implausible (expected 10-2000 mm)");
  return Status::Ok();
}

Status save_rig(const std::string& path, const StereoRig& r) {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "image_width" << r.image_width << "image_height" << r.image_height << "fps" << r.fps;
  fs << "K_right" << cv::Mat(r.right.K) << "D_right" << cv::Mat(r.right.D);
  fs << "K_left" << cv::Mat(r.left.K) << "D_left" << cv::Mat(r.left.D);
  fs << "R" << cv::Mat(r.R) << "T" << cv::Mat(r.T);
  return write_file_atomic(path, fs.releaseAndGetString());
}

}  // namespace gazeflow
