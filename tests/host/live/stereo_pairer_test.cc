// Timestamp pairing of two free-running cameras: jitter within the tolerance pairs, a lone
// image is dropped and counted, the nearest partner wins, arrival order does not matter.
#include "host/live/stereo_pairer.h"

#include <gtest/gtest.h>

#include <random>

namespace gazeflow {
namespace {

cv::Mat tagged(int v) { return cv::Mat(1, 1, CV_8UC1, cv::Scalar(v)); }
int tag(const cv::Mat& m) { return m.at<uint8_t>(0, 0); }

TEST(StereoPairer, PairsJitteredFramesWhateverCameraArrivesFirst) {
  StereoPairer p(0.010);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.004, 0.004);
  std::bernoulli_distribution right_first(0.5);
  int pairs = 0;
  for (int k = 0; k < 100; ++k) {
    const double t = k / 30.0;
    const double tr = t + jitter(rng), tl = t + jitter(rng);
    StereoPairer::Pair pair;
    bool got = false;
    if (right_first(rng)) {
      got |= p.add(0, tr, tagged(k % 200), &pair);
      got |= p.add(1, tl, tagged(k % 200), &pair);
    } else {
      got |= p.add(1, tl, tagged(k % 200), &pair);
      got |= p.add(0, tr, tagged(k % 200), &pair);
    }
    ASSERT_TRUE(got) << "frame " << k;
    EXPECT_EQ(tag(pair.right), k % 200);
    EXPECT_EQ(tag(pair.left), k % 200);
    EXPECT_NEAR(pair.time_s, t, 0.0041);
    ++pairs;
  }
  EXPECT_EQ(pairs, 100);
  EXPECT_EQ(p.unpaired(), 0);
}

TEST(StereoPairer, AnImageWithoutAPartnerIsDroppedAndCounted) {
  StereoPairer p(0.010);
  StereoPairer::Pair pair;
  EXPECT_FALSE(p.add(0, 0.000, tagged(1), &pair));
  EXPECT_TRUE(p.add(1, 0.002, tagged(1), &pair));
  // The left camera misses a frame: right 2 has no partner and goes when left 3 comes.
  EXPECT_FALSE(p.add(0, 0.033, tagged(2), &pair));
  EXPECT_FALSE(p.add(0, 0.067, tagged(3), &pair));
  ASSERT_TRUE(p.add(1, 0.068, tagged(3), &pair));
  EXPECT_EQ(tag(pair.right), 3);
  EXPECT_EQ(tag(pair.left), 3);
  EXPECT_EQ(p.unpaired(), 1);
}

TEST(StereoPairer, TheNearerPartnerWinsOverAnEarlierOne) {
  StereoPairer p(0.020);
  StereoPairer::Pair pair;
  // Right at 0 and 0.030; left at 0.016 is within tolerance of both but nearer the second.
  EXPECT_FALSE(p.add(0, 0.000, tagged(1), &pair));
  EXPECT_FALSE(p.add(0, 0.030, tagged(2), &pair));
  ASSERT_TRUE(p.add(1, 0.026, tagged(2), &pair));
  EXPECT_EQ(tag(pair.right), 2);
  EXPECT_EQ(p.unpaired(), 1);
}

}  // namespace
}  // namespace gazeflow
