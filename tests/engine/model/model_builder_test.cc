// Initial model formation (§4.2.1-4.2.2) from triangulated synthetic stereo matches.
#include "tests/engine/test_rig.h"
#include "engine/model/model_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "engine/geometry/projection.h"
#include "engine/geometry/rotation.h"
#include "engine/geometry/triangulation.h"

namespace gazeflow {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kPatch = 31;

StereoRig make_rig() { return testing::converged_test_rig(true); }

enum Kind { kSurface, kNose, kFar, kNear, kBadMatch };

struct Scene {
  std::vector<ModelCandidate> candidates;
  std::vector<Kind> kind;
};

const Cylinder kTruth{-40, 800, 80};

cv::Vec3d on_face(double a_deg, double y, double radial) {
  const double r = kTruth.radius_mm + radial;
  return {kTruth.x_mm + r * std::sin(a_deg * kDeg), y, kTruth.z_mm - r * std::cos(a_deg * kDeg)};
}

// Projects X into both images (0.2 px noise), triangulates, and attaches patches whose
// grey level encodes the candidate index.
void add(const StereoRig& rig, const cv::Vec3d& X, Kind kind, std::mt19937& rng, Scene* s) {
  std::normal_distribution<double> noise(0, 0.2);
  cv::Point2d r, l;
  ASSERT_TRUE(project(rig, Camera::kRight, X, &r));
  ASSERT_TRUE(project(rig, Camera::kLeft, X, &l));
  r += cv::Point2d(noise(rng), noise(rng));
  l += cv::Point2d(noise(rng), noise(rng));
  if (kind == kBadMatch) l.y += 10;  // a false match off the epipolar line
  const TriangulatedPoint t = triangulate(rig, r, l);
  ASSERT_TRUE(t.valid);
  ModelCandidate c;
  c.X_right = t.X;
  c.right_px = r;
  c.left_px = l;
  const int i = static_cast<int>(s->candidates.size());
  c.right_patch = cv::Mat(kPatch, kPatch, CV_8UC1, cv::Scalar(i % 256));
  c.left_patch = cv::Mat(kPatch, kPatch, CV_8UC1, cv::Scalar((i + 100) % 256));
  c.reprojection_px = t.max_error_px();
  s->candidates.push_back(c);
  s->kind.push_back(kind);
}

Scene make_scene(int n_surface, std::mt19937& rng) {
  const StereoRig rig = make_rig();
  Scene s;
  std::uniform_real_distribution<double> az(-60, 60), y(-70, 70), noise(-0.5, 0.5);
  for (int i = 0; i < n_surface; ++i)
    add(rig, on_face(az(rng), y(rng), noise(rng)), kSurface, rng, &s);
  // Nose: 20-28 mm proud of the cylinder, so 100-108 mm from the axis (kept, §4.2.1).
  for (int i = 0; i < 6; ++i)
    add(rig, on_face(-6 + 2.0 * i, -10 + 5.0 * i, 20 + 1.5 * i), kNose, rng, &s);
  // Background behind the head's side and matches deep inside the head: out of 50-120 mm.
  for (int i = 0; i < 4; ++i) add(rig, on_face(-50 + 30.0 * i, 20, 70 + 10.0 * i), kFar, rng, &s);
  for (int i = 0; i < 3; ++i) add(rig, on_face(-20 + 20.0 * i, -30, -45 - 5.0 * i), kNear, rng, &s);
  for (int i = 0; i < 2; ++i) add(rig, on_face(15.0 + 10 * i, 5, 0), kBadMatch, rng, &s);
  return s;
}

TEST(ModelBuilder, BuildsTheModelOfEq417To420) {
  std::mt19937 data_rng(21);
  const Scene scene = make_scene(40, data_rng);
  const StereoRig rig = make_rig();
  std::mt19937 rng(1);
  FaceModel model;
  ModelBuildReport report;
  const Status s = build_face_model(rig, scene.candidates, 17, {}, rng, &model, &report);
  ASSERT_TRUE(s.ok()) << s.message();

  // Fates: nose kept although the cylinder fit calls it an outlier; far/near rejected by
  // the 50-120 mm range; bad matches by reprojection.
  double sum_y = 0;
  int kept = 0;
  for (size_t i = 0; i < scene.kind.size(); ++i) {
    const Kind k = scene.kind[i];
    const CandidateFate expected = k == kBadMatch              ? CandidateFate::kReprojection
                                   : (k == kFar || k == kNear) ? CandidateFate::kAxisDistance
                                                               : CandidateFate::kKept;
    EXPECT_EQ(report.fate[i], expected) << "candidate " << i << " kind " << k;
    if (report.fate[i] != CandidateFate::kKept) {
      EXPECT_EQ(report.feature_id[i], -1);
      continue;
    }
    sum_y += scene.candidates[i].X_right[1];
    ++kept;
  }
  int nose_cylinder_outliers = 0, fitted_index = 0;
  for (size_t i = 0; i < scene.kind.size(); ++i) {
    if (scene.kind[i] == kBadMatch) continue;
    if (scene.kind[i] == kNose && !report.cylinder.inliers[fitted_index]) ++nose_cylinder_outliers;
    ++fitted_index;
  }
  EXPECT_EQ(nose_cylinder_outliers, 6);
  EXPECT_EQ(report.n_fitted, static_cast<int>(scene.kind.size()) - 2);
  EXPECT_EQ(report.n_kept, kept);
  EXPECT_EQ(kept, 46);
  ASSERT_EQ(static_cast<int>(model.features.size()), kept);

  // Eq. 4.17: (x_o, z_o) from the cylinder, y_o the mean y of the kept points.
  EXPECT_NEAR(model.centre_in_cam[0], kTruth.x_mm, 1.0);
  EXPECT_NEAR(model.centre_in_cam[2], kTruth.z_mm, 1.0);
  EXPECT_NEAR(model.cylinder.radius_mm, kTruth.radius_mm, 1.0);
  EXPECT_NEAR(model.centre_in_cam[1], sum_y / kept, 1e-9);
  EXPECT_EQ(model.init_frame, 17);

  // V0 points at the rig centre (-100, 0, 0) in the x-z plane.
  const cv::Vec3d to_rig(-100 - model.centre_in_cam[0], 0, -model.centre_in_cam[2]);
  EXPECT_LT(cv::norm(model.view_vector - to_rig / cv::norm(to_rig)), 1e-12);

  ASSERT_EQ(model.keyframes.size(), 1u);
  const Keyframe& k0 = model.keyframes[0];
  EXPECT_EQ(k0.frame, 17);
  EXPECT_LT(cv::norm(k0.right_from_model.t - model.centre_in_cam), 1e-12);
  ASSERT_EQ(k0.observations.size(), 2u * kept);

  for (size_t i = 0; i < scene.kind.size(); ++i) {
    if (report.feature_id[i] < 0) continue;
    const ModelCandidate& c = scene.candidates[i];
    const Feature* f = model.find_feature(report.feature_id[i]);
    ASSERT_NE(f, nullptr);
    // Eq. 4.18: model frame = camera frame translated by m_o.
    EXPECT_LT(cv::norm(f->position - (c.X_right - model.centre_in_cam)), 1e-12);
    EXPECT_LT(cv::norm(k0.right_from_model.apply(f->position) - c.X_right), 1e-9);
    EXPECT_NEAR(f->azimuth_deg, model.azimuth_deg(f->position), 1e-12);
    EXPECT_NEAR(f->limits.min_yaw_deg, f->azimuth_deg - 60, 1e-12);
    EXPECT_NEAR(f->limits.max_yaw_deg, f->azimuth_deg + 60, 1e-12);
    EXPECT_EQ(f->provenance.origin, FeatureOrigin::kInitialModel);
    EXPECT_EQ(f->provenance.frame, 17);
    EXPECT_EQ(f->provenance.keyframe, k0.id);
    // Eq. 4.19: C_i = {T^(r), T^(l)}.
    ASSERT_EQ(f->cluster.size(), 2u);
    EXPECT_EQ(f->cluster[0].camera, Camera::kRight);
    EXPECT_EQ(f->cluster[1].camera, Camera::kLeft);
    EXPECT_EQ(cv::norm(f->cluster[0].patch, c.right_patch, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(f->cluster[1].patch, c.left_patch, cv::NORM_INF), 0);
    EXPECT_NE(f->cluster[0].patch.data, c.right_patch.data);  // owned copies
    for (const Texture& t : f->cluster) {
      EXPECT_EQ(t.frame, 17);
      // Captured at the creation pose: the view every later warp starts from.
      EXPECT_EQ(t.right_from_model.R, model.initial_pose().R);
      EXPECT_EQ(t.right_from_model.t, model.initial_pose().t);
    }
    int seen = 0;
    for (const Observation& o : k0.observations) {
      if (o.feature_id != f->id) continue;
      ++seen;
      EXPECT_EQ(o.pixel, o.camera == Camera::kRight ? c.right_px : c.left_px);
    }
    EXPECT_EQ(seen, 2);
  }
  // At creation a feature is visible iff it lies within 60 deg of V0 (V0 is ~4 deg off -z
  // here, so the outermost cheek points start hidden); a 70 deg turn hides the far side.
  int hidden_at_creation = 0;
  for (const Feature& f : model.features) {
    EXPECT_EQ(f.visible({0, 0, 0}), std::abs(f.azimuth_deg) <= 60) << f.azimuth_deg;
    hidden_at_creation += !f.visible({0, 0, 0});
  }
  EXPECT_LE(hidden_at_creation, 3);
  EXPECT_LT(model.visible_features({70, 0, 0}).size(), model.features.size() / 2);
}

TEST(ModelBuilder, FailsWithTooFewFeaturesAndLeavesTheModelAlone) {
  std::mt19937 data_rng(5);
  const Scene scene = make_scene(12, data_rng);  // 12 + 6 nose = 18 keepable < 20
  std::mt19937 rng(1);
  FaceModel model;
  model.init_frame = -7;
  ModelBuildReport report;
  const Status s = build_face_model(make_rig(), scene.candidates, 3, {}, rng, &model, &report);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("need at least 20"), std::string::npos) << s.message();
  EXPECT_EQ(model.init_frame, -7);
  EXPECT_TRUE(model.features.empty());
  EXPECT_EQ(report.n_kept, 18);

  ModelBuilderOptions fewer;
  fewer.min_features = 15;
  std::mt19937 rng2(1);
  EXPECT_TRUE(build_face_model(make_rig(), scene.candidates, 3, fewer, rng2, &model).ok());
  EXPECT_EQ(model.features.size(), 18u);
}

TEST(ModelBuilder, DistanceRangeIsConfigurable) {
  std::mt19937 data_rng(8);
  const Scene scene = make_scene(30, data_rng);
  ModelBuilderOptions opt;
  opt.max_axis_distance_mm = 95;  // now the nose (100-108 mm) is cut as well
  std::mt19937 rng(2);
  FaceModel model;
  ModelBuildReport report;
  ASSERT_TRUE(build_face_model(make_rig(), scene.candidates, 0, opt, rng, &model, &report).ok());
  for (size_t i = 0; i < scene.kind.size(); ++i) {
    if (scene.kind[i] == kNose) {
      EXPECT_EQ(report.fate[i], CandidateFate::kAxisDistance);
    }
  }
  EXPECT_EQ(report.n_kept, 30);
}

TEST(ModelBuilder, RejectsBadPatchesAndOptions) {
  std::mt19937 data_rng(3);
  Scene scene = make_scene(25, data_rng);
  scene.candidates[3].left_patch = cv::Mat(kPatch, kPatch - 2, CV_8UC1, cv::Scalar(0));
  std::mt19937 rng(1);
  FaceModel model;
  Status s = build_face_model(make_rig(), scene.candidates, 0, {}, rng, &model);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("candidate 3 left_patch"), std::string::npos) << s.message();

  scene.candidates[3].left_patch = cv::Mat(kPatch + 2, kPatch + 2, CV_8UC1, cv::Scalar(0));
  s = build_face_model(make_rig(), scene.candidates, 0, {}, rng, &model);
  EXPECT_NE(s.message().find("candidate 3 left_patch"), std::string::npos) << s.message();

  scene.candidates[3].left_patch = cv::Mat(kPatch, kPatch, CV_32FC1, cv::Scalar(0));
  EXPECT_FALSE(build_face_model(make_rig(), scene.candidates, 0, {}, rng, &model).ok());

  ModelBuilderOptions bad;
  bad.min_axis_distance_mm = 130;
  EXPECT_FALSE(bad.Check().ok());
  bad = {};
  bad.cylinder.sample_size = 2;
  EXPECT_FALSE(bad.Check().ok());
  bad = {};
  bad.occlusion_half_range_deg = 0;
  EXPECT_FALSE(bad.Check().ok());
  EXPECT_TRUE(ModelBuilderOptions{}.Check().ok());
}

}  // namespace
}  // namespace gazeflow
