// What one `gazeflow live` rig argument names (docs/live.md): a simulated rig replayed in real
// time (sim://SCENARIO?seed=N...), a recorded session directory replayed at its frame rate, or
// a rig file (.yml) naming two cameras and the rig's calibration.
#pragma once
#include <string>
#include <vector>

#include "base/status.h"

namespace gazeflow {

struct RigSpec {
  enum class Kind { kSim, kReplay, kCameras };
  Kind kind = Kind::kSim;
  std::string name;      // topic and output folder: [A-Za-z0-9_-]+, unique
  std::string argument;  // as given on the command line, for errors

  // kSim: the scenario, seed and length rendered (once, into the simulation cache).
  std::string scenario;
  int seed = 1;
  double seconds = 4;
  // kReplay: the session directory (kSim: the cache folder it was rendered into).
  std::string session_dir;
  // kSim and kReplay: passes through the recording, alternately forwards and backwards so that
  // the motion stays continuous (0: until stopped); and a stall to inject: no frames from
  // stall_at_s for stall_for_s seconds (fault tests, docs/live.md).
  int repeat = 0;
  double stall_at_s = -1, stall_for_s = 0;
  // kSim and kReplay: the frame rate played at (0: the recording's); the motion plays slower
  // or faster accordingly (load tests: which rate a machine sustains).
  double fps = 0;
  // kSim and kReplay: when the replay thread wakes up late (a loaded machine), false: the
  // ticks already past are lost, as a camera's frames would be (late=skip, the default);
  // true: every frame still comes, late (late=wait: a replay that loses nothing, so its
  // results equal an offline run's).
  bool wait_when_late = false;

  // kCameras: cv::VideoCapture sources (a V4L2 device number, a video file, a GStreamer
  // pipeline or a stream URL), the calibration (rig.yml), and how far apart in time two
  // images may be to make a stereo pair.
  std::string right, left, calibration;
  double pair_tolerance_ms = 10;

  // Overrides --mqtt-credentials for this rig ("" = the command's).
  std::string credentials;
};

// Parses argument `position` (1-based, for the default name "rig<position>"). A rig file is
// read here; errors name the argument or the file and the field.
Status parse_rig_spec(const std::string& argument, int position, RigSpec* out);
// Names must differ: they are topics and folders.
Status check_rig_names(const std::vector<RigSpec>& rigs);

}  // namespace gazeflow
