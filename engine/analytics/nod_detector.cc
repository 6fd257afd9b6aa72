// NodDetector: the eyes-open pitch baseline and the drop / recovery state machine.
#include "engine/analytics/nod_detector.h"

#include <algorithm>

#include "engine/analytics/frame_period.h"

namespace gazeflow {

void NodDetector::add(const GazeSample& s, double period_s, std::vector<Event>* completed) {
  const double pitch = s.face ? s.head_pitch_deg : NAN;
  if (std::isnan(pitch)) {
    drop_ = NAN;  // no pose: an open drop waits for the head to be seen again
    return;
  }
  drop_ = pitch - baseline_;
  const bool closed = s.closure >= o_.closed_at;  // NaN: not closed
  if (!in_drop_ && drop_ >= 0.5 * o_.drop_deg) {
    in_drop_ = true;
    start_frame_ = s.frame, start_s_ = s.time_s;
    peak_ = drop_, down_frames_ = down_closed_ = 0;
  }
  if (in_drop_) {
    peak_ = std::max(peak_, drop_);
    if (drop_ >= o_.drop_deg) ++down_frames_, down_closed_ += closed;
    if (down_closed_ == 0 && s.time_s + period_s - start_s_ > o_.baseline_s + kTimeEpsilon) {
      in_drop_ = false;  // a new posture (or a long look down), never with closed eyes
    } else if (drop_ <= 0.5 * peak_) {  // back within half the drop
      in_drop_ = false;
      if (reaches(peak_, o_.drop_deg) && down_frames_ > 0 &&
          down_closed_ >= o_.closed_share * down_frames_ - 1e-9)
        completed->push_back(
            {start_frame_, start_s_, s.frame, s.time_s + period_s, event_kind::kNod, "", peak_});
    }
  }
  // The baseline learns from eyes-open frames while the head is not down.
  if (!in_drop_ && !closed && !std::isnan(s.closure)) {
    open_pitch_.push_back({s.time_s, pitch});
    // Bounded: the last baseline_s of such frames, measured from the newest, so that a long
    // closure keeps the baseline from before it.
    while (open_pitch_.front().time_s < s.time_s - o_.baseline_s + 0.5 * period_s)
      open_pitch_.pop_front();
    update_baseline();
  }
}

void NodDetector::update_baseline() {
  std::vector<double> v;
  v.reserve(open_pitch_.size());
  for (const Pitch& p : open_pitch_) v.push_back(p.pitch);
  const auto mid = v.begin() + (v.size() - 1) / 2;
  std::nth_element(v.begin(), mid, v.end());
  baseline_ = *mid;
}

}  // namespace gazeflow
