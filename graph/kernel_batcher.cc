// Cross-session NCC batching: drain the queue, renumber images, one run, split the results.
#include "graph/kernel_batcher.h"

#include <algorithm>

namespace gazeflow {

void KernelBatcher::submit(std::shared_ptr<KernelRequest> request) {
  queue_.push(std::move(request));
}

Status KernelBatcher::run_batch(const std::vector<std::shared_ptr<KernelRequest>>& batch) {
  images_.clear();
  jobs_buf_.clear();
  for (const auto& r : batch) {
    const int offset = static_cast<int>(images_.size());
    images_.insert(images_.end(), r->images.begin(), r->images.end());
    for (NccJob j : r->jobs) {
      // A job naming an image outside its own request stays out of range after renumbering
      // (so the kernel rejects it instead of reading another session's image).
      const bool own = j.image >= 0 && j.image < static_cast<int>(r->images.size());
      j.image = own ? j.image + offset : -1;
      jobs_buf_.push_back(j);
    }
  }
  results_buf_.assign(jobs_buf_.size(), NccResult{});
  ++dispatches_;
  Status s = kernel_.run(images_, jobs_buf_, results_buf_);
  if (!s.ok()) return s;
  size_t k = 0;
  for (const auto& r : batch) {
    std::copy_n(results_buf_.begin() + k, r->jobs.size(), r->results.begin());
    k += r->jobs.size();
    r->status = Status::Ok();
  }
  return Status::Ok();
}

std::vector<std::shared_ptr<KernelRequest>> KernelBatcher::dispatch() {
  std::vector<std::shared_ptr<KernelRequest>> batch;
  std::shared_ptr<KernelRequest> r;
  while (queue_.try_pop(r)) batch.push_back(std::move(r));
  if (batch.empty()) return batch;

  for (const auto& q : batch) {
    if (q->results.size() < q->jobs.size()) {
      q->status = Status::Error("kernel request has " + std::to_string(q->jobs.size()) +
                                " jobs but room for " + std::to_string(q->results.size()) +
                                " results");
    }
  }
  std::vector<std::shared_ptr<KernelRequest>> runnable;
  for (const auto& q : batch)
    if (q->results.size() >= q->jobs.size()) runnable.push_back(q);

  if (!runnable.empty() && !run_batch(runnable).ok()) {
    // Attribute the failure: each request alone, so one session's bad job fails only it.
    for (const auto& q : runnable) {
      const std::vector<std::shared_ptr<KernelRequest>> one{q};
      if (Status s = run_batch(one); !s.ok()) q->status = s;
    }
  }
  requests_ += static_cast<int64_t>(batch.size());
  int64_t jobs = 0;
  for (const auto& q : batch) jobs += static_cast<int64_t>(q->jobs.size());
  jobs_ += jobs;
  int prev = max_requests_.load();
  const int n = static_cast<int>(batch.size());
  while (n > prev && !max_requests_.compare_exchange_weak(prev, n)) {
  }
  return batch;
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
