// zones.yml reader/writer (cv::FileStorage YAML) and the default cabin geometry.
#include "host/io/zones_yaml.h"

#include <cctype>
#include <cmath>
#include <exception>
#include <set>

#include <opencv2/core/persistence.hpp>

#include "host/io/atomic_file.h"
#include "host/io/yaml_file.h"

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

namespace {

// Zone names end up in poses.csv's zone column and events.csv: no separators or quotes.
bool valid_zone_name(const std::string& n) {
  if (n.empty() || n.size() > 64) return false;
  for (unsigned char c : n)
    if (!(std::isalnum(c) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}

Status parse_zones(const std::string& path, const cv::FileStorage& fs, std::vector<Zone>* zones) {
  const cv::FileNode seq = fs["zones"];
  if (seq.empty() || !seq.isSeq()) return Status::Error(path + ": missing sequence 'zones'");
  std::vector<Zone> out;
  std::set<std::string> names;
  int index = 0;
  for (auto it = seq.begin(); it != seq.end(); ++it, ++index) {
    const cv::FileNode n = *it;
    const std::string where = path + ": zones[" + std::to_string(index) + "]: ";
    if (!n.isMap()) return Status::Error(where + "not a map");
    Zone z;
    if (!n["name"].isString() || n["name"].string().empty())
      return Status::Error(where + "missing 'name'");
    z.name = n["name"].string();
    if (!valid_zone_name(z.name))
      return Status::Error(where + "name '" + z.name +
                           "' must be 1-64 letters, digits, '_', '-' or '.'");
    if (!names.insert(z.name).second)
      return Status::Error(where + "name '" + z.name + "' is used twice");
    const cv::FileNode c = n["center"];
    if (!c.isSeq() || c.size() != 3) return Status::Error(where + "'center' must be [x, y, z]");
    for (int k = 0; k < 3; ++k) {
      if (!c[k].isReal() && !c[k].isInt())
        return Status::Error(where + "'center' must hold numbers");
      z.center[k] = c[k].real();
      if (!std::isfinite(z.center[k]) || std::fabs(z.center[k]) > 1e6)
        return Status::Error(where + "'center' must be finite, within 1 km (mm)");
    }
    const cv::FileNode r = n["radius_deg"];
    if (!r.isReal() && !r.isInt()) return Status::Error(where + "missing 'radius_deg'");
    z.radius_deg = r.real();
    if (!(z.radius_deg > 0 && z.radius_deg < 180))
      return Status::Error(where + "'radius_deg' must be in (0, 180)");
    out.push_back(z);
  }
  if (out.empty()) return Status::Error(path + ": 'zones' is empty");
  *zones = std::move(out);
  return Status::Ok();
}

}  // namespace

Status load_zones(const std::string& path, std::vector<Zone>* zones) {
  cv::FileStorage fs;
  if (Status s = open_yaml(path, &fs); !s.ok()) return s;
  // Reading nodes can throw too (a root that is not a map): one line naming the file.
  try {
    if (!fs.root().isMap()) return Status::Error(path + ": missing sequence 'zones'");
    return parse_zones(path, fs, zones);
  } catch (const std::exception&) {
    return Status::Error(path + ": not a valid OpenCV YAML file");
  }
}

Status save_zones(const std::string& path, const std::vector<Zone>& zones) {
  // The reader's name rule on writing too: a name is then plain YAML (letters, digits, _ - .)
  // and needs no quoting, and what is written always reads back.
  for (size_t i = 0; i < zones.size(); ++i)
    if (!valid_zone_name(zones[i].name))
      return Status::Error(path + ": zones[" + std::to_string(i) + "]: name '" + zones[i].name +
                           "' is not 1-64 letters, digits, '_', '-' or '.'");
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
