// Real-data stereo check on the rectified Middlebury "Aloe" pair shipped by opencv-doc:
// Harris corners of the left image matched along their row in the right image with the
// multisize kernel (every size > 0.5, left-right consistency), scored against the
// ground-truth disparity. The OpenCV ways (StereoSGBM; three cv::matchTemplate calls
// summed) are computed on the same corners for comparison.
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/engine/match/rectified_stereo_eval.h"

namespace gazeflow {
namespace {

class AloeStereo : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string d = GAZEFLOW_OPENCV_SAMPLES;
    c_.name = "aloe";
    c_.left = cv::imread(d + "/aloeL.jpg", cv::IMREAD_GRAYSCALE);
    c_.right = cv::imread(d + "/aloeR.jpg", cv::IMREAD_GRAYSCALE);
    cv::Mat truth = cv::imread(d + "/aloeGT.png", cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(c_.left.empty() || c_.right.empty() || truth.empty())
        << "opencv-doc's aloe images are missing (scripts/setup installs opencv-doc)";
    if (truth.channels() > 1) cv::cvtColor(truth, truth, cv::COLOR_BGR2GRAY);
    // Corners whose 61-px patch fits and whose ground truth is known (0 = unknown).
    for (const auto& p : stereo_test_corners(c_.left)) {
      const int x = cvRound(p.x), y = cvRound(p.y);
      if (x < 30 || y < 30 || x >= c_.left.cols - 30 || y >= c_.left.rows - 30) continue;
      if (truth.at<uint8_t>(y, x) == 0) continue;
      c_.corners.push_back(p);
      c_.truth.push_back(truth.at<uint8_t>(y, x));
    }
  }

  RectifiedCase c_;
};

TEST_F(AloeStereo, MultisizeKernelBeatsSgbmAndSummedMatchTemplate) {
  ASSERT_GT(c_.corners.size(), 200u);
  auto kernel = make_ncc_kernel_cpu();
  StereoMatchOptions o;
  o.sizes = {21, 41, 61};
  o.rule = MultisizeRule::kSummed;  // eq. 4.8-4.9 as printed
  const StereoScore ours = score_multisize(*kernel, c_, o).all;
  const StereoScore sgbm = score_sgbm(c_).all;

  // What a user would write with OpenCV: three cv::matchTemplate calls summed, the same
  // eq. 4.9 threshold, integer argmax, no consistency check.
  auto reference = make_ncc_kernel_opencv();
  StereoMatchOptions plain = o;
  plain.subpixel = false;
  plain.consistency_check = false;
  const StereoScore mt = score_multisize(*reference, c_, plain).all;

  std::printf("aloe: %d corners with ground truth\n", ours.corners);
  std::printf("  multisize kernel   accepted %5.1f%%, within 1 px %5.1f%%\n",
              100 * ours.accepted_frac(), 100 * ours.correct_frac());
  std::printf("  matchTemplate x3   accepted %5.1f%%, within 1 px %5.1f%%\n",
              100 * mt.accepted_frac(), 100 * mt.correct_frac());
  std::printf("  StereoSGBM HH      accepted %5.1f%%, within 1 px %5.1f%%\n",
              100 * sgbm.accepted_frac(), 100 * sgbm.correct_frac());

  // Floors on our figures (measured: 92.6% within 1 px of 75.5% accepted), and the
  // comparison with both OpenCV ways on the same corners.
  EXPECT_GT(ours.correct_frac(), 0.91);
  EXPECT_GT(ours.accepted_frac(), 0.74);
  EXPECT_GT(ours.accepted_frac(), sgbm.accepted_frac());
  EXPECT_GE(ours.correct_frac(), sgbm.correct_frac() - 0.005);
  EXPECT_GT(ours.correct_frac(), mt.correct_frac());
}

// The size-consistent rule against the summed one and SGBM, with the tracking sizes the
// test above uses and with the stereo sizes of model creation (25/61/91: corners within
// 45 px of the border get no window and count as not accepted).
TEST_F(AloeStereo, SizeConsistentRuleIsMoreAccurateAtNoLowerAcceptance) {
  ASSERT_GT(c_.corners.size(), 200u);
  auto kernel = make_ncc_kernel_cpu();
  const StereoScore sgbm = score_sgbm(c_).all;
  std::printf("aloe: %zu corners with ground truth; StereoSGBM HH accepted %5.1f%%, within 1 px %5.1f%%\n",
              c_.corners.size(), 100 * sgbm.accepted_frac(), 100 * sgbm.correct_frac());
  struct Expect {
    std::vector<int> sizes;
    double accepted, correct;  // floors, about a point under the measured values
  };
  // Measured: 21/41/61 summed 75.5 % / 92.6 %, consistent 76.4 % / 94.3 %;
  //           25/61/91 summed 68.4 % / 92.6 %, consistent 70.8 % / 93.4 %; SGBM 65.2 % / 92.8 %.
  for (const Expect& e : {Expect{{21, 41, 61}, 0.755, 0.935}, Expect{{25, 61, 91}, 0.70, 0.928}}) {
    StereoMatchOptions o;
    o.sizes = e.sizes;
    o.rule = MultisizeRule::kSummed;
    const StereoScore summed = score_multisize(*kernel, c_, o).all;
    o.rule = MultisizeRule::kConsistent;
    const StereoScore consistent = score_multisize(*kernel, c_, o).all;
    std::printf("  sizes %d/%d/%d: summed accepted %5.1f%%, within 1 px %5.1f%%; "
                "size-consistent accepted %5.1f%%, within 1 px %5.1f%%\n",
                e.sizes[0], e.sizes[1], e.sizes[2], 100 * summed.accepted_frac(),
                100 * summed.correct_frac(), 100 * consistent.accepted_frac(),
                100 * consistent.correct_frac());
    EXPECT_GT(consistent.accepted_frac(), e.accepted) << e.sizes.back();
    EXPECT_GT(consistent.correct_frac(), e.correct) << e.sizes.back();
    EXPECT_GE(consistent.accepted_frac(), summed.accepted_frac()) << e.sizes.back();
    EXPECT_GE(consistent.correct_frac(), sgbm.correct_frac()) << e.sizes.back();
  }
}

}  // namespace
}  // namespace gazeflow
