// KernelBatcher: concatenated requests give each request exactly its solo results; failures
// are charged to the request that causes them.
#include "graph/kernel_batcher.h"

#include <gtest/gtest.h>

#include "tests/graph/fake_session.h"

namespace gazeflow {
namespace {

using testing::CountingKernel;
using testing::make_frame;

struct Request final : KernelRequest {
  Request(const StereoFrame& f, std::vector<NccJob> j) : frame(f), job_store(std::move(j)) {
    image_store[0] = frame.right;
    image_store[1] = frame.left;
    images = std::span<const cv::Mat>(image_store, 2);
    jobs = job_store;
    result_store.resize(job_store.size());
    results = result_store;
  }
  StereoFrame frame;
  cv::Mat image_store[2];
  std::vector<NccJob> job_store;
  std::vector<NccResult> result_store;
};

std::vector<NccJob> jobs_for(int texture, int n, int shift) {
  std::vector<NccJob> jobs;
  for (int k = 0; k < n; ++k)
    jobs.push_back({k % 2, texture, cv::Rect(40 + 7 * k + shift, 30 + 3 * k, 21, 15)});
  return jobs;
}

TEST(KernelBatcher, OneCallPerDispatchWithSoloResults) {
  auto cpu = make_ncc_kernel_cpu();
  CountingKernel kernel(*cpu);
  std::vector<int> textures;
  std::vector<StereoFrame> frames;
  for (uint32_t s = 0; s < 3; ++s) {
    frames.push_back(make_frame(100 + s, static_cast<int>(s)));
    int id = -1;
    ASSERT_TRUE(kernel.add_texture({frames.back().right(cv::Rect(60, 40, 31, 31)).clone(), {15, 31}}, &id).ok());
    textures.push_back(id);
  }
  KernelBatcher batcher(kernel);
  std::vector<std::shared_ptr<Request>> reqs;
  for (int s = 0; s < 3; ++s) {
    reqs.push_back(std::make_shared<Request>(frames[s], jobs_for(textures[s], 4 + s, s)));
    batcher.submit(reqs.back());
  }
  EXPECT_EQ(batcher.pending(), 3);
  const auto done = batcher.dispatch();
  ASSERT_EQ(done.size(), 3u);
  EXPECT_EQ(kernel.runs, 1);
  for (int s = 0; s < 3; ++s) {
    EXPECT_EQ(done[s].get(), reqs[s].get());  // submission order
    ASSERT_TRUE(reqs[s]->status.ok()) << reqs[s]->status.message();
    Request solo(frames[s], jobs_for(textures[s], 4 + s, s));
    ASSERT_TRUE(cpu->run(solo.images, solo.jobs, solo.results).ok());
    for (size_t j = 0; j < solo.result_store.size(); ++j) {
      const NccResult &a = reqs[s]->result_store[j], &b = solo.result_store[j];
      EXPECT_EQ(a.valid, b.valid);
      EXPECT_EQ(a.peak, b.peak);
      EXPECT_EQ(a.subpixel, b.subpixel);
      EXPECT_EQ(a.score, b.score);
      EXPECT_EQ(a.window, b.window);
    }
  }
  const BatchStats st = batcher.stats();
  EXPECT_EQ(st.dispatches, 1);
  EXPECT_EQ(st.requests, 3);
  EXPECT_EQ(st.jobs, 4 + 5 + 6);
  EXPECT_EQ(st.max_requests, 3);
  EXPECT_TRUE(batcher.dispatch().empty());  // nothing queued: no kernel call
  EXPECT_EQ(kernel.runs, 1);
}

TEST(KernelBatcher, FailureIsChargedToItsRequest) {
  auto cpu = make_ncc_kernel_cpu();
  const StereoFrame f = make_frame(7, 0);
  int id = -1;
  ASSERT_TRUE(cpu->add_texture({f.right(cv::Rect(60, 40, 31, 31)).clone(), {15, 31}}, &id).ok());
  KernelBatcher batcher(*cpu);
  auto good = std::make_shared<Request>(f, jobs_for(id, 3, 0));
  auto bad_texture = std::make_shared<Request>(f, jobs_for(id + 1000, 2, 0));
  // Image 2 exists in the batch (the next request's right image) but not in this request.
  auto bad_image = std::make_shared<Request>(f, std::vector<NccJob>{{2, id, cv::Rect(50, 50, 5, 5)}});
  auto good2 = std::make_shared<Request>(f, jobs_for(id, 2, 3));
  for (auto& r : {good, bad_texture, bad_image, good2}) batcher.submit(r);
  batcher.dispatch();
  EXPECT_TRUE(good->status.ok());
  EXPECT_TRUE(good2->status.ok());
  EXPECT_FALSE(bad_texture->status.ok());
  EXPECT_FALSE(bad_image->status.ok());
  EXPECT_TRUE(good->result_store[0].valid);
  EXPECT_TRUE(good2->result_store[1].valid);
}

TEST(KernelBatcher, TooFewResultSlotsIsAnError) {
  auto cpu = make_ncc_kernel_cpu();
  const StereoFrame f = make_frame(8, 0);
  int id = -1;
  ASSERT_TRUE(cpu->add_texture({f.right(cv::Rect(60, 40, 31, 31)).clone(), {15, 31}}, &id).ok());
  KernelBatcher batcher(*cpu);
  auto r = std::make_shared<Request>(f, jobs_for(id, 3, 0));
  r->results = r->results.first(2);
  batcher.submit(r);
  batcher.dispatch();
  EXPECT_FALSE(r->status.ok());
}

}  // namespace
}  // namespace gazeflow
