// A distraction or drowsiness event over an interval of frames, its kind names, and the
// events.csv writer (docs/analytics.md).
#pragma once
#include <cmath>
#include <ostream>
#include <string>
#include <vector>

namespace gazeflow {

struct Event {
  int start_frame = 0;
  double start_s = 0;
  int end_frame = -1;  // last frame of the event (inclusive); -1 in an onset (still open)
  double end_s = NAN;  // time of end_frame + one frame period; NaN in an onset
  std::string kind;    // one of event_kind
  std::string zone;    // the zone of an off_road_glance, else ""
  // Seconds (blink, eyes_closed, off_road_glance, long_distraction, microsleep, sleep,
  // unresponsive), cumulative off-road seconds (visual_time_sharing), a PRC fraction
  // (prc_low, prc_high), a PERCLOS fraction (perclos_high) or degrees of head drop (nod);
  // in an onset, so far.
  double value = NAN;

  double duration_s() const { return end_s - start_s; }
};

namespace event_kind {
inline constexpr const char* kBlink = "blink";
inline constexpr const char* kEyesClosed = "eyes_closed";
inline constexpr const char* kOffRoadGlance = "off_road_glance";
inline constexpr const char* kLongDistraction = "long_distraction";
inline constexpr const char* kVisualTimeSharing = "visual_time_sharing";
inline constexpr const char* kPrcLow = "prc_low";
inline constexpr const char* kPrcHigh = "prc_high";
// Fatigue (docs/analytics.md "Fatigue").
inline constexpr const char* kMicrosleep = "microsleep";
inline constexpr const char* kSleep = "sleep";
inline constexpr const char* kNod = "nod";
inline constexpr const char* kUnresponsive = "unresponsive";
inline constexpr const char* kPerclosHigh = "perclos_high";
// Every kind, in the order events completed at one sample are reported.
inline constexpr const char* kAll[] = {
    kBlink,  kEyesClosed, kOffRoadGlance, kLongDistraction, kVisualTimeSharing, kPrcLow,
    kPrcHigh, kMicrosleep, kSleep,        kNod,             kUnresponsive,      kPerclosHigh};
}  // namespace event_kind

inline constexpr const char* kEventsCsvHeader =
    "start_frame,start_s,end_frame,end_s,kind,zone,value";
// The header line and one row per event, in the given order; times and values with 6 decimals.
void write_events_csv(std::ostream& out, const std::vector<Event>& events);
// One events.csv row (no newline), for writers that append an event as soon as it completes.
std::string format_event_csv_row(const Event& e);

}  // namespace gazeflow
