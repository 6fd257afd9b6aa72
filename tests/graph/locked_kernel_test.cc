// LockedKernel: concurrent texture edits and runs from TBB tasks give the serial results,
// including runs issued from inside an outer parallel loop (the isolation case).
#include "graph/locked_kernel.h"

#include <gtest/gtest.h>

#include <tbb/parallel_for.h>

#include "tests/graph/fake_session.h"

namespace gazeflow {
namespace {

using testing::make_frame;

struct Probe {
  StereoFrame frame;
  NccTexture texture;
  std::vector<NccJob> jobs;  // texture field filled per run
};

Probe make_probe(int k) {
  Probe p;
  p.frame = make_frame(200 + k, k);
  p.texture = {p.frame.right(cv::Rect(50 + k, 40, 41, 41)).clone(), {21, 41}};
  for (int j = 0; j < 12; ++j) p.jobs.push_back({j % 2, -1, cv::Rect(60 + j, 50, 17, 17)});
  return p;
}

// Adds its texture, runs, removes it: what every tracker does around its model.
std::vector<NccResult> run_probe(NccKernel& k, const Probe& p, Status* status) {
  int id = -1;
  *status = k.add_texture(p.texture, &id);
  std::vector<NccJob> jobs = p.jobs;
  for (auto& j : jobs) j.texture = id;
  std::vector<NccResult> res(jobs.size());
  const cv::Mat images[2] = {p.frame.right, p.frame.left};
  if (status->ok()) *status = k.run(images, jobs, res);
  if (status->ok()) *status = k.remove_texture(id);
  return res;
}

TEST(LockedKernel, ConcurrentUseMatchesSerialResults) {
  auto cpu = make_ncc_kernel_cpu();
  constexpr int kProbes = 24;
  std::vector<Probe> probes;
  std::vector<std::vector<NccResult>> serial;
  for (int k = 0; k < kProbes; ++k) {
    probes.push_back(make_probe(k));
    Status s;
    serial.push_back(run_probe(*cpu, probes.back(), &s));
    ASSERT_TRUE(s.ok()) << s.message();
  }
  LockedKernel locked(*cpu);
  EXPECT_STREQ(locked.name(), cpu->name());
  std::vector<std::vector<NccResult>> parallel(kProbes);
  std::vector<Status> status(kProbes);
  // The CPU kernel itself runs a parallel_for: each call waits on inner tasks while it holds
  // the mutex, the situation tbb::this_task_arena::isolate keeps from self-deadlocking.
  for (int round = 0; round < 3; ++round) {
    tbb::parallel_for(0, kProbes, [&](int k) { parallel[k] = run_probe(locked, probes[k], &status[k]); });
    for (int k = 0; k < kProbes; ++k) {
      ASSERT_TRUE(status[k].ok()) << status[k].message();
      ASSERT_EQ(parallel[k].size(), serial[k].size());
      for (size_t j = 0; j < serial[k].size(); ++j) {
        EXPECT_EQ(parallel[k][j].peak, serial[k][j].peak);
        EXPECT_EQ(parallel[k][j].score, serial[k][j].score);
      }
    }
  }
}

TEST(LockedKernel, ForwardsErrors) {
  auto cpu = make_ncc_kernel_cpu();
  LockedKernel locked(*cpu);
  EXPECT_FALSE(locked.remove_texture(12345).ok());
  EXPECT_FALSE(locked.update_texture(12345, cv::Mat(5, 5, CV_8UC1, cv::Scalar(1))).ok());
  int id = -1;
  EXPECT_FALSE(locked.add_texture({cv::Mat(4, 4, CV_8UC1, cv::Scalar(1)), {3, 5}}, &id).ok());
}

}  // namespace
}  // namespace gazeflow
