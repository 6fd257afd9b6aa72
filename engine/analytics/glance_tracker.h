// Glances (ISO 15007-1) from the per-frame zone: the transition (zone-less frames directly
// before the zone) plus the dwell on the zone, bridging short invalid/zone-less gaps.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "engine/analytics/gaze_sample.h"

namespace gazeflow {

struct Glance {
  std::string zone;
  int first_frame = 0;     // first frame of the glance: of its transition when it has one
  double start_s = 0;
  int dwell_frame = 0;     // first frame on the zone
  double dwell_start_s = 0;
  int last_frame = 0;      // last frame on the zone (so far while the glance is open)
  double last_s = 0;
  double end_s = 0;        // last_s + one frame period

  double duration_s() const { return end_s - start_s; }  // transition + dwell
  double dwell_s() const { return end_s - dwell_start_s; }
};

// Live: a glance is closed as soon as a different zone starts or the gap after its last
// sample on the zone exceeds glance_gap_s; no look-ahead. Zone-less valid frames are the
// transition of the next glance; an invalid run longer than the gap (or a hole in the frame
// times) cuts such a run, and a run that no glance follows belongs to no glance.
class GlanceTracker {
 public:
  explicit GlanceTracker(double glance_gap_s) : gap_s_(glance_gap_s) {}

  // Feeds the next sample; glances it closes are appended to `closed`.
  void add(const GazeSample& s, double period_s, std::vector<Glance>* closed);
  // End of the session: closes the open glance at its last sample on the zone.
  void finish(double period_s, std::vector<Glance>* closed);

  // The glance in progress, ending at its last sample on the zone; nullopt when none.
  std::optional<Glance> open(double period_s) const;
  // Start time of the zone-less run that would be the next glance's transition; NaN if none.
  double pending_transition_s() const { return has_transition_ ? transition_s_ : NAN; }

 private:
  void close(double period_s, std::vector<Glance>* closed);

  double gap_s_;
  std::optional<Glance> open_;
  bool has_transition_ = false;  // a zone-less run is pending
  int transition_frame_ = 0;
  double transition_s_ = 0;
  bool in_invalid_ = false;      // the current run of invalid samples
  double invalid_start_s_ = 0;
  bool has_prev_ = false;
  double prev_s_ = 0;
};

}  // namespace gazeflow
