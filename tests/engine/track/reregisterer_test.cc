// Re-registering by view change (§5.2): a texture once the view moved > 10 deg from every
// texture of the cluster, cut at the model projection, one per feature and frame, bounded.
#include "engine/track/reregisterer.h"

#include <gtest/gtest.h>

#include "engine/geometry/rotation.h"
#include "tests/engine/track/track_fixture.h"

namespace gazeflow {
namespace {

StereoFrame gradient_frame(const StereoRig& rig, int index) {
  StereoFrame f;
  f.index = index;
  f.right.create(rig.image_height, rig.image_width, CV_8UC1);
  for (int y = 0; y < f.right.rows; ++y)
    for (int x = 0; x < f.right.cols; ++x) f.right.at<uint8_t>(y, x) = (x * 7 + y * 13) % 251;
  f.left = 255 - f.right;
  return f;
}

TEST(Reregisterer, CapturesANewViewOnceItIsFarEnough) {
  const StereoRig rig = testing::converged_test_rig(false);
  FaceModel m = testing::small_face_model();
  const Reregisterer rr(rig, {}, 61);
  const StereoFrame frame = gradient_frame(rig, 30);
  std::vector<int> grown;
  // 5 deg from the creation view: every cluster covers it.
  rr.update(frame, {rotation_from_ypr({5, 0, 0}), m.centre_in_cam}, 0.9, &m, &grown);
  EXPECT_TRUE(grown.empty());
  // 25 deg: every visible feature gains exactly one texture this frame; feature 0 (azimuth
  // -40, hidden beyond -40 + 60 = 20 deg) none.
  const Pose p{rotation_from_ypr({25, 0, 0}), m.centre_in_cam};
  rr.update(frame, p, 0.9, &m, &grown);
  EXPECT_EQ(grown, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(m.features[0].cluster.size(), 2u);
  for (const Feature& f : m.features) {
    if (f.id == 0) continue;
    ASSERT_EQ(f.cluster.size(), 3u);
    const Texture& t = f.cluster.back();
    EXPECT_EQ(t.frame, 30);
    EXPECT_EQ(t.patch.rows, 61);
    EXPECT_EQ(t.right_from_model.R, p.R);
    // Cut centred on the model projection in its camera.
    cv::Point2d px;
    ASSERT_TRUE(project(rig, t.camera, p.apply(f.position), &px));
    const cv::Mat& img = t.camera == Camera::kRight ? frame.right : frame.left;
    const cv::Rect r(cvRound(px.x) - 30, cvRound(px.y) - 30, 61, 61);
    EXPECT_EQ(cv::norm(t.patch, img(r), cv::NORM_INF), 0);
  }
}

TEST(Reregisterer, LowConfidenceFullClustersAndHiddenFeaturesGetNothing) {
  const StereoRig rig = testing::converged_test_rig(false);
  FaceModel m = testing::small_face_model();
  ReregisterOptions o;
  o.max_cluster = 3;
  const Reregisterer rr(rig, o, 61);
  const StereoFrame frame = gradient_frame(rig, 1);
  std::vector<int> grown;
  rr.update(frame, {rotation_from_ypr({25, 0, 0}), m.centre_in_cam}, 0.3, &m, &grown);
  EXPECT_TRUE(grown.empty());
  rr.update(frame, {rotation_from_ypr({25, 0, 0}), m.centre_in_cam}, 0.9, &m, &grown);
  rr.update(frame, {rotation_from_ypr({45, 0, 0}), m.centre_in_cam}, 0.9, &m, &grown);
  // The 45 deg frame: clusters are full (3); feature 0 (azimuth -40) is hidden at both poses.
  EXPECT_TRUE(grown.empty());
  for (const Feature& f : m.features) EXPECT_EQ(f.cluster.size(), f.id == 0 ? 2u : 3u);
}

}  // namespace
}  // namespace gazeflow
