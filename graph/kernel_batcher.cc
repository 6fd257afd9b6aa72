// Cross-session NCC batching: drain the queue, renumber images, one submission, split the
// results when it completes.
#include "graph/kernel_batcher.h"

#include <algorithm>

namespace gazeflow {
namespace {

double micros_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void KernelBatcher::submit(std::shared_ptr<KernelRequest> request) {
  queue_.push(std::move(request));
}

std::unique_ptr<KernelBatch> KernelBatcher::submit_pending() {
  auto batch = std::make_unique<KernelBatch>();
  std::shared_ptr<KernelRequest> r;
  while (queue_.try_pop(r)) batch->requests.push_back(std::move(r));
  if (batch->requests.empty()) return nullptr;

  for (const auto& q : batch->requests) {
    if (q->results.size() < q->jobs.size()) {
      q->status = Status::Error("kernel request has " + std::to_string(q->jobs.size()) +
                                " jobs but room for " + std::to_string(q->results.size()) +
                                " results");
    } else {
      batch->runnable.push_back(q);
    }
  }
  for (const auto& q : batch->runnable) {
    const int offset = static_cast<int>(batch->images.size());
    batch->images.insert(batch->images.end(), q->images.begin(), q->images.end());
    for (NccJob j : q->jobs) {
      // A job naming an image outside its own request stays out of range after renumbering
      // (so the kernel rejects it instead of reading another session's image).
      const bool own = j.image >= 0 && j.image < static_cast<int>(q->images.size());
      j.image = own ? j.image + offset : -1;
      batch->jobs.push_back(j);
    }
  }
  batch->results.assign(batch->jobs.size(), NccResult{});
  if (!batch->runnable.empty()) {
    ++dispatches_;
    batch->submitted_at = std::chrono::steady_clock::now();
    batch->submitted = kernel_.submit(batch->images, batch->jobs, batch->results, {}, nullptr,
                                      &batch->ticket);
  }
  // The kernel holds what it needs of the images (NccKernel::submit).
  batch->images.clear();
  return batch;
}

std::vector<std::shared_ptr<KernelRequest>> KernelBatcher::complete(
    std::unique_ptr<KernelBatch> batch) {
  if (!batch) return {};
  if (!batch->runnable.empty()) {
    Status s = batch->submitted;
    if (s.ok()) s = kernel_.collect(&batch->ticket);
    if (s.ok()) {
      size_t k = 0;
      for (const auto& q : batch->runnable) {
        std::copy_n(batch->results.begin() + k, q->jobs.size(), q->results.begin());
        k += q->jobs.size();
        q->status = Status::Ok();
      }
      // Diagnostics only (StageTimes): the batch's wall time is each of its requests' time.
      const double us = micros_since(batch->submitted_at);
      for (const auto& q : batch->runnable) q->kernel_us = us;
    } else {
      // Attribute the failure: each request alone, so one session's bad job fails only it.
      for (const auto& q : batch->runnable) {
        ++dispatches_;
        const auto t0 = std::chrono::steady_clock::now();
        q->status = kernel_.run(q->images, q->jobs, q->results);
        q->kernel_us = micros_since(t0);
      }
    }
  }
  requests_ += static_cast<int64_t>(batch->requests.size());
  int64_t jobs = 0;
  for (const auto& q : batch->requests) jobs += static_cast<int64_t>(q->jobs.size());
  jobs_ += jobs;
  int prev = max_requests_.load();
  const int n = static_cast<int>(batch->requests.size());
  while (n > prev && !max_requests_.compare_exchange_weak(prev, n)) {
  }
  return std::move(batch->requests);
}

std::vector<std::shared_ptr<KernelRequest>> KernelBatcher::dispatch() {
  return complete(submit_pending());
}

BatchStats KernelBatcher::stats() const {
  BatchStats s;
  s.dispatches = dispatches_.load();
  s.requests = requests_.load();
  s.jobs = jobs_.load();
  s.max_requests = max_requests_.load();
  return s;
}

}  // namespace gazeflow
