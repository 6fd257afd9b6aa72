// ClosureEpisodes: the closed-lid run state machine and the blink shape measured around it.
#include "engine/analytics/closure_episodes.h"

#include <algorithm>

#include "engine/analytics/frame_period.h"

namespace gazeflow {
namespace {

double nan_max(double a, double b) { return std::isnan(a) ? b : std::isnan(b) ? a : std::max(a, b); }

}  // namespace

void ClosureEpisodes::add(const GazeSample& s, double period_s,
                          std::vector<ClosureEpisode>* ended, std::vector<ClosureEpisode>* blinks,
                          std::vector<Event>* onsets) {
  const double c = s.closure;
  const bool known = !std::isnan(c);
  const bool closed = known && c >= o_.closed_at;
  if (in_run_) {
    // Time since the last closed frame: missing frames before this one, and this frame too
    // when it is not closed. Unknown frames and dips that stay above bridge_above are
    // bridged while that is within gap_s; an open frame below it ends the episode at once.
    const double gap = s.time_s - run_.end_s + (closed ? 0 : period_s);
    const bool reopened = known && !closed && c < o_.bridge_above;
    if (reopened || gap > o_.gap_s + kTimeEpsilon) close(ended, blinks);
  }
  if (pending_) {
    if (known && c < o_.open_below) {
      pending_->reopening_s = s.time_s - pending_shut_s_;
      flush_pending(blinks);
    } else if (known && !closed && has_known_ && c >= known_closure_) {
      pending_->reopening_s = known_s_ - pending_shut_s_;  // the fall ended at the last frame
      flush_pending(blinks);
    } else if (closed || (!known && s.time_s - known_s_ > o_.gap_s + kTimeEpsilon)) {
      flush_pending(blinks);  // closed again, or the eyes were lost: reopening unknown
    }
  }
  if (!known) return;

  // The fastest rise since the closing started (or the last episode ended). The closing
  // starts at the last open frame before the episode that is below open_below or not above
  // the frame before it: the final uninterrupted rise, so that a squint before a blink does
  // not count as closing.
  const bool not_rising = !has_known_ || c <= known_closure_;
  if (has_known_ && s.time_s > known_s_)
    rise_max_ = nan_max(rise_max_, (c - known_closure_) / (s.time_s - known_s_));
  has_known_ = true, known_s_ = s.time_s, known_closure_ = c;
  if (!closed && (c < o_.open_below || not_rising)) {
    has_open_ = true, open_s_ = s.time_s, open_closure_ = c;
    rise_max_ = NAN;
  }
  if (!closed) return;

  if (!in_run_) {
    in_run_ = true, micro_onset_ = false, sleep_onset_ = false;
    run_ = ClosureEpisode{};
    run_.first_frame = s.frame, run_.start_s = s.time_s;
    // The closing is measurable only from an open frame after the previous episode.
    if (has_open_ && open_s_ > last_end_s_ - kTimeEpsilon) {
      closing_from_s_ = open_s_;
      run_.amplitude = -open_closure_;  // the peak is added at the end
    } else {
      closing_from_s_ = NAN;
    }
    shut_first_s_ = shut_last_s_ = NAN;
    pitch_start_ = pitch_max_ = NAN;
  }
  run_.last_frame = s.frame, run_.end_s = s.time_s + period_s;
  if (std::isnan(run_.peak) || c > run_.peak) run_.peak = c, run_.peak_velocity = rise_max_;
  if (c >= o_.shut_at) {
    if (std::isnan(shut_first_s_)) shut_first_s_ = s.time_s;
    shut_last_s_ = s.time_s;
  }
  if (std::isnan(pitch_start_)) pitch_start_ = s.head_pitch_deg;
  pitch_max_ = nan_max(pitch_max_, s.head_pitch_deg);

  const double d = run_.duration_s();
  if (!micro_onset_ && reaches(d, o_.microsleep_s)) {
    micro_onset_ = true;
    onsets->push_back({run_.first_frame, run_.start_s, -1, NAN, event_kind::kMicrosleep, "", d});
  }
  if (!sleep_onset_ && reaches(d, o_.sleep_s)) {
    sleep_onset_ = true;
    onsets->push_back({run_.first_frame, run_.start_s, -1, NAN, event_kind::kSleep, "", d});
  }
}

void ClosureEpisodes::finish(double period_s, std::vector<ClosureEpisode>* ended,
                             std::vector<ClosureEpisode>* blinks) {
  (void)period_s;  // an episode already ends one period after its last closed frame
  if (in_run_) close(ended, blinks);
  if (pending_) flush_pending(blinks);
}

void ClosureEpisodes::close(std::vector<ClosureEpisode>* ended,
                            std::vector<ClosureEpisode>* blinks) {
  in_run_ = false;
  const double d = run_.duration_s();
  run_.kind = reaches(d, o_.sleep_s)        ? event_kind::kSleep
              : reaches(d, o_.microsleep_s) ? event_kind::kMicrosleep
                                            : kBlinkKind;
  if (!std::isnan(closing_from_s_)) {
    run_.amplitude += run_.peak;
    run_.closing_s = shut_first_s_ - closing_from_s_;  // NaN if never shut
  } else {
    run_.amplitude = NAN;
  }
  run_.head_drop_deg = pitch_max_ - pitch_start_;
  ended->push_back(run_);
  last_end_s_ = run_.end_s;
  rise_max_ = NAN;
  if (run_.kind != kBlinkKind) return;
  pending_ = run_;
  pending_shut_s_ = shut_last_s_;
  if (std::isnan(pending_shut_s_)) flush_pending(blinks);  // never shut: no reopening
}

void ClosureEpisodes::flush_pending(std::vector<ClosureEpisode>* blinks) {
  blinks->push_back(*pending_);
  pending_.reset();
}

}  // namespace gazeflow
