// Work a tracker hands off its frame path (bundle adjustment, §5.4.2). Whoever gets to it
// first runs it: a graph node as soon as it is handed over, or the tracker itself at the
// frame where it needs the result (so offline results never depend on timing, and a
// tracker driven without a graph still works).
//
//   auto job = std::make_shared<MyJob>(...);   // MyJob : BackgroundJob, implements execute()
//   node.try_put(job);                         // graph: job->run() on a worker
//   ...
//   job->wait();                               // tracker: runs it here unless started
#pragma once
#include <condition_variable>
#include <mutex>

namespace gazeflow {

class BackgroundJob {
 public:
  virtual ~BackgroundJob() = default;

  // Runs the work unless someone else has started it (then returns at once).
  void run();
  // Returns once the work is done: runs it here if nobody has started it, else waits.
  void wait();
  bool done() const;

 protected:
  // The work; called exactly once. Must not throw.
  virtual void execute() = 0;

 private:
  enum class State { kQueued, kRunning, kDone };
  bool claim();  // kQueued -> kRunning; false when already taken
  void finish();
  mutable std::mutex mutex_;
  std::condition_variable done_cv_;
  State state_ = State::kQueued;
};

}  // namespace gazeflow
