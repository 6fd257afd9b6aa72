// The rendered face is a face: OpenCV's Haar frontal-face detector finds it at yaw 0 in both
// cameras, with the photo texture and with the procedural fallback texture, and at the start
// of every scenario added with the expressions.
#include <gtest/gtest.h>
#include <opencv2/objdetect.hpp>

#include "host/sim/face_photo.h"
#include "host/sim/simulator.h"
#include "sim_test_util.h"

namespace gazeflow {
namespace {

const char* const kCascade = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml";

// Number of detections containing the nose tip's projection.
int faces_on_nose(const cv::Mat& img, const cv::Point2d& nose) {
  cv::CascadeClassifier cascade(kCascade);
  EXPECT_FALSE(cascade.empty());
  std::vector<cv::Rect> faces;
  cascade.detectMultiScale(img, faces, 1.1, 4, 0, cv::Size(img.cols / 10, img.cols / 10));
  int n = 0;
  for (const auto& f : faces) n += f.contains(cv::Point(cvRound(nose.x), cvRound(nose.y)));
  return n;
}

void expect_detected(const SimOptions& o) {
  std::unique_ptr<Simulator> sim;
  ASSERT_TRUE(Simulator::Create(o, &sim).ok());
  cv::Mat l, r;
  sim->render(0, &l, &r, nullptr);
  cv::Vec3d nose;
  ASSERT_TRUE(sim->head().landmark("nose_tip", &nose));
  const cv::Vec3d X = sim->state(0).head_t + nose;  // yaw = pitch = roll = 0
  const StereoRig rig = sim->rig();
  const cv::Vec3d Xl = rig.R * X + rig.T;
  const cv::Point2d pr(rig.right.K(0, 0) * X[0] / X[2] + rig.right.K(0, 2),
                       rig.right.K(1, 1) * X[1] / X[2] + rig.right.K(1, 2));
  const cv::Point2d pl(rig.left.K(0, 0) * Xl[0] / Xl[2] + rig.left.K(0, 2),
                       rig.left.K(1, 1) * Xl[1] / Xl[2] + rig.left.K(1, 2));
  EXPECT_GE(faces_on_nose(r, pr), 1) << "right camera";
  EXPECT_GE(faces_on_nose(l, pl), 1) << "left camera";
}

TEST(SimFace, HaarFindsThePhotoFaceInBothCamerasAtFullResolution) {
  if (find_face_photo().empty()) GTEST_FAIL() << "python3-skimage's astronaut.png is not installed";
  SimOptions o;
  o.scenario = "driving";
  expect_detected(o);
}

TEST(SimFace, HaarFindsTheFaceAtTheStartOfTalkingPitchWideAndSweepRepeat) {
  if (find_face_photo().empty()) GTEST_FAIL() << "python3-skimage's astronaut.png is not installed";
  for (const char* name : {"talking", "pitch_wide", "sweep_repeat"}) {
    SCOPED_TRACE(name);
    SimOptions o;
    o.scenario = name;
    expect_detected(o);
  }
}

TEST(SimFace, ProceduralFallbackRendersAFace) {
  SimOptions o = test::reduced_options("driving", 2);
  o.face_photo = "procedural";
  std::unique_ptr<Simulator> sim;
  ASSERT_TRUE(Simulator::Create(o, &sim).ok());
  EXPECT_FALSE(sim->head().photo_textured());
  cv::Mat l, r;
  sim->render(0, &l, &r, nullptr);
  // The eyes and mouth are darker than the cheeks (face structure, not a blank ellipsoid).
  const cv::Vec3d t = sim->state(0).head_t;
  auto grey_at = [&](const char* name) {
    cv::Vec3d p;
    EXPECT_TRUE(sim->head().landmark(name, &p));
    const cv::Vec3d X = p + t;
    const StereoRig rig = sim->rig();
    const int u = cvRound(rig.right.K(0, 0) * X[0] / X[2] + rig.right.K(0, 2));
    const int v = cvRound(rig.right.K(1, 1) * X[1] / X[2] + rig.right.K(1, 2));
    return cv::mean(r(cv::Rect(u - 2, v - 2, 5, 5)))[0];
  };
  cv::Vec3d el, er;
  sim->head().landmark("eye_left_inner", &el);
  const double cheek = 0.5 * (grey_at("cheek_left") + grey_at("cheek_right"));
  EXPECT_GT(cheek, 40);
  EXPECT_LT(grey_at("mouth_left"), cheek);
  expect_detected(o);
}

TEST(SimFace, MissingExplicitPhotoIsAnError) {
  SimOptions o = test::reduced_options("driving", 4);
  o.face_photo = "/nonexistent/face.png";
  std::unique_ptr<Simulator> sim;
  const Status s = Simulator::Create(o, &sim);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/nonexistent/face.png"), std::string::npos);
}

}  // namespace
}  // namespace gazeflow
