// Coalesces the NCC kernel requests of several sessions into one NccKernel::run call: images
// of each request renumbered after the previous ones, jobs concatenated, results split back.
// Each job's result depends only on its own image, texture and window, so grouping never
// changes a result (deterministic whatever the timing).
//
//   KernelBatcher batcher(kernel);
//   batcher.submit(request);              // any thread (prepare nodes of many sessions)
//   for (auto& r : batcher.dispatch()) …  // one thread: runs whatever is queued, in one call
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <tbb/concurrent_queue.h>

#include "kernels/ncc.h"
#include "base/status.h"

namespace gazeflow {

// One frame's kernel work. The caller owns the spans' storage until the request comes back.
struct KernelRequest {
  virtual ~KernelRequest() = default;
  std::span<const cv::Mat> images;  // what jobs[i].image indexes
  std::span<const NccJob> jobs;
  std::span<NccResult> results;     // out: results[i] answers jobs[i]
  Status status;                    // out: the kernel's verdict for this request
};

struct BatchStats {
  int64_t dispatches = 0;  // NccKernel::run calls made for batches
  int64_t requests = 0;    // requests served
  int64_t jobs = 0;        // jobs served
  int max_requests = 0;    // largest batch, in requests
};

class KernelBatcher {
 public:
  explicit KernelBatcher(NccKernel& kernel) : kernel_(kernel) {}

  // Thread-safe.
  void submit(std::shared_ptr<KernelRequest> request);
  // Requests submitted and not yet dispatched (approximate while others submit).
  int pending() const { return static_cast<int>(queue_.unsafe_size()); }

  // Runs every queued request in one kernel call and returns them in submission order with
  // results and status filled; empty when nothing was queued. One thread at a time. When
  // the batched call fails, each request is rerun alone so that an error is reported only
  // for the request that causes it (and the others' results do not depend on it).
  std::vector<std::shared_ptr<KernelRequest>> dispatch();

  BatchStats stats() const;

 private:
  Status run_batch(const std::vector<std::shared_ptr<KernelRequest>>& batch);

  NccKernel& kernel_;
  tbb::concurrent_queue<std::shared_ptr<KernelRequest>> queue_;
  std::atomic<int64_t> dispatches_{0}, requests_{0}, jobs_{0};
  std::atomic<int> max_requests_{0};
  // Scratch reused across dispatches (dispatch() is single-threaded).
  std::vector<cv::Mat> images_;
  std::vector<NccJob> jobs_buf_;
  std::vector<NccResult> results_buf_;
};

}  // namespace gazeflow
