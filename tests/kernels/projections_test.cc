// Integral projections (eq. 6.1-6.2): each backend against cv::reduce.
#include <opencv2/core.hpp>

#include "tests/kernels/backend_fixture.h"

namespace gazeflow {
namespace {

class ProjectionsTest : public BackendTest {};

TEST_P(ProjectionsTest, MatchCvReduceAndClipRects) {
  cv::Mat a(240, 320, CV_8UC1), b(100, 90, CV_8UC1);
  cv::RNG rng(3);
  rng.fill(a, cv::RNG::UNIFORM, 0, 256);
  rng.fill(b, cv::RNG::UNIFORM, 0, 256);
  std::vector<cv::Mat> images = {a, b};
  std::vector<ProjectionJob> jobs = {{0, {10, 20, 64, 32}},  {1, {0, 0, 90, 100}},
                                     {0, {300, 230, 50, 50}},  // clipped to 20x10
                                     {1, {200, 200, 5, 5}},    // outside: empty
                                     {0, {5, 7, 1, 1}}};
  std::vector<ProjectionResult> r(jobs.size());
  ASSERT_TRUE(projections().run(images, jobs, r).ok());
  EXPECT_EQ(r[2].rect, cv::Rect(300, 230, 20, 10));
  EXPECT_TRUE(r[3].rect.empty());
  EXPECT_TRUE(r[3].row_means.empty());
  for (size_t i = 0; i < jobs.size(); ++i) {
    if (r[i].rect.empty()) continue;
    const cv::Mat roi = images[jobs[i].image](r[i].rect);
    cv::Mat rows, cols;
    cv::reduce(roi, rows, 1, cv::REDUCE_AVG, CV_64F);
    cv::reduce(roi, cols, 0, cv::REDUCE_AVG, CV_64F);
    ASSERT_EQ(static_cast<int>(r[i].row_means.size()), r[i].rect.height);
    ASSERT_EQ(static_cast<int>(r[i].col_means.size()), r[i].rect.width);
    for (int y = 0; y < r[i].rect.height; ++y)
      EXPECT_NEAR(r[i].row_means[y], rows.at<double>(y), 1e-3) << "job " << i << " row " << y;
    for (int x = 0; x < r[i].rect.width; ++x)
      EXPECT_NEAR(r[i].col_means[x], cols.at<double>(x), 1e-3) << "job " << i << " col " << x;
  }
}

TEST_P(ProjectionsTest, EmptyBatchAndBadImageIndex) {
  std::vector<ProjectionResult> r(1);
  EXPECT_TRUE(projections().run({}, {}, r).ok());
  cv::Mat a(10, 10, CV_8UC1, cv::Scalar(1));
  ProjectionJob j{3, {0, 0, 5, 5}};
  EXPECT_FALSE(projections().run(std::span<const cv::Mat>(&a, 1),
                                 std::span<const ProjectionJob>(&j, 1), r).ok());
}

INSTANTIATE_TEST_SUITE_P(Backends, ProjectionsTest, ::testing::Values("cpu", "vulkan"),
                         backend_param_name);

}  // namespace
}  // namespace gazeflow
