// Coalesces the NCC kernel requests of several sessions into one NccKernel::run call: images
// of each request renumbered after the previous ones, jobs concatenated, results split back.
// Each job's result depends only on its own image, texture and window, so grouping never
// changes a result (deterministic whatever the timing).
//
//   KernelBatcher batcher(kernel);
//   batcher.submit(request);              // any thread (prepare nodes of many sessions)
//   for (auto& r : batcher.dispatch()) …  // one thread: runs whatever is queued, in one call
// or, pipelined (the session graph): auto b = batcher.submit_pending() on one thread, and
// batcher.complete(std::move(b)) on another while the next batch is packed.
#pragma once
#include <atomic>
#include <chrono>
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
  // out: wall time of the kernel call that served it, submit to collect, in microseconds
  // (shared by every request of a batch); diagnostics only (StageTimes).
  double kernel_us = 0;
};

struct BatchStats {
  int64_t dispatches = 0;  // NccKernel::run calls made for batches
  int64_t requests = 0;    // requests served
  int64_t jobs = 0;        // jobs served
  int max_requests = 0;    // largest batch, in requests
};

// Requests submitted to the kernel together and not yet completed; owns the concatenated
// jobs and results the kernel fills.
struct KernelBatch {
  std::vector<std::shared_ptr<KernelRequest>> requests;  // all drained, in submission order
  std::vector<std::shared_ptr<KernelRequest>> runnable;  // those that went to the kernel
  std::vector<cv::Mat> images;
  std::vector<NccJob> jobs;
  std::vector<NccResult> results;
  NccTicket ticket;
  Status submitted;  // NccKernel::submit's verdict
  std::chrono::steady_clock::time_point submitted_at;  // for KernelRequest::kernel_us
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
  // submit_pending() then complete().
  std::vector<std::shared_ptr<KernelRequest>> dispatch();

  // Drains the queue into one batch and submits it (NccKernel::submit) without waiting for
  // it; null when nothing was queued. One thread at a time. The kernel takes at most
  // kernel.max_in_flight() batches not yet completed.
  std::unique_ptr<KernelBatch> submit_pending();
  // Waits for the batch (NccKernel::collect), splits its results and returns its requests
  // with results and status filled, as dispatch(). May run on another thread than
  // submit_pending(), one batch at a time.
  std::vector<std::shared_ptr<KernelRequest>> complete(std::unique_ptr<KernelBatch> batch);

  BatchStats stats() const;

 private:

  NccKernel& kernel_;
  tbb::concurrent_queue<std::shared_ptr<KernelRequest>> queue_;
  std::atomic<int64_t> dispatches_{0}, requests_{0}, jobs_{0};
  std::atomic<int> max_requests_{0};
};

}  // namespace gazeflow
