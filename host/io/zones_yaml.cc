// zones.yml reader/writer (cv::FileStorage YAML) and the default cabin geometry.
#include "host/io/zones_yaml.h"

#include <cmath>

#include <opencv2/core/persistence.hpp>

#include "host/io/atomic_file.h"

namespace gazeflow {

std::vector<Zone> default_cabin_zones() {
  // Cabin axes in the right camera frame: the camera sits below the driver's eye line and
  // looks up at the head, so the world "forward" seen from the head is tilted up from -z.
  const double a = kCabinCameraTiltDeg * M_PI / 180.0;
  const cv::Vec3d head(0, 0, 750);
  const cv::Vec3d forward(0, -std::sin(a), -std::cos(a));
  const cv::Vec3d left(1, 0, 0);  // the driver faces -z, so the driver's left is +x
  const cv::Vec3d up(0, -std::cos(a), std::sin(a));
  struct Item {
    const char* name;
    double f, l, u, radius;  // mm ahead / to the driver's left / up from the head; degrees
  };
  // Road centre 3 m ahead with the 16–20 deg field of [Victor 05] (§6.1.6); mirrors out of the
  // side windows (the right one across the cabin); IVIS on the dashboard and centre console;
  // the tachograph in the overhead console.
  const Item items[] = {
      {"road_center", 3000, 0, 0, 9},        {"road_left", 3000, 1250, -50, 8},
      {"road_right", 3000, -1250, -50, 8},   {"mirror_left", 600, 900, -100, 8},
      {"mirror_right", 1200, -2200, -100, 7}, {"dashboard", 650, 0, -420, 8},
      {"gps", 650, -480, -330, 8},           {"phone", 400, -250, -560, 10},
      {"tachograph", 500, -650, 420, 8},
  };
  std::vector<Zone> zones;
  for (const auto& it : items) {
    Zone z;
    z.name = it.name;
    z.center = head + it.f * forward + it.l * left + it.u * up;
    for (int k = 0; k < 3; ++k) z.center[k] = std::round(z.center[k]);
    z.radius_deg = it.radius;
    zones.push_back(z);
  }
  return zones;
}

Status load_zones(const std::string& path, std::vector<Zone>* zones) {
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML))
      return Status::Error(path + ": cannot open");
  } catch (const cv::Exception&) {
    return Status::Error(path + ": not a valid OpenCV YAML file");
  }
  const cv::FileNode seq = fs["zones"];
  if (seq.empty() || !seq.isSeq()) return Status::Error(path + ": missing sequence 'zones'");
  std::vector<Zone> out;
  int index = 0;
  for (auto it = seq.begin(); it != seq.end(); ++it, ++index) {
    const cv::FileNode n = *it;
    const std::string where = path + ": zones[" + std::to_string(index) + "]: ";
    if (!n.isMap()) return Status::Error(where + "not a map");
    Zone z;
    if (!n["name"].isString() || n["name"].string().empty())
      return Status::Error(where + "missing 'name'");
    z.name = n["name"].string();
    const cv::FileNode c = n["center"];
    if (!c.isSeq() || c.size() != 3) return Status::Error(where + "'center' must be [x, y, z]");
    for (int k = 0; k < 3; ++k) {
      if (!c[k].isReal() && !c[k].isInt())
        return Status::Error(where + "'center' must hold numbers");
      z.center[k] = c[k].real();
    }
    const cv::FileNode r = n["radius_deg"];
    if (!r.isReal() && !r.isInt()) return Status::Error(where + "missing 'radius_deg'");
    z.radius_deg = r.real();
    if (!(z.radius_deg > 0 && z.radius_deg < 180))
      return Status::Error(where + "'radius_deg' must be in (0, 180)");
    out.push_back(z);
  }
  *zones = std::move(out);
  return Status::Ok();
}

Status save_zones(const std::string& path, const std::vector<Zone>& zones) {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "zones" << "[";
  for (const auto& z : zones) {
    fs << "{" << "name" << z.name << "center" << "[:" << z.center[0] << z.center[1]
       << z.center[2] << "]" << "radius_deg" << z.radius_deg << "}";
  }
  fs << "]";
  return write_file_atomic(path, fs.releaseAndGetString());
}

}  // namespace gazeflow
