// Test doubles for the session graph: synthetic stereo frames, in-memory and failing frame
// sources, a stateful fake tracker driving the real CPU NCC kernel, a counting kernel and an
// asynchronous one.
#pragma once
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "graph/frame_processor.h"
#include "graph/frame_source.h"
#include "kernels/ncc.h"

namespace gazeflow::testing {

// A smooth random scene, shifted by frame so that the tracked point moves.
inline StereoFrame make_frame(uint32_t session_seed, int index, int w = 160, int h = 120) {
  cv::Mat base(h + 32, w + 32, CV_8UC1);
  cv::RNG rng(session_seed);
  rng.fill(base, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(base, base, cv::Size(0, 0), 2.0);
  cv::normalize(base, base, 0, 255, cv::NORM_MINMAX);
  StereoFrame f;
  f.index = index;
  f.time_s = index / 30.0;
  const int dx = (index * 3) % 17, dy = (index * 5) % 13;
  f.right = base(cv::Rect(dx, dy, w, h)).clone();
  f.left = base(cv::Rect(16 - dx / 2, 8 + dy / 2, w, h)).clone();
  return f;
}

// `count` synthetic frames; a read error at `fail_at` (< 0: never). With `split`, frames
// are claimed and decoded apart (FrameSource::claim/decode), each decode taking a different
// 0-3 ms so that they finish out of order. With `wait_for_company`, frame 1's decode waits (up
// to 2 s) until another decode runs beside it, so that `max_decoding` shows whether the
// graph decodes in parallel (one such session at a time: each blocks a thread meanwhile).
class MemorySource final : public FrameSource {
 public:
  MemorySource(uint32_t seed, int count, int fail_at = -1, bool split = false,
               bool wait_for_company = false)
      : seed_(seed), count_(count), fail_at_(fail_at), split_(split), wait_(wait_for_company) {}
  bool next(StereoFrame* frame, Status* status) override {
    *status = Status::Ok();
    if (next_ == fail_at_) {
      *status = read_error(next_);
      return false;
    }
    if (next_ >= count_) return false;
    *frame = make_frame(seed_, next_++);
    ++reads;
    return true;
  }
  int frame_count() const override { return count_; }
  bool splits_decoding() const override { return split_; }
  bool claim(int* claim, Status* status) override {
    *status = Status::Ok();
    if (next_ >= count_) return false;
    *claim = next_++;
    ++reads;
    return true;
  }
  Status decode(int claim, StereoFrame* frame) override {
    const int now = ++decoding_;
    for (int m = max_decoding.load(); now > m && !max_decoding.compare_exchange_weak(m, now);) {
    }
    if (claim == 1 && wait_) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
      while (max_decoding < 2 && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    std::this_thread::sleep_for(std::chrono::microseconds(((claim * 7919) % 4) * 1000));
    --decoding_;
    if (claim == fail_at_) return read_error(claim);
    *frame = make_frame(seed_, claim);
    return Status::Ok();
  }
  std::atomic<int> reads{0};
  std::atomic<int> max_decoding{0};

 private:
  Status read_error(int frame) const {
    return Status::Error("session" + std::to_string(seed_) + "/right/" + std::to_string(frame) +
                         ".png: unreadable image");
  }
  uint32_t seed_;
  int count_, fail_at_, next_ = 0;
  bool split_, wait_;
  std::atomic<int> decoding_{0};
};

// A stateful tracker double: the first frame cuts a texture from the right image; each frame
// searches it in both images around the previous frame's peak, so a frame seen out of order,
// twice or with another frame's results changes every later result. Checks the graph's
// contract (frame order, prepare(n+1) after finish(n), never concurrent).
class FakeProcessor final : public FrameProcessor {
 public:
  struct Options {
    int throw_in_finish_at = -1;  // frame index whose finish throws
    int error_in_prepare_at = -1;  // frame index whose prepare returns an error Status
    int bad_job_at = -1;          // frame index that asks for a texture the kernel lacks
    int ready_every = 0;          // every k-th frame needs no kernel work (has_ready)
    int finish_sleep_us = 0;
  };
  FakeProcessor() = default;
  explicit FakeProcessor(Options o) : o_(o) {}

  Status prepare(const StereoFrame& frame, NccKernel& kernel, TrackRequest* req) override {
    enter();
    if (frame.index != expected_ || awaiting_finish_) ++violations;
    awaiting_finish_ = true;
    *req = TrackRequest{};
    if (frame.index == o_.error_in_prepare_at) {
      ++expected_;
      awaiting_finish_ = false;
      leave();
      return Status::Error("atlas full");
    }
    if (texture_ < 0) {
      NccTexture t{frame.right(cv::Rect(center_.x - 12, center_.y - 12, 25, 25)).clone(), {11, 25}};
      if (!kernel.add_texture(t, &texture_).ok()) ++violations;
    }
    if (o_.ready_every > 0 && frame.index % o_.ready_every == o_.ready_every - 1) {
      req->has_ready = true;
      req->ready.frame = frame.index;
      req->ready.state = TrackerState::kInitialising;
    } else {
      const cv::Rect win(center_.x - 8, center_.y - 8, 17, 17);
      const int tex = frame.index == o_.bad_job_at ? 987654 : texture_;
      req->jobs.push_back({0, tex, win});
      req->jobs.push_back({1, tex, win + cv::Point(-4, 2)});
    }
    leave();
    return Status::Ok();
  }

  Status finish(const StereoFrame& frame, NccKernel&, const TrackRequest& req,
                std::span<const NccResult> results, FrameResult* out) override {
    enter();
    if (frame.index != expected_ || !awaiting_finish_) ++violations;
    awaiting_finish_ = false;
    ++expected_;
    if (o_.finish_sleep_us) std::this_thread::sleep_for(std::chrono::microseconds(o_.finish_sleep_us));
    leave();
    if (frame.index == o_.throw_in_finish_at) throw std::runtime_error("fake tracker failure");
    FrameResult& r = *out;
    r = FrameResult{};
    r.frame = frame.index;
    r.time_s = frame.time_s;
    if (req.has_ready) {
      r = req.ready;
      return Status::Ok();
    }
    if (results.size() != req.jobs.size()) ++violations;
    r.success = results.size() == 2 && results[0].valid && results[1].valid;
    if (r.success) {
      // Move the search centre to the right-image peak, clamped inside the image.
      center_.x = std::clamp(results[0].peak.x, 30, frame.right.cols - 31);
      center_.y = std::clamp(results[0].peak.y, 30, frame.right.rows - 31);
      r.rotation.yaw_deg = results[0].score + 10 * hash_;
      r.rotation.pitch_deg = results[1].score;
      r.translation_mm = {results[0].subpixel.x, results[0].subpixel.y, results[1].subpixel.x};
      r.n_inliers = results[1].peak.y;
      r.state = TrackerState::kTracking;
    }
    hash_ = std::fmod(hash_ * 1.618 + r.rotation.yaw_deg, 7.0);
    r.model_created = frame.index == 0;
    return Status::Ok();
  }

  void release(NccKernel& kernel) {
    if (texture_ >= 0) kernel.remove_texture(texture_);
    texture_ = -1;
  }

  std::atomic<int> violations{0};

 private:
  void enter() {
    if (busy_.exchange(true)) ++violations;  // two calls at once on one tracker
  }
  void leave() { busy_ = false; }

  Options o_;
  std::atomic<bool> busy_{false};
  int expected_ = 0;
  bool awaiting_finish_ = false;
  int texture_ = -1;
  cv::Point center_{80, 60};
  double hash_ = 0;
};

// Forwards the atlas calls to another kernel; the doubles below change how batches run.
class ForwardingKernel : public NccKernel {
 public:
  explicit ForwardingKernel(NccKernel& inner) : inner_(inner) {}
  const char* name() const override { return inner_.name(); }
  Status add_texture(const NccTexture& t, int* id) override { return inner_.add_texture(t, id); }
  Status update_texture(int id, const cv::Mat& p) override { return inner_.update_texture(id, p); }
  Status remove_texture(int id) override { return inner_.remove_texture(id); }

 protected:
  NccKernel& inner_;
};

// Counts run() calls and optionally sleeps in each (so that several sessions' requests pile
// up behind it).
class CountingKernel final : public ForwardingKernel {
 public:
  explicit CountingKernel(NccKernel& inner, int sleep_us = 0) : ForwardingKernel(inner), sleep_us_(sleep_us) {}
  Status run(std::span<const cv::Mat> images, std::span<const NccJob> jobs,
             std::span<NccResult> results, const NccRunOptions& options = {},
             NccMaps* maps = nullptr) override {
    if (in_run_.exchange(true)) ++overlapping_runs;
    ++runs;
    if (sleep_us_) std::this_thread::sleep_for(std::chrono::microseconds(sleep_us_));
    Status s = inner_.run(images, jobs, results, options, maps);
    in_run_ = false;
    return s;
  }
  std::atomic<int> runs{0}, overlapping_runs{0};

 private:
  int sleep_us_;
  std::atomic<bool> in_run_{false};
};

// A device stand-in: submit() keeps the batch, collect() "runs" it (sleeping `device_us`
// first) with the inner kernel. Records the threads that submitted (graph tasks) and that
// collected, the most batches in flight at once, and breaches of max_in_flight().
class AsyncKernel final : public ForwardingKernel {
 public:
  AsyncKernel(NccKernel& inner, int max_in_flight, int device_us)
      : ForwardingKernel(inner), max_(max_in_flight), device_us_(device_us) {}
  const char* name() const override { return "async_fake"; }
  Status run(std::span<const cv::Mat> images, std::span<const NccJob> jobs,
             std::span<NccResult> results, const NccRunOptions& options = {},
             NccMaps* maps = nullptr) override {
    return inner_.run(images, jobs, results, options, maps);
  }
  int max_in_flight() const override { return max_; }
  Status submit(std::span<const cv::Mat> images, std::span<const NccJob> jobs,
                std::span<NccResult> results, const NccRunOptions&, NccMaps*,
                NccTicket* ticket) override {
    std::lock_guard<std::mutex> lock(mutex_);
    submit_threads.insert(std::this_thread::get_id());
    if (static_cast<int>(pending_.size()) >= max_) {
      ++breaches;
      return Status::Error("async fake: too many batches in flight");
    }
    // The textures as submitted: the inner CPU kernel would see later updates, so the
    // fake runs each batch now and returns its results only on collect (as a device would).
    Batch b;
    b.results = results;
    b.out.assign(jobs.size(), NccResult{});
    b.status = inner_.run(std::vector<cv::Mat>(images.begin(), images.end()), jobs, b.out);
    ticket->slot = next_slot_++;
    pending_.emplace_back(ticket->slot, std::move(b));
    max_seen = std::max(max_seen.load(), static_cast<int>(pending_.size()));
    return Status::Ok();
  }
  Status collect(NccTicket* ticket) override {
    std::this_thread::sleep_for(std::chrono::microseconds(device_us_));
    std::lock_guard<std::mutex> lock(mutex_);
    collect_threads.insert(std::this_thread::get_id());
    for (auto it = pending_.begin(); it != pending_.end(); ++it) {
      if (it->first != ticket->slot) continue;
      std::copy(it->second.out.begin(), it->second.out.end(), it->second.results.begin());
      const Status s = it->second.status;
      pending_.erase(it);
      ticket->slot = -1;
      return s;
    }
    return Status::Error("async fake: unknown ticket");
  }
  std::atomic<int> max_seen{0}, breaches{0};
  std::set<std::thread::id> submit_threads, collect_threads;  // read after the run

 private:
  struct Batch {
    std::span<NccResult> results;
    std::vector<NccResult> out;
    Status status;
  };
  int max_, device_us_;
  std::mutex mutex_;
  int next_slot_ = 0;
  std::vector<std::pair<int, Batch>> pending_;
};

}  // namespace gazeflow::testing
