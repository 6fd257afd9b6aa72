// A live rig's frame source (docs/live.md): a thread that delivers stereo frames as they are
// captured, numbered by capture time (frame = round(seconds since start x fps)), so that a
// stall shows as missing frame numbers rather than as frames that never happened.
#pragma once
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "base/status.h"
#include "engine/gaze/zones.h"
#include "engine/geometry/stereo_rig.h"
#include "engine/pipeline/stereo_frame.h"
#include "host/io/zones_yaml.h"
#include "host/live/rig_spec.h"

namespace gazeflow {

using LiveClock = std::chrono::steady_clock;

class RigCapture {
 public:
  using Deliver = std::function<void(StereoFrame&&, LiveClock::time_point captured)>;
  using End = std::function<void(const Status&)>;
  virtual ~RigCapture() = default;

  // Opens the cameras or loads the recording; errors name the device or the file.
  virtual Status open() = 0;
  virtual const StereoRig& rig() const = 0;
  virtual std::vector<Zone> zones() const { return default_cabin_zones(); }
  // Starts capturing on a thread of its own: deliver() for every frame, then end() once (Ok at
  // the end of a recording, else why the stream ended). Call once, after open().
  virtual void start(Deliver deliver, End end) = 0;
  // Stops capturing and joins the thread; end() has been called when it returns.
  virtual void stop() = 0;
  // Images dropped because the other camera had no image near them in time.
  virtual int64_t unpaired() const { return 0; }
};

// The capture a spec names (kSim rigs are replayed from spec.session_dir: render them first).
std::unique_ptr<RigCapture> make_rig_capture(const RigSpec& spec);

}  // namespace gazeflow
