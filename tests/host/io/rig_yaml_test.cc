// rig.yml checks (docs/formats.md "rig.yml", docs/guarantees.md "Strict input"): a NaN or zero
// focal length, a non-rotation R, a missing baseline or non-finite distortion are errors naming
// rig.yml and the key, not a run that ends "no face found".
#include "host/io/rig_yaml.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>

#include <gtest/gtest.h>

#include "engine/geometry/rotation.h"

namespace gazeflow {
namespace {

StereoRig good_rig() {
  StereoRig r;
  r.image_width = 1392;
  r.image_height = 1040;
  r.right.K = r.left.K = cv::Matx33d(1400, 0, 696, 0, 1400, 520, 0, 0, 1);
  r.R = rotation_from_ypr({-15, 0, 0});
  r.T = -(r.R * cv::Vec3d(-200, 0, 0));
  return r;
}

// Saves a rig changed by `edit` and loads it back.
Status round_trip(const std::function<void(StereoRig*)>& edit) {
  StereoRig r = good_rig();
  edit(&r);
  const std::string path =
      (std::filesystem::temp_directory_path() / ("gazeflow_rig_test_" + std::to_string(::getpid()) + ".yml"))
          .string();
  EXPECT_TRUE(save_rig(path, r).ok());
  StereoRig back;
  const Status s = load_rig(path, &back);
  std::filesystem::remove(path);
  return s;
}

TEST(RigYaml, AGoodRigLoads) { EXPECT_TRUE(round_trip([](StereoRig*) {}).ok()); }

TEST(RigYaml, BadValuesNameTheFileAndKey) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const struct {
    std::function<void(StereoRig*)> edit;
    const char* key;
  } cases[] = {
      {[&](StereoRig* r) { r->right.K(0, 0) = nan; }, "'K_right'"},
      {[](StereoRig* r) { r->left.K(1, 1) = 0; }, "'K_left'"},
      {[](StereoRig* r) { r->right.K(2, 2) = 0; }, "'K_right'"},
      {[&](StereoRig* r) { r->left.D(0, 1) = nan; }, "'D_left'"},
      {[](StereoRig* r) { r->R = cv::Matx33d::zeros(); }, "'R'"},
      {[](StereoRig* r) { r->R = cv::Matx33d::diag({1, 1, -1}); }, "'R'"},  // a reflection
      {[](StereoRig* r) { r->T = {0, 0, 0}; }, "'T'"},
      {[](StereoRig* r) { r->T = {5000, 0, 0}; }, "'T'"},
  };
  for (const auto& c : cases) {
    const Status s = round_trip(c.edit);
    ASSERT_FALSE(s.ok()) << c.key;
    EXPECT_NE(s.message().find("gazeflow_rig_test_"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find(c.key), std::string::npos) << s.message();
  }
}

}  // namespace
}  // namespace gazeflow
