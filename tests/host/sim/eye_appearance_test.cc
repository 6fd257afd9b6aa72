// The simulator's eyes: named variants, lids that follow the eye's vertical rotation, and the
// variants rendering other eyes than the default one.
#include "host/sim/eye_appearance.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "host/sim/simulator.h"

namespace gazeflow {
namespace {

TEST(EyeAppearance, NamedVariantsAndAnError) {
  for (const std::string& n : eye_appearance_names()) {
    EyeAppearance a;
    EXPECT_TRUE(eye_appearance(n, &a).ok()) << n;
  }
  EyeAppearance dark, light, hooded;
  ASSERT_TRUE(eye_appearance("dark", &dark).ok());
  ASSERT_TRUE(eye_appearance("light", &light).ok());
  ASSERT_TRUE(eye_appearance("hooded", &hooded).ok());
  EXPECT_GT(light.iris_albedo, dark.iris_albedo);
  EXPECT_LT(hooded.upper_lid_mm, dark.upper_lid_mm);
  EyeAppearance a;
  const Status s = eye_appearance("blue", &a);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("dark, light, hooded"), std::string::npos) << s.message();
  SimOptions o;
  o.eyes = "blue";
  EXPECT_FALSE(o.Check().ok());
}

// Renders `frame` of driving (small cameras) with the given eyes and lid behaviour.
cv::Mat render(const std::string& eyes, bool follow, int frame) {
  SimOptions o;
  o.width = 696;
  o.height = 520;
  o.focal_px = 700;
  o.eyes = eyes;
  o.lids_follow_eyes = follow;
  std::unique_ptr<Simulator> sim;
  EXPECT_TRUE(Simulator::Create(o, &sim).ok());
  cv::Mat l, r;
  sim->render(frame, &l, &r, nullptr);
  return r;
}

// The first frame of driving whose eyes look down by at least `deg`.
int first_look_down(double deg) {
  SimOptions o;
  std::unique_ptr<Simulator> sim;
  EXPECT_TRUE(Simulator::Create(o, &sim).ok());
  for (int f = 0; f < sim->frame_count(); ++f)
    if (sim->state(f).eye_pitch_deg >= deg) return f;
  return -1;
}

TEST(EyeAppearance, LidsFollowALookDown) {
  const int f = first_look_down(15);
  ASSERT_GE(f, 0);
  // Looking down, the lids come down with the eye: the pixels change; looking ahead
  // (frame 0, eye pitch 0) they are where they were.
  EXPECT_GT(cv::norm(render("dark", true, f), render("dark", false, f), cv::NORM_L1), 500);
  EXPECT_EQ(cv::norm(render("dark", true, 0), render("dark", false, 0), cv::NORM_INF), 0);
}

TEST(EyeAppearance, VariantsRenderOtherEyesOnly) {
  const cv::Mat dark = render("dark", true, 0);
  for (const char* v : {"light", "hooded"}) {
    const cv::Mat other = render(v, true, 0);
    // (The camera's exposure follows the face's mean brightness, so every pixel may move by
    // a grey level or two; the eyes themselves change by far more.)
    cv::Mat absdiff;
    cv::absdiff(dark, other, absdiff);
    const cv::Mat diff = absdiff > 8;
    const cv::Rect changed = cv::boundingRect(diff);
    EXPECT_GT(cv::countNonZero(diff), 50) << v;
    // Only the eyes change: two eye openings about 20 px wide here, not the face.
    EXPECT_LT(changed.height, 30) << v;
    EXPECT_LT(changed.width, 120) << v;
  }
}

}  // namespace
}  // namespace gazeflow
