// Bundle adjustment (§5.4.2, eq. 5.20-5.21) on synthetic faces with known answers: recovery of
// poses and points under pixel noise, the gauge, robustness to gross outliers, determinism,
// validation errors, and the reported figures against the actual changes.
#include "engine/ba/bundle_adjuster.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>

#include "engine/geometry/rotation.h"
#include "tests/engine/ba/ba_scene.h"

namespace gazeflow {
namespace {

using testing::ba_errors;
using testing::BaErrors;
using testing::BaScene;
using testing::BaSceneOptions;
using testing::make_ba_scene;

std::unique_ptr<BundleAdjuster> adjuster(const BaOptions& options = {}) {
  std::unique_ptr<BundleAdjuster> ba;
  const Status s = make_ceres_bundle_adjuster(options, &ba);
  EXPECT_TRUE(s.ok()) << s.message();
  return ba;
}

BaResult solve_ok(const BaProblem& problem, const BaOptions& options = {}) {
  BaResult r;
  const Status s = adjuster(options)->solve(problem, &r);
  EXPECT_TRUE(s.ok()) << s.message();
  return r;
}

void record(const std::string& prefix, const BaErrors& e) {
  ::testing::Test::RecordProperty(prefix + "_max_rotation_deg", std::to_string(e.max_rotation_deg));
  ::testing::Test::RecordProperty(prefix + "_max_translation_mm",
                                  std::to_string(e.max_translation_mm));
  ::testing::Test::RecordProperty(prefix + "_max_point_mm", std::to_string(e.max_point_mm));
  ::testing::Test::RecordProperty(prefix + "_rms_point_mm", std::to_string(e.rms_point_mm));
  std::printf(
      "%s: rotation max %.4f rms %.4f deg, translation max %.4f mm, point max %.4f rms %.4f mm\n",
      prefix.c_str(), e.max_rotation_deg, e.rms_rotation_deg, e.max_translation_mm, e.max_point_mm,
      e.rms_point_mm);
}

// Scenes per accuracy test: the floors must hold for each, not for one lucky seed.
constexpr int kSeeds = 10;

BaErrors worst(const BaErrors& a, const BaErrors& b) {
  return {std::max(a.max_rotation_deg, b.max_rotation_deg),
          std::max(a.rms_rotation_deg, b.rms_rotation_deg),
          std::max(a.max_translation_mm, b.max_translation_mm),
          std::max(a.max_point_mm, b.max_point_mm), std::max(a.rms_point_mm, b.rms_point_mm)};
}

// Errors after BA on each of kSeeds scenes; points counted from min_point_observations.
std::vector<BaErrors> errors_after_ba(BaSceneOptions scene_options, const BaOptions& options,
                                      int min_point_observations = 0) {
  std::vector<BaErrors> out;
  for (uint32_t seed = 1; seed <= kSeeds; ++seed) {
    scene_options.seed = seed;
    const BaScene s = make_ba_scene(scene_options);
    const BaResult r = solve_ok(s.problem, options);
    EXPECT_NE(r.termination, BaTermination::kFailed) << "seed " << seed << ": " << r.message;
    out.push_back(ba_errors(s, r.points, r.keyframes, min_point_observations));
  }
  return out;
}

BaErrors worst_of(const std::vector<BaErrors>& all) {
  BaErrors w;
  for (const BaErrors& e : all) w = worst(w, e);
  return w;
}

// Accuracy floors, ~1.5x the worst of kSeeds scenes as measured (in brackets). The clean figures
// sit at the information limit: bundle_adjuster_ml_bound_test.cc shows the errors match the
// first-order covariance (per-keyframe rotation sigma 0.077 deg at 0.2 px), so a max over 140
// keyframes of ~0.13 deg is what 0.2 px allows, not solver slack.
constexpr double kCleanMaxRotationDeg = 0.2;     // [0.130]
constexpr double kCleanMaxTranslationMm = 0.45;  // [0.283]
constexpr double kCleanMaxPointMm = 1.8;         // [1.192] a point seen in 3 images only
constexpr double kCleanRmsPointMm = 0.33;        // [0.217]
// With outliers, point figures count points seen in at least this many images (see the test).
constexpr int kRedundantObservations = 6;
constexpr double kHuberMaxRotationDeg = 0.41;   // [0.275] Huber still gives a 20 px outlier
constexpr double kHuberMaxPointMm = 1.9;        // [1.270]   the pull of a 1 px residual
constexpr double kHuberRmsPointMm = 0.34;       // [0.227]
constexpr double kCauchyMaxRotationDeg = 0.23;  // [0.151] Cauchy all but ignores it
constexpr double kCauchyMaxPointMm = 0.94;      // [0.625]
constexpr double kCauchyRmsPointMm = 0.26;      // [0.174]
// Plain least squares on the same data, every scene, is worse than this [min over scenes: 1.63
// deg, 1.37 mm]: over twice the robust floors above.
constexpr double kLeastSquaresMinRotationDeg = 1.0;
constexpr double kLeastSquaresMinRmsPointMm = 0.9;

uint64_t bits(double v) { return std::bit_cast<uint64_t>(v); }

bool same_bits(const Pose& a, const Pose& b) {
  for (int i = 0; i < 9; ++i)
    if (bits(a.R.val[i]) != bits(b.R.val[i])) return false;
  for (int i = 0; i < 3; ++i)
    if (bits(a.t[i]) != bits(b.t[i])) return false;
  return true;
}

TEST(BundleAdjusterCeres, SceneHasTheIntendedShape) {
  const BaScene s = make_ba_scene({});
  EXPECT_EQ(s.problem.points.size(), 80u);
  EXPECT_EQ(s.problem.keyframes.size(), 15u);
  // Every point observed in at least two images, none in all of them (occlusion is modelled).
  std::vector<int> count(s.problem.points.size(), 0);
  for (const BaObservation& o : s.problem.observations)
    ++count[o.point_id - testing::kFirstPointId];
  for (int c : count) {
    EXPECT_GE(c, 2);
    EXPECT_LT(c, 2 * 15);
  }
  std::printf("observations: %zu\n", s.problem.observations.size());
  RecordProperty("observations", static_cast<int>(s.problem.observations.size()));
}

// Without pixel noise the minimum is the truth: the undistort-once residual is exact at zero
// residual even with lens distortion, so BA must land on it to solver precision.
TEST(BundleAdjusterCeres, RecoversExactSceneWithoutNoise) {
  BaSceneOptions o;
  o.noise_px = 0;
  const BaScene s = make_ba_scene(o);
  const BaResult r = solve_ok(s.problem);
  EXPECT_EQ(r.termination, BaTermination::kConverged) << r.message;
  EXPECT_GT(r.initial_rms_px, 5.0);
  EXPECT_LT(r.final_rms_px, 1e-6);
  const BaErrors e = ba_errors(s, r.points, r.keyframes);
  EXPECT_LT(e.max_rotation_deg, 1e-6);
  EXPECT_LT(e.max_point_mm, 1e-5);
  EXPECT_LT(e.max_translation_mm, 1e-5);
}

// 0.2 px noise, poses 1-3 deg / 5 mm off, points 1.5 mm per coordinate off. The floors are ~1.5x
// the worst of kSeeds scenes as measured (docs/bundle_adjustment.md); a triangulation-limited point
// seen in three images only (depth sigma ~ z^2 / (f b) * 0.2 px ~ 0.4 mm) sets the point maximum.
TEST(BundleAdjusterCeres, RecoversPosesAndPointsUnderPixelNoise) {
  const BaScene s = make_ba_scene({});
  const BaErrors before = ba_errors(s, s.problem.points, s.problem.keyframes);
  const BaResult r = solve_ok(s.problem);
  ASSERT_EQ(r.termination, BaTermination::kConverged) << r.message;
  record("seed1_before", before);
  record("seed1_after", ba_errors(s, r.points, r.keyframes));
  std::printf("seed 1: rms %.4f -> %.4f px, %d iterations\n", r.initial_rms_px, r.final_rms_px,
              r.iterations);
  for (char c : r.point_optimised) EXPECT_EQ(c, 1);
  EXPECT_GT(before.max_rotation_deg, 1.0);
  EXPECT_GT(before.rms_point_mm, 2.0);
  // The final RMS is the noise level: 0.2 px per coordinate, 0.28 px per distance, less the
  // degrees of freedom BA absorbs.
  EXPECT_LT(r.final_rms_px, 0.2 * std::sqrt(2.0));
  EXPECT_GT(r.final_rms_px, 0.2 * std::sqrt(2.0) * 0.85);

  const BaErrors e = worst_of(errors_after_ba({}, {}));
  record("worst", e);
  EXPECT_LT(e.max_rotation_deg, kCleanMaxRotationDeg);
  EXPECT_LT(e.max_translation_mm, kCleanMaxTranslationMm);
  EXPECT_LT(e.max_point_mm, kCleanMaxPointMm);
  EXPECT_LT(e.rms_point_mm, kCleanRmsPointMm);
}

TEST(BundleAdjusterCeres, FixedKeyframeAndFixedPointsAreBitForBitUnchanged) {
  BaScene s = make_ba_scene({});
  s.problem.points[7].fixed = true;
  s.problem.points[7].X_model = s.true_points[7].X_model;
  const BaResult r = solve_ok(s.problem);
  ASSERT_NE(r.termination, BaTermination::kFailed);
  ASSERT_TRUE(s.problem.keyframes[0].fixed);
  EXPECT_TRUE(same_bits(r.keyframes[0].right_from_model, s.problem.keyframes[0].right_from_model));
  EXPECT_EQ(r.keyframe_optimised[0], 0);
  for (int c = 0; c < 3; ++c)
    EXPECT_EQ(bits(r.points[7].X_model[c]), bits(s.problem.points[7].X_model[c]));
  EXPECT_EQ(r.point_optimised[7], 0);
  // The others moved.
  EXPECT_FALSE(same_bits(r.keyframes[1].right_from_model, s.problem.keyframes[1].right_from_model));
  EXPECT_EQ(r.keyframe_optimised[1], 1);
}

TEST(BundleAdjusterCeres, TwoRunsAreBitIdentical) {
  const BaScene s = make_ba_scene({.noise_px = 0.2, .outlier_ratio = 0.05});
  const BaResult a = solve_ok(s.problem);
  std::unique_ptr<BundleAdjuster> ba = adjuster();
  BaResult b, c;
  ASSERT_TRUE(ba->solve(s.problem, &b).ok());
  ASSERT_TRUE(ba->solve(s.problem, &c).ok());  // the same instance twice
  for (const BaResult* other : {&b, &c}) {
    ASSERT_EQ(a.points.size(), other->points.size());
    for (size_t i = 0; i < a.points.size(); ++i)
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(bits(a.points[i].X_model[k]), bits(other->points[i].X_model[k]));
    for (size_t k = 0; k < a.keyframes.size(); ++k)
      EXPECT_TRUE(same_bits(a.keyframes[k].right_from_model, other->keyframes[k].right_from_model));
    for (size_t j = 0; j < a.residual_px.size(); ++j)
      EXPECT_EQ(bits(a.residual_px[j]), bits(other->residual_px[j]));
    EXPECT_EQ(bits(a.final_rms_px), bits(other->final_rms_px));
    EXPECT_EQ(a.iterations, other->iterations);
  }
}

// 5 % of the observations 20 px off. Points seen in fewer than kRedundantObservations images are
// left out of the point figures: with 3 observations a 20 px mismatch is absorbed by moving the
// point (up to ~40 mm along the short baseline), whatever the loss. Over the others and all poses
// the robust losses stay near the clean accuracy (floors ~1.5x the measured worst of kSeeds
// scenes); plain least squares is pulled off by far more.
TEST(BundleAdjusterCeres, RobustLossResistsGrossOutliersAndLeastSquaresDoesNot) {
  BaSceneOptions scene;
  scene.outlier_ratio = 0.05;
  struct Case {
    BaLoss loss;
    const char* name;
    double max_rotation_deg, max_point_mm, rms_point_mm;
  };
  for (const Case& c :
       {Case{BaLoss::kHuber, "huber", kHuberMaxRotationDeg, kHuberMaxPointMm, kHuberRmsPointMm},
        Case{BaLoss::kCauchy, "cauchy", kCauchyMaxRotationDeg, kCauchyMaxPointMm,
             kCauchyRmsPointMm}}) {
    BaOptions o;
    o.loss = c.loss;
    const BaErrors e = worst_of(errors_after_ba(scene, o, kRedundantObservations));
    record(c.name, e);
    EXPECT_LT(e.max_rotation_deg, c.max_rotation_deg) << c.name;
    EXPECT_LT(e.max_point_mm, c.max_point_mm) << c.name;
    EXPECT_LT(e.rms_point_mm, c.rms_point_mm) << c.name;
  }
  BaOptions plain;
  plain.loss = BaLoss::kTrivial;
  const std::vector<BaErrors> spoiled = errors_after_ba(scene, plain, kRedundantObservations);
  record("least_squares_worst", worst_of(spoiled));
  for (size_t k = 0; k < spoiled.size(); ++k) {  // every scene, not just the worst
    std::printf("least squares seed %zu: rotation max %.3f deg, point rms %.3f mm\n", k + 1,
                spoiled[k].max_rotation_deg, spoiled[k].rms_point_mm);
    EXPECT_GT(spoiled[k].max_rotation_deg, kLeastSquaresMinRotationDeg) << "seed " << k + 1;
    EXPECT_GT(spoiled[k].rms_point_mm, kLeastSquaresMinRmsPointMm) << "seed " << k + 1;
  }

  // On one scene: the final residuals separate the outliers of the redundant points, all 20 px
  // ones above 10 px and none of the others.
  scene.seed = 1;
  const BaScene s = make_ba_scene(scene);
  int n_out = 0;
  for (char c : s.outlier) n_out += c;
  ASSERT_GT(n_out, 50);
  const BaResult r = solve_ok(s.problem);
  const std::vector<int> n_obs = testing::observations_per_point(s);
  for (size_t j = 0; j < s.outlier.size(); ++j) {
    if (n_obs[s.problem.observations[j].point_id - testing::kFirstPointId] < kRedundantObservations)
      continue;
    EXPECT_EQ(r.residual_px[j] > 10.0, s.outlier[j] == 1)
        << "observation " << j << ": " << r.residual_px[j] << " px";
  }
}

// The figures a caller acts on (stop rule, outlier flags) against the changes measured here.
TEST(BundleAdjusterCeres, ReportedCorrectionsAndRmsMatchTheActualChanges) {
  const BaScene s = make_ba_scene({.noise_px = 0.2, .outlier_ratio = 0.05});
  const BaResult r = solve_ok(s.problem);
  ASSERT_NE(r.termination, BaTermination::kFailed);
  ASSERT_EQ(r.residual_px.size(), s.problem.observations.size());
  double max_point = 0, max_rot = 0, max_t = 0;
  int max_id = -1;
  for (size_t i = 0; i < r.points.size(); ++i) {
    EXPECT_EQ(r.points[i].id, s.problem.points[i].id);
    const double d = cv::norm(r.points[i].X_model - s.problem.points[i].X_model);
    if (d > max_point) max_point = d, max_id = r.points[i].id;
  }
  for (size_t k = 0; k < r.keyframes.size(); ++k) {
    EXPECT_EQ(r.keyframes[k].id, s.problem.keyframes[k].id);
    const Pose& a = r.keyframes[k].right_from_model;
    const Pose& b = s.problem.keyframes[k].right_from_model;
    max_rot = std::max(max_rot, rotation_angle_deg(a.R, b.R));
    max_t = std::max(max_t, cv::norm(a.t - b.t));
  }
  EXPECT_DOUBLE_EQ(r.max_point_correction_mm, max_point);
  EXPECT_EQ(r.max_point_correction_id, max_id);
  EXPECT_NEAR(r.max_rotation_correction_deg, max_rot, 1e-9);
  EXPECT_DOUBLE_EQ(r.max_translation_correction_mm, max_t);
  // The corrections undo the perturbation: at least 1 deg and most of 5 mm.
  EXPECT_GT(r.max_rotation_correction_deg, 1.0);
  EXPECT_GT(r.max_translation_correction_mm, 3.0);

  auto rms = [&](const std::vector<BaPoint>& points, const std::vector<BaKeyframe>& keyframes,
                 std::vector<double>* per_obs) {
    double sum = 0;
    for (size_t j = 0; j < s.problem.observations.size(); ++j) {
      const BaObservation& o = s.problem.observations[j];
      cv::Point2d px;
      EXPECT_TRUE(project(s.problem.rig, o.camera,
                          keyframes[o.keyframe_id].right_from_model.apply(
                              points[o.point_id - testing::kFirstPointId].X_model),
                          &px));
      const double d = cv::norm(px - o.pixel);
      if (per_obs) per_obs->push_back(d);
      sum += d * d;
    }
    return std::sqrt(sum / s.problem.observations.size());
  };
  std::vector<double> per_obs;
  EXPECT_NEAR(r.initial_rms_px, rms(s.problem.points, s.problem.keyframes, nullptr), 1e-9);
  EXPECT_NEAR(r.final_rms_px, rms(r.points, r.keyframes, &per_obs), 1e-9);
  for (size_t j = 0; j < per_obs.size(); ++j) EXPECT_NEAR(r.residual_px[j], per_obs[j], 1e-9);
  EXPECT_EQ(r.num_observations_used, static_cast<int>(s.problem.observations.size()));
  EXPECT_LT(r.final_rms_px, r.initial_rms_px);

  // A second BA from the result barely moves: the stop signal of §5.4.2.
  BaProblem again = s.problem;
  again.points = r.points;
  again.keyframes = r.keyframes;
  const BaResult r2 = solve_ok(again);
  EXPECT_LT(r2.max_point_correction_mm, 1e-3);
  EXPECT_LT(r2.max_rotation_correction_deg, 1e-4);
  EXPECT_NEAR(r2.final_rms_px, r.final_rms_px, 1e-6);
}

// A free point seen once cannot be placed and is left out; a keyframe with too few used
// observations is held; neither affects the rest.
TEST(BundleAdjusterCeres, UnderObservedPointsAreLeftOutAndKeyframesHeld) {
  BaScene s = make_ba_scene({});
  // One new point seen once, one keyframe seeing only two points.
  const cv::Vec3d X_new(0, 90, -60);
  s.problem.points.push_back({999, X_new, false});
  cv::Point2d px;
  ASSERT_TRUE(project(s.problem.rig, Camera::kRight,
                      s.problem.keyframes[3].right_from_model.apply(X_new), &px));
  s.problem.observations.push_back({999, 3, Camera::kRight, px + cv::Point2d(3, 0)});
  Pose lonely = s.problem.keyframes[5].right_from_model;
  lonely.t += cv::Vec3d(2, 0, 0);
  s.problem.keyframes.push_back({77, lonely, false});
  for (int i : {0, 1}) {
    ASSERT_TRUE(
        project(s.problem.rig, Camera::kRight, lonely.apply(s.true_points[i].X_model), &px));
    s.problem.observations.push_back({s.true_points[i].id, 77, Camera::kRight, px});
  }
  const BaResult r = solve_ok(s.problem);
  ASSERT_NE(r.termination, BaTermination::kFailed);
  EXPECT_EQ(r.point_optimised.back(), 0);
  EXPECT_EQ(r.points.back().X_model, X_new);
  const size_t j_new = s.problem.observations.size() - 3;
  EXPECT_EQ(r.observation_used[j_new], 0);
  EXPECT_GT(r.residual_px[j_new], 2.0);  // still reported for outlier checks
  EXPECT_EQ(r.keyframe_optimised.back(), 0);
  EXPECT_TRUE(same_bits(r.keyframes.back().right_from_model, lonely));
  EXPECT_EQ(r.observation_used.back(), 1);  // a held keyframe's observations still count
  EXPECT_EQ(r.num_observations_used, static_cast<int>(s.problem.observations.size()) - 1);
  // min_observations_per_point = 1 brings the point in (its depth then rests on the damping;
  // only that it enters is checked).
  BaOptions o;
  o.min_observations_per_point = 1;
  const BaResult r1 = solve_ok(s.problem, o);
  EXPECT_EQ(r1.point_optimised.back(), 1);
  EXPECT_EQ(r1.observation_used[j_new], 1);
}

// Only points free (every keyframe fixed at the truth): triangulation by BA.
TEST(BundleAdjusterCeres, RefinesPointsAloneWhenEveryKeyframeIsFixed) {
  BaScene s = make_ba_scene({});
  for (size_t k = 0; k < s.problem.keyframes.size(); ++k) {
    s.problem.keyframes[k].right_from_model = s.true_keyframes[k].right_from_model;
    s.problem.keyframes[k].fixed = true;
  }
  const BaResult r = solve_ok(s.problem);
  ASSERT_EQ(r.termination, BaTermination::kConverged) << r.message;
  const BaErrors e = ba_errors(s, r.points, r.keyframes);
  record("points_only", e);
  EXPECT_EQ(e.max_rotation_deg, 0.0);
  EXPECT_LT(e.rms_point_mm, kCleanRmsPointMm);  // [0.204]
}

// Nothing free (every keyframe and point fixed): a valid, trivial problem; the inputs come back
// and the RMS is just evaluated.
TEST(BundleAdjusterCeres, NothingFreeReturnsTheInputs) {
  BaScene s = make_ba_scene({});
  for (BaKeyframe& k : s.problem.keyframes) k.fixed = true;
  for (BaPoint& p : s.problem.points) p.fixed = true;
  const BaResult r = solve_ok(s.problem);
  EXPECT_EQ(r.termination, BaTermination::kConverged) << r.message;
  for (size_t k = 0; k < r.keyframes.size(); ++k)
    EXPECT_TRUE(
        same_bits(r.keyframes[k].right_from_model, s.problem.keyframes[k].right_from_model));
  EXPECT_EQ(r.max_point_correction_mm, 0.0);
  EXPECT_EQ(r.max_point_correction_id, -1);
  EXPECT_EQ(r.final_rms_px, r.initial_rms_px);
  EXPECT_GT(r.initial_rms_px, 5.0);
}

TEST(BundleAdjusterCeres, SparseSchurMatchesDenseSchur) {
  const BaScene s = make_ba_scene({});
  BaOptions sparse;
  sparse.linear_solver = BaLinearSolver::kSparseSchur;
  const BaResult a = solve_ok(s.problem);
  const BaResult b = solve_ok(s.problem, sparse);
  ASSERT_EQ(b.termination, BaTermination::kConverged) << b.message;
  for (size_t i = 0; i < a.points.size(); ++i)
    EXPECT_LT(cv::norm(a.points[i].X_model - b.points[i].X_model), 1e-6);
}

TEST(BundleAdjusterCeres, MaxIterationsIsReported) {
  const BaScene s = make_ba_scene({});
  BaOptions o;
  o.max_iterations = 1;
  const BaResult r = solve_ok(s.problem, o);
  EXPECT_EQ(r.termination, BaTermination::kMaxIterations) << r.message;
  EXPECT_EQ(r.iterations, 1);
  EXPECT_LT(r.final_rms_px, r.initial_rms_px);
  EXPECT_FALSE(r.message.empty());
}

TEST(BundleAdjusterCeres, SolveWritesNothingToStderrOrStdout) {
  const BaScene s = make_ba_scene({.noise_px = 0.2, .outlier_ratio = 0.05});
  BaProblem points_only = s.problem;
  for (BaKeyframe& k : points_only.keyframes) k.fixed = true;
  BaProblem nothing_free = points_only;
  for (BaPoint& p : nothing_free.points) p.fixed = true;
  BaProblem bad = s.problem;
  bad.observations[0].keyframe_id = 12345;
  std::unique_ptr<BundleAdjuster> ba = adjuster();
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  BaResult r;
  const Status a = ba->solve(s.problem, &r);
  const Status b = ba->solve(points_only, &r);
  const Status c = ba->solve(bad, &r);
  const Status d = ba->solve(nothing_free, &r);
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(a.ok());
  EXPECT_TRUE(b.ok());
  EXPECT_FALSE(c.ok());
  EXPECT_TRUE(d.ok());
  EXPECT_EQ(err, "");
  EXPECT_EQ(out, "");
}

struct InvalidCase {
  const char* name;
  std::function<void(BaProblem*)> corrupt;
  const char* expected;  // substring of the error message
};

TEST(BundleAdjusterCeres, InvalidProblemsGiveAnErrorNamingTheProblem) {
  const BaScene scene = make_ba_scene({.num_points = 30, .num_keyframes = 4});
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<InvalidCase> cases = {
      {"unknown point", [](BaProblem* p) { p->observations[3].point_id = 4242; },
       "unknown point id 4242"},
      {"unknown keyframe", [](BaProblem* p) { p->observations[2].keyframe_id = 17; },
       "unknown keyframe id 17"},
      {"no observations", [](BaProblem* p) { p->observations.clear(); }, "no observations"},
      {"duplicate point", [](BaProblem* p) { p->points[1].id = p->points[0].id; },
       "duplicate point id 100"},
      {"duplicate keyframe", [](BaProblem* p) { p->keyframes[2].id = 1; },
       "duplicate keyframe id 1"},
      {"nan pixel", [](BaProblem* p) { p->observations[5].pixel.x = kNan; },
       "observation 5 (point 1"},
      {"nan point", [](BaProblem* p) { p->points[4].X_model[1] = kNan; },
       "point 104 has a non-finite X_model"},
      {"inf translation",
       [](BaProblem* p) {
         p->keyframes[1].right_from_model.t[2] = std::numeric_limits<double>::infinity();
       },
       "keyframe 1 has a non-finite translation"},
      {"not a rotation", [](BaProblem* p) { p->keyframes[2].right_from_model.R(0, 0) = 2; },
       "keyframe 2: right_from_model.R is not a rotation"},
      {"reflection", [](BaProblem* p) { p->keyframes[2].right_from_model.R = -cv::Matx33d::eye(); },
       "keyframe 2: right_from_model.R is not a rotation"},
      {"no fixed keyframe", [](BaProblem* p) { p->keyframes[0].fixed = false; },
       "no fixed keyframe"},
      {"bad camera", [](BaProblem* p) { p->observations[1].camera = static_cast<Camera>(7); },
       "observation 1 (point"},
      {"duplicate observation", [](BaProblem* p) { p->observations.push_back(p->observations[6]); },
       "duplicate of an earlier observation"},
      {"behind the camera", [](BaProblem* p) { p->keyframes[1].right_from_model.t[2] = -2000; },
       "not in front of the"},
      {"zero focal", [](BaProblem* p) { p->rig.left.K(0, 0) = 0; },
       "rig left camera needs positive focal"},
      {"nan distortion", [](BaProblem* p) { p->rig.right.D(0) = kNan; },
       "rig right camera has non-finite"},
      {"rig rotation", [](BaProblem* p) { p->rig.R = 2 * p->rig.R; }, "rig R is not a rotation"},
      {"undistortable pixel",
       [](BaProblem* p) {
         p->observations[0].pixel = {1e7, -1e7};
       },
       "cannot be undistorted"},
      {"nothing enters",
       [](BaProblem* p) {
         // Every point observed once: none can be placed.
         std::vector<BaObservation> keep;
         std::vector<char> seen(p->points.size(), 0);
         for (const BaObservation& o : p->observations)
           if (!seen[o.point_id - testing::kFirstPointId])
             seen[o.point_id - testing::kFirstPointId] = 1, keep.push_back(o);
         p->observations = keep;
       },
       "no observation enters the problem"},
  };
  std::unique_ptr<BundleAdjuster> ba = adjuster();
  for (const InvalidCase& c : cases) {
    BaProblem p = scene.problem;
    c.corrupt(&p);
    BaResult r;
    const Status s = ba->solve(p, &r);
    EXPECT_FALSE(s.ok()) << c.name;
    EXPECT_NE(s.message().find(c.expected), std::string::npos)
        << c.name << ": got \"" << s.message() << "\"";
  }
  EXPECT_FALSE(ba->solve(scene.problem, nullptr).ok());
}

TEST(BundleAdjusterCeres, InvalidOptionsAreRejectedAtCreation) {
  const std::vector<std::pair<std::function<void(BaOptions*)>, const char*>> cases = {
      {[](BaOptions* o) { o->loss_scale_px = 0; }, "loss_scale_px"},
      {[](BaOptions* o) { o->loss_scale_px = std::numeric_limits<double>::infinity(); },
       "loss_scale_px"},
      {[](BaOptions* o) { o->max_iterations = 0; }, "max_iterations"},
      {[](BaOptions* o) { o->function_tolerance = -1; }, "function_tolerance"},
      {[](BaOptions* o) { o->gradient_tolerance = std::numeric_limits<double>::quiet_NaN(); },
       "gradient_tolerance"},
      {[](BaOptions* o) { o->num_threads = 0; }, "num_threads"},
      {[](BaOptions* o) { o->min_observations_per_point = 0; }, "min_observations_per_point"},
      {[](BaOptions* o) { o->min_observations_per_keyframe = 0; }, "min_observations_per_keyframe"},
      {[](BaOptions* o) { o->loss = static_cast<BaLoss>(9); }, "loss"},
      {[](BaOptions* o) { o->linear_solver = static_cast<BaLinearSolver>(9); }, "linear_solver"},
  };
  for (const auto& [corrupt, expected] : cases) {
    BaOptions o;
    corrupt(&o);
    EXPECT_FALSE(o.Check().ok()) << expected;
    std::unique_ptr<BundleAdjuster> ba;
    const Status s = make_ceres_bundle_adjuster(o, &ba);
    EXPECT_FALSE(s.ok()) << expected;
    EXPECT_NE(s.message().find(expected), std::string::npos) << s.message();
    EXPECT_EQ(ba, nullptr);
  }
  BaOptions plain;
  plain.loss = BaLoss::kTrivial;
  plain.loss_scale_px = 0;  // unused without a robust loss
  EXPECT_TRUE(plain.Check().ok());
  EXPECT_TRUE(BaOptions{}.Check().ok());
}

}  // namespace
}  // namespace gazeflow
