// Checks and clears the folder of a simulated session before it is rendered again.
#include "host/sim/session_dir.h"

#include <filesystem>
#include <fstream>
#include <regex>

namespace gazeflow {
namespace fs = std::filesystem;

namespace {

bool is_frame_name(const std::string& name) {
  static const std::regex frame(R"(\d{6}\.png)");
  return std::regex_match(name, frame);
}

}  // namespace

Status prepare_sim_session_dir(const std::string& dir) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    return Status::Error(dir + ": exists and is not a folder");
  if (fs::exists(st)) {
    const bool empty = fs::is_empty(dir, ec);
    if (ec) return Status::Error(dir + ": cannot read: " + ec.message());
    if (!empty) {
      if (!fs::exists(fs::path(dir) / kSimMarker, ec))
        return Status::Error(dir + ": holds files that gazeflow synth did not render: not "
                             "overwritten (choose another --out)");
      for (const char* f : {"rig.yml", "zones.yml", "truth.csv"}) {
        fs::remove(fs::path(dir) / f, ec);
        if (ec) return Status::Error((fs::path(dir) / f).string() + ": cannot remove: " + ec.message());
      }
      for (const char* sub : {"left", "right"}) {
        const fs::path d = fs::path(dir) / sub;
        if (!fs::is_directory(d, ec)) continue;
        for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
          if (!is_frame_name(it->path().filename().string())) continue;
          std::error_code rm;
          fs::remove(it->path(), rm);
          if (rm) return Status::Error(it->path().string() + ": cannot remove: " + rm.message());
        }
        if (ec) return Status::Error(d.string() + ": cannot read: " + ec.message());
      }
    }
  }
  fs::create_directories(dir, ec);
  if (ec) return Status::Error(dir + ": cannot create directory: " + ec.message());
  std::ofstream marker(fs::path(dir) / kSimMarker, std::ios::trunc);
  marker << "rendered by gazeflow synth; it may render into this folder again\n";
  if (!marker) return Status::Error((fs::path(dir) / kSimMarker).string() + ": cannot write");
  return Status::Ok();
}

}  // namespace gazeflow
