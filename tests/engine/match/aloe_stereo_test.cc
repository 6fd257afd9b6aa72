// Real-data stereo check on the rectified Middlebury "Aloe" pair shipped by opencv-doc:
// Harris corners of the left image matched along their row in the right image with the
// multisize kernel (21/41/61, every size > 0.5, left-right consistency), scored against
// the ground-truth disparity. The OpenCV ways (StereoSGBM; three cv::matchTemplate calls
// summed) are computed on the same corners for comparison.
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/match/stereo_matcher.h"

namespace gazeflow {
namespace {

constexpr int kMaxDisparity = 256;

struct Score {
  int corners = 0, accepted = 0, correct = 0, with_truth = 0;
  double accepted_frac() const { return with_truth ? double(accepted) / with_truth : 0; }
  double correct_frac() const { return accepted ? double(correct) / accepted : 0; }
};

class AloeStereo : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string d = GAZEFLOW_OPENCV_SAMPLES;
    left_ = cv::imread(d + "/aloeL.jpg", cv::IMREAD_GRAYSCALE);
    right_ = cv::imread(d + "/aloeR.jpg", cv::IMREAD_GRAYSCALE);
    truth_ = cv::imread(d + "/aloeGT.png", cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(left_.empty() || right_.empty() || truth_.empty())
        << "opencv-doc's aloe images are missing (scripts/setup installs opencv-doc)";
    if (truth_.channels() > 1) cv::cvtColor(truth_, truth_, cv::COLOR_BGR2GRAY);
    std::vector<cv::Point2f> all;
    cv::goodFeaturesToTrack(left_, all, 600, 0.01, 10, cv::noArray(), 3, true, 0.04);
    // Corners whose 61-px patch fits and whose ground truth is known.
    for (const auto& p : all) {
      const int x = cvRound(p.x), y = cvRound(p.y);
      if (x < 30 || y < 30 || x >= left_.cols - 30 || y >= left_.rows - 30) continue;
      if (truth_.at<uint8_t>(y, x) == 0) continue;
      corners_.push_back(p);
    }
  }

  double truth_at(const cv::Point2f& p) const { return truth_.at<uint8_t>(cvRound(p.y), cvRound(p.x)); }

  Score score(const std::vector<cv::Point2f>& pts, const std::vector<float>& disparity,
              const std::vector<bool>& accepted) const {
    Score s;
    s.corners = s.with_truth = static_cast<int>(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) {
      if (!accepted[i]) continue;
      ++s.accepted;
      s.correct += std::abs(disparity[i] - truth_at(pts[i])) <= 1.0;
    }
    return s;
  }

  Score run_multisize(NccKernel& kernel, const StereoMatchOptions& o) {
    // The pair is rectified: the epipolar line of (x, y) is row y; disparity 0..255.
    WindowFn fwd = [](const cv::Point2f& p) {
      const int x = cvRound(p.x), y = cvRound(p.y);
      return std::vector<cv::Rect>{cv::Rect(x - kMaxDisparity + 1, y, kMaxDisparity, 1)};
    };
    WindowFn back = [](const cv::Point2f& p) {
      const int x = cvRound(p.x), y = cvRound(p.y);
      return std::vector<cv::Rect>{cv::Rect(x, y, kMaxDisparity, 1)};
    };
    std::vector<StereoMatch> m;
    Status s = match_stereo(kernel, left_, right_, corners_, fwd, back, o, &m);
    EXPECT_TRUE(s.ok()) << s.message();
    std::vector<float> disp(m.size());
    std::vector<bool> acc(m.size());
    for (size_t i = 0; i < m.size(); ++i) {
      disp[i] = m[i].src.x - m[i].dst.x;
      acc[i] = m[i].accepted();
    }
    return score(corners_, disp, acc);
  }

  cv::Mat left_, right_, truth_;
  std::vector<cv::Point2f> corners_;
};

TEST_F(AloeStereo, MultisizeKernelBeatsSgbmAndSummedMatchTemplate) {
  ASSERT_GT(corners_.size(), 200u);
  auto kernel = make_ncc_kernel_cpu();
  StereoMatchOptions o;
  o.sizes = {21, 41, 61};
  const Score ours = run_multisize(*kernel, o);

  // OpenCV's StereoSGBM (HH, 256 disparities) at the same corners.
  auto sgbm = cv::StereoSGBM::create(0, kMaxDisparity, 5, 8 * 25, 32 * 25, 1, 0, 10, 100, 2,
                                     cv::StereoSGBM::MODE_HH);
  cv::Mat d16;
  sgbm->compute(left_, right_, d16);
  std::vector<float> sd(corners_.size());
  std::vector<bool> sa(corners_.size());
  for (size_t i = 0; i < corners_.size(); ++i) {
    const short v = d16.at<short>(cvRound(corners_[i].y), cvRound(corners_[i].x));
    sa[i] = v >= 0;
    sd[i] = v / 16.f;
  }
  const Score sgbm_score = score(corners_, sd, sa);

  // What a user would write with OpenCV: three cv::matchTemplate calls summed, the same
  // eq. 4.9 threshold, integer argmax, no consistency check.
  auto reference = make_ncc_kernel_opencv();
  StereoMatchOptions plain = o;
  plain.subpixel = false;
  plain.consistency_check = false;
  const Score mt = run_multisize(*reference, plain);

  std::printf("aloe: %d corners with ground truth\n", ours.with_truth);
  std::printf("  multisize kernel   accepted %5.1f%%, within 1 px %5.1f%%\n",
              100 * ours.accepted_frac(), 100 * ours.correct_frac());
  std::printf("  matchTemplate x3   accepted %5.1f%%, within 1 px %5.1f%%\n",
              100 * mt.accepted_frac(), 100 * mt.correct_frac());
  std::printf("  StereoSGBM HH      accepted %5.1f%%, within 1 px %5.1f%%\n",
              100 * sgbm_score.accepted_frac(), 100 * sgbm_score.correct_frac());

  // Floors on our figures (measured: 92.6% within 1 px of 75.5% accepted), and the
  // comparison with both OpenCV ways on the same corners.
  EXPECT_GT(ours.correct_frac(), 0.91);
  EXPECT_GT(ours.accepted_frac(), 0.74);
  EXPECT_GT(ours.accepted_frac(), sgbm_score.accepted_frac());
  EXPECT_GE(ours.correct_frac(), sgbm_score.correct_frac() - 0.005);
  EXPECT_GT(ours.correct_frac(), mt.correct_frac());
}

}  // namespace
}  // namespace gazeflow
