// BackgroundJob: the work runs exactly once, by whoever comes first; wait() runs it when
// nobody has and otherwise blocks until the runner is done.
#include "engine/pipeline/background_job.h"

#include <atomic>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

namespace gazeflow {
namespace {

class CountingJob final : public BackgroundJob {
 public:
  std::atomic<int> runs{0};
  std::atomic<bool> release{true};

 protected:
  void execute() override {
    while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ++runs;
  }
};

TEST(BackgroundJob, WaitRunsItWhenNobodyHas) {
  CountingJob job;
  EXPECT_FALSE(job.done());
  job.wait();
  EXPECT_TRUE(job.done());
  job.run();  // already taken: a no-op
  job.wait();
  EXPECT_EQ(job.runs, 1);
}

TEST(BackgroundJob, RunnerAndWaiterRaceButTheWorkRunsOnceAndWaitSeesItDone) {
  for (int trial = 0; trial < 20; ++trial) {
    CountingJob job;
    job.release = false;  // whoever claims it blocks in execute() until released
    std::atomic<bool> waited{false};
    std::thread runner([&] { job.run(); });
    std::thread waiter([&] {
      job.wait();
      waited = true;
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    EXPECT_FALSE(waited);  // the work is held: wait() cannot have returned
    job.release = true;
    waiter.join();
    runner.join();
    EXPECT_TRUE(job.done());
    EXPECT_EQ(job.runs, 1);
  }
}

}  // namespace
}  // namespace gazeflow
