// TextureBank: one atlas slot per texture and camera, nearest-view choice (eq. 5.7), warps
// written only when they change (§5.1.1), atlas errors returned with the feature named.
#include "engine/track/texture_bank.h"

#include <gtest/gtest.h>

#include "engine/geometry/rotation.h"
#include "tests/engine/track/track_fixture.h"

namespace gazeflow {
namespace {

Pose turned(const FaceModel& m, double yaw) {
  return {rotation_from_ypr({yaw, 0, 0}), m.centre_in_cam};
}

TEST(TextureBank, LoadsTwoSlotsPerTextureAndReleasesThem) {
  const StereoRig rig = testing::converged_test_rig(false);
  FaceModel m = testing::small_face_model();
  auto cpu = make_ncc_kernel_cpu();
  testing::AtlasCountingKernel k(*cpu);
  TextureBank bank(rig, {});
  ASSERT_TRUE(bank.load(m, k).ok());
  EXPECT_EQ(bank.slots(), 5 * 2 * 2);
  EXPECT_EQ(k.adds, 20);
  // A texture appended to a cluster gets its slots on sync, and only it.
  m.features[2].cluster.push_back(m.features[2].cluster[0]);
  ASSERT_TRUE(bank.sync(m.features[2], k).ok());
  EXPECT_EQ(k.adds, 22);
  ASSERT_TRUE(bank.sync(m.features[2], k).ok());
  EXPECT_EQ(k.adds, 22);
  ASSERT_TRUE(bank.remove(m.features[2].id, k).ok());
  EXPECT_EQ(bank.slots(), 16);
  ASSERT_TRUE(bank.release(k).ok());
  EXPECT_EQ(bank.slots(), 0);
  EXPECT_EQ(k.removes, 22);
}

TEST(TextureBank, NearestTexturesAreThoseSeenFromTheClosestView) {
  const StereoRig rig = testing::converged_test_rig(false);
  FaceModel m = testing::small_face_model();
  Feature& f = m.features[2];
  Texture t20 = f.cluster[0];
  t20.right_from_model = turned(m, 20);
  f.cluster.push_back(t20);  // index 2: the right camera at yaw 20
  TextureBank bank(rig, {});
  // The left camera sees the creation face as the right one would at about yaw -15. So at
  // yaw 18 the right camera's view is closest to texture 2, then to 0 (18 deg) before 1 (33);
  // at yaw 0, closest to texture 0 and then 1.
  EXPECT_EQ(bank.nearest(f, Camera::kRight, turned(m, 18)), (std::vector<int>{2, 0}));
  EXPECT_EQ(bank.nearest(f, Camera::kRight, turned(m, 0)), (std::vector<int>{0, 1}));
  EXPECT_EQ(bank.nearest(f, Camera::kLeft, turned(m, 0))[0], 1);
}

TEST(TextureBank, WarpedSlotIsRewrittenOnlyWhenTheWarpChanges) {
  const StereoRig rig = testing::converged_test_rig(false);
  const FaceModel m = testing::small_face_model();
  auto cpu = make_ncc_kernel_cpu();
  testing::AtlasCountingKernel k(*cpu);
  TextureBank bank(rig, {});
  ASSERT_TRUE(bank.load(m, k).ok());
  const Feature& f = m.features[1];
  int id = -1;
  // Creation texture in its own camera at the creation pose: no warp, no upload.
  ASSERT_TRUE(bank.warped_slot(f, 0, Camera::kRight, m.initial_pose(), k, &id).ok());
  EXPECT_GE(id, 0);
  EXPECT_EQ(k.updates, 0);
  ASSERT_TRUE(bank.warped_slot(f, 0, Camera::kRight, turned(m, 25), k, &id).ok());
  EXPECT_EQ(k.updates, 1);
  ASSERT_TRUE(bank.warped_slot(f, 0, Camera::kRight, turned(m, 25.2), k, &id).ok());
  EXPECT_EQ(k.updates, 1);  // within min_warp of what the slot holds
  // The other camera's slot of the same texture is independent.
  int left_id = -1;
  ASSERT_TRUE(bank.warped_slot(f, 0, Camera::kLeft, turned(m, 25), k, &left_id).ok());
  EXPECT_NE(left_id, id);
  TextureBankOptions no_warp;
  no_warp.warp = false;
  TextureBank plain(rig, no_warp);
  ASSERT_TRUE(plain.load(m, k).ok());
  const int before = k.updates;
  ASSERT_TRUE(plain.warped_slot(f, 0, Camera::kRight, turned(m, 25), k, &id).ok());
  EXPECT_EQ(k.updates, before);
}

TEST(TextureBank, AtlasErrorsAreReturnedNamingTheFeature) {
  const StereoRig rig = testing::converged_test_rig(false);
  const FaceModel m = testing::small_face_model();
  auto cpu = make_ncc_kernel_cpu();
  testing::AtlasCountingKernel k(*cpu, /*fail_after=*/5);
  TextureBank bank(rig, {});
  const Status s = bank.load(m, k);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("feature 1"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("atlas full"), std::string::npos) << s.message();
  int id;
  EXPECT_FALSE(bank.warped_slot(m.features[4], 0, Camera::kRight, m.initial_pose(), k, &id).ok());
}

}  // namespace
}  // namespace gazeflow
