// Reads and writes rig.yml; every key of FORMATS.md is required on read.
#include "host/io/rig_yaml.h"

#include <opencv2/core/persistence.hpp>

#include "host/io/atomic_file.h"

namespace gazeflow {
namespace {

template <int R, int C>
Status read_matrix(const cv::FileStorage& fs, const std::string& path, const char* key,
                   cv::Matx<double, R, C>* out) {
  cv::FileNode n = fs[key];
  if (n.empty()) return Status::Error(path + ": missing key '" + key + "'");
  cv::Mat m;
  try {
    n >> m;
  } catch (const cv::Exception&) {
    return Status::Error(path + ": key '" + key + "' is not a matrix");
  }
  if (m.empty() || m.total() != static_cast<size_t>(R * C) || m.channels() != 1)
    return Status::Error(path + ": key '" + key + "' must be " + std::to_string(R) + "x" +
                         std::to_string(C));
  m.convertTo(m, CV_64F);
  m = m.reshape(1, R);
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) (*out)(r, c) = m.at<double>(r, c);
  return Status::Ok();
}

Status read_int(const cv::FileStorage& fs, const std::string& path, const char* key, int* out) {
  cv::FileNode n = fs[key];
  if (n.empty() || (!n.isReal() && !n.isInt()))
    return Status::Error(path + ": missing or non-numeric key '" + key + "'");
  *out = static_cast<int>(n.real());
  if (*out <= 0) return Status::Error(path + ": key '" + key + "' must be positive");
  return Status::Ok();
}

}  // namespace

Status load_rig(const std::string& path, StereoRig* rig) {
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML))
      return Status::Error(path + ": cannot open");
  } catch (const cv::Exception& e) {
    return Status::Error(path + ": not a valid OpenCV YAML file");
  }
  StereoRig r;
  Status s;
  if (!(s = read_int(fs, path, "image_width", &r.image_width))) return s;
  if (!(s = read_int(fs, path, "image_height", &r.image_height))) return s;
  cv::FileNode fps = fs["fps"];
  if (fps.empty() || !(fps.isReal() || fps.isInt()) || fps.real() <= 0)
    return Status::Error(path + ": missing or non-positive key 'fps'");
  r.fps = fps.real();
  if (!(s = read_matrix(fs, path, "K_right", &r.right.K))) return s;
  if (!(s = read_matrix(fs, path, "D_right", &r.right.D))) return s;
  if (!(s = read_matrix(fs, path, "K_left", &r.left.K))) return s;
  if (!(s = read_matrix(fs, path, "D_left", &r.left.D))) return s;
  if (!(s = read_matrix(fs, path, "R", &r.R))) return s;
  cv::Matx<double, 3, 1> T;
  if (!(s = read_matrix(fs, path, "T", &T))) return s;
  r.T = cv::Vec3d(T(0), T(1), T(2));
  *rig = r;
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
