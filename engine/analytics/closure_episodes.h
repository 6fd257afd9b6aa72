// Closure episodes from GazeSample::closure: runs of closed lids (short unknown gaps bridged),
// each a blink with its shape (closing, reopening, amplitude, peak velocity) or, from
// microsleep_s, a microsleep or sleep with onsets as the thresholds are crossed.
#pragma once
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "engine/analytics/event.h"
#include "engine/analytics/gaze_sample.h"

namespace gazeflow {

// The kind of a closure episode shorter than microsleep_s (not an event kind: the blink
// events come from eye_open, docs/analytics.md).
inline constexpr const char* kBlinkKind = "blink";

struct ClosureEpisode {
  std::string kind;  // kBlinkKind, event_kind::kMicrosleep or event_kind::kSleep
  int first_frame = 0, last_frame = 0;  // first and last closed frame
  double start_s = 0, end_s = 0;        // end_s = time(last_frame) + one period
  double peak = NAN;                    // highest closure in the episode
  // Blink shape (Caffier et al. 2003), NaN where not measurable. Closing: from the start of
  // the final rise into the episode (the last frame before it that is below open_below or not
  // above its predecessor) to the episode's first frame at shut_at. Reopening: from its last
  // frame at shut_at to the end of the fall out of it (the first frame after it below
  // open_below, or the last before the closure stops falling).
  double closing_s = NAN, reopening_s = NAN;
  double amplitude = NAN;      // peak minus the closure at the closing's start
  double peak_velocity = NAN;  // largest closure rise per second while closing, 1/s
  // Head pitch drop: highest head pitch in the episode minus the pitch at its first closed
  // frame (degrees, NaN without a pose).
  double head_drop_deg = NAN;

  double duration_s() const { return end_s - start_s; }
  // Amplitude-velocity ratio (Johns et al. 2007), seconds: grows as the lids slow down.
  double avr_s() const { return amplitude / peak_velocity; }
};

class ClosureEpisodes {
 public:
  struct Options {
    double closed_at, open_below, shut_at, gap_s, bridge_above, microsleep_s, sleep_s;
  };
  explicit ClosureEpisodes(const Options& o) : o_(o) {}

  // Feeds the next sample. Episodes that end here are appended to `ended` at once (every
  // kind; a blink's reopening is still unknown); blinks whose shape is complete (reopened,
  // or cut off) to `blinks`; microsleep and sleep onsets to `onsets`.
  void add(const GazeSample& s, double period_s, std::vector<ClosureEpisode>* ended,
           std::vector<ClosureEpisode>* blinks, std::vector<Event>* onsets);
  // End of the session: an open episode ends at its last closed frame, a pending blink's
  // reopening stays unknown.
  void finish(double period_s, std::vector<ClosureEpisode>* ended,
              std::vector<ClosureEpisode>* blinks);

  bool in_episode() const { return in_run_; }
  // The open episode's duration so far (0 when none).
  double open_s(double period_s) const { return in_run_ ? run_.end_s - run_.start_s : 0; }
  // The open episode so far (kind not yet final); nullopt when none.
  std::optional<ClosureEpisode> open() const {
    return in_run_ ? std::optional<ClosureEpisode>(run_) : std::nullopt;
  }
  // A blink awaiting its reopening, if any.
  const std::optional<ClosureEpisode>& pending_blink() const { return pending_; }

 private:
  void close(std::vector<ClosureEpisode>* ended, std::vector<ClosureEpisode>* blinks);
  void flush_pending(std::vector<ClosureEpisode>* blinks);

  Options o_;
  // Before and between episodes: where the closing rise starts and the fastest rise since.
  bool has_open_ = false;
  double open_s_ = 0, open_closure_ = 0;
  double rise_max_ = NAN;
  bool has_known_ = false;  // the previous known closure, for the rise
  double known_s_ = 0, known_closure_ = 0;
  double last_end_s_ = -INFINITY;  // end of the previous episode

  bool in_run_ = false;
  ClosureEpisode run_;
  double closing_from_s_ = NAN;  // the open frame the closing starts from
  double shut_first_s_ = NAN, shut_last_s_ = NAN;
  double pitch_start_ = NAN, pitch_max_ = NAN;
  bool micro_onset_ = false, sleep_onset_ = false;

  std::optional<ClosureEpisode> pending_;  // a blink awaiting its reopening
  double pending_shut_s_ = NAN;
};

}  // namespace gazeflow
