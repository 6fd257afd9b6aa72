// Model extension (§5.4.1) on a rendered head turn: the new points lie on the head surface
// seen at the turn (about 1 mm from the simulator's geometry), on the newly exposed side,
// with their own provenance, occlusion limits, textures and keyframe.
#include "engine/model/model_extender.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "engine/pipeline/face_detector.h"
#include "engine/pipeline/model_initialiser.h"
#include "engine/pipeline/tracker_options.h"
#include "host/sim/simulator.h"

namespace gazeflow {
namespace {

struct Turn {
  std::unique_ptr<Simulator> sim;
  FaceModel model;
  StereoFrame frame;
  Pose pose;  // true right_from_model at the turn
};

// The model built at frame 0 of the yaw sweep and the true pose at `turn_frame`.
Turn make_turn(int turn_frame, NccKernel& kernel) {
  Turn t;
  SimOptions so;
  so.scenario = "yaw_sweep";
  EXPECT_TRUE(Simulator::Create(so, &t.sim).ok());
  const TrackerOptions to;
  std::unique_ptr<FaceDetector> detector;
  EXPECT_TRUE(FaceDetector::Create(to.face_cascade, to.detect_downscale, &detector).ok());
  StereoFrame f0;
  TruthRow truth0, truth;
  t.sim->render(0, &f0.left, &f0.right, &truth0);
  std::mt19937 rng(1);
  InitOutcome outcome;
  EXPECT_TRUE(initialise_model(t.sim->rig(), to, *detector, f0, kernel, rng, &t.model, &outcome).ok());
  EXPECT_EQ(outcome, InitOutcome::kOk);
  t.frame.index = turn_frame;
  t.sim->render(turn_frame, &t.frame.left, &t.frame.right, &truth);
  // X_cam(t) = R_rel (X_model + m_o - t0) + t(t): the model frame is the creation camera
  // frame moved to m_o.
  const cv::Matx33d R0 = rotation_from_ypr({truth0.yaw_deg, truth0.pitch_deg, truth0.roll_deg});
  const cv::Matx33d R = rotation_from_ypr({truth.yaw_deg, truth.pitch_deg, truth.roll_deg}) * R0.t();
  const cv::Vec3d t0(truth0.tx_mm, truth0.ty_mm, truth0.tz_mm), tt(truth.tx_mm, truth.ty_mm, truth.tz_mm);
  t.pose = {R, R * (t.model.centre_in_cam - t0) + tt};
  return t;
}

// The tracker's extender for the turn's model.
ModelExtender default_extender(const Turn& t) {
  const TrackerOptions to;
  ModelExtender ext(t.sim->rig(), to.extension,
                    {to.extension_stereo_sizes, to.stereo_threshold, 61});
  ext.reset(t.model);
  return ext;
}

TEST(ModelExtender, NewPointsLieOnTheExposedSideAboutAMillimetreFromTheSurface) {
  auto kernel = make_ncc_kernel_cpu();
  Turn t = make_turn(90, *kernel);  // yaw ~61 deg
  ASSERT_FALSE(t.model.features.empty());
  const size_t before = t.model.features.size();
  ModelExtender ext = default_extender(t);
  ExtensionReport report;
  ASSERT_TRUE(ext.extend(t.frame, t.pose, *kernel, &t.model, &report).ok());
  std::printf("corners %d matched %d rejected by shape %d added %zu\n", report.corners,
              report.matched, report.rejected_shape, report.new_ids.size());
  ASSERT_GE(report.new_ids.size(), 15u);
  EXPECT_EQ(t.model.features.size(), before + report.new_ids.size());
  ASSERT_GE(report.keyframe, 0);
  const Keyframe& key = t.model.keyframes.back();
  EXPECT_EQ(key.id, report.keyframe);
  EXPECT_EQ(key.observations.size(), 2 * report.new_ids.size());
  double max_creation_azimuth = -180;
  for (const Feature& f : t.model.features)
    if (f.provenance.origin == FeatureOrigin::kInitialModel)
      max_creation_azimuth = std::max(max_creation_azimuth, f.azimuth_deg);
  std::vector<double> err;
  int beyond = 0;
  for (const Observation& o : key.observations) {
    if (o.camera != Camera::kRight) continue;
    const Feature* f = t.model.find_feature(o.feature_id);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->provenance.origin, FeatureOrigin::kExtension);
    EXPECT_EQ(f->provenance.frame, 90);
    EXPECT_EQ(f->provenance.keyframe, report.keyframe);
    EXPECT_NEAR(f->limits.min_yaw_deg, f->azimuth_deg - 60, 1e-9);
    ASSERT_EQ(f->cluster.size(), 2u);
    EXPECT_EQ(f->cluster[0].right_from_model.R, t.pose.R);
    beyond += f->azimuth_deg > max_creation_azimuth - 10;
    // The true surface where the new point projects, bilinear between the pixel centres.
    const cv::Vec3d X = t.pose.apply(f->position);
    cv::Point2d px;
    ASSERT_TRUE(project(t.sim->rig(), Camera::kRight, X, &px));
    const int x0 = static_cast<int>(std::floor(px.x)), y0 = static_cast<int>(std::floor(px.y));
    const double fx = px.x - x0, fy = px.y - y0;
    cv::Vec3d surface(0, 0, 0);
    bool on_head = true;
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        cv::Vec3d s;
        SimObject object;
        on_head &= t.sim->point_at(SimCam::kRight, x0 + dx, y0 + dy, &s, &object) &&
                   object == kObjHead;
        surface += (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy) * s;
      }
    err.push_back(on_head ? cv::norm(X - surface) : 1e3);  // off the head: a false point
  }
  std::sort(err.begin(), err.end());
  const double median = err[err.size() / 2], p80 = err[err.size() * 8 / 10];
  std::printf("distance to the true surface: median %.2f mm, 80%% %.2f mm, max %.2f mm\n", median,
              p80, err.back());
  // Measured 1.01 / 1.78 / 3.6 mm: a side seen 61-76 deg obliquely by the two cameras, with
  // the simulator's specular skin, triangulates about half as well as the frontal creation
  // pair (whose points the simulator tests put within 0.42 mm). Every point is on the head.
  EXPECT_LT(median, 1.2);
  EXPECT_LT(p80, 2.5);
  EXPECT_LT(err.back(), 10.0);
  // Most new points extend the model beyond what creation covered.
  EXPECT_GE(beyond, static_cast<int>(report.new_ids.size()) / 2);
}

TEST(ModelExtender, TriggersOnFewTrackedFeaturesOnceAView) {
  const StereoRig rig;
  ModelExtensionOptions o;
  o.min_tracked = 30;
  o.min_view_step_deg = 10;
  ModelExtender ext(rig, o, {});
  FaceModel m;
  ext.reset(m);
  const Pose turned{rotation_from_ypr({50, 0, 0}), {0, 0, 750}};
  const int many[2] = {40, 35}, few[2] = {40, 25};
  EXPECT_FALSE(ext.wants_extension(turned, many, 0.5));
  EXPECT_TRUE(ext.wants_extension(turned, few, 0.5));
  EXPECT_FALSE(ext.wants_extension(turned, few, 2.5));  // the pose is not good enough
  EXPECT_FALSE(ext.wants_extension(m.initial_pose(), few, 0.5));  // the creation view
  o.enabled = false;
  EXPECT_FALSE(ModelExtender(rig, o, {}).wants_extension(turned, few, 0.5));
}

TEST(ModelExtender, AViewWhoseFeaturesAllLeftMayBeExtendedAgain) {
  auto kernel = make_ncc_kernel_cpu();
  Turn t = make_turn(90, *kernel);
  ModelExtender ext = default_extender(t);
  ExtensionReport report;
  ASSERT_TRUE(ext.extend(t.frame, t.pose, *kernel, &t.model, &report).ok());
  ASSERT_GE(report.new_ids.size(), 2u);
  EXPECT_EQ(ext.extensions(), 1);
  EXPECT_EQ(ext.views(), 2);
  const int few[2] = {5, 5};
  EXPECT_FALSE(ext.wants_extension(t.pose, few, 0.5));  // extended from this view already
  const std::vector<int> all = report.new_ids;
  const std::vector<int> but_one(all.begin() + 1, all.end());
  EXPECT_TRUE(ext.forget(but_one).empty());
  EXPECT_FALSE(ext.wants_extension(t.pose, few, 0.5));  // one of its features is left
  EXPECT_EQ(ext.forget(std::vector<int>{all[0]}), (std::vector<int>{report.keyframe}));
  EXPECT_EQ(ext.views(), 1);
  EXPECT_TRUE(ext.wants_extension(t.pose, few, 0.5));
  EXPECT_EQ(ext.extensions(), 1);  // a count of extensions made, not of views kept
  // The creation view is never forgotten.
  EXPECT_TRUE(ext.forget(std::vector<int>{0, 1, 2}).empty());
  EXPECT_FALSE(ext.wants_extension(t.model.initial_pose(), few, 0.5));
}

}  // namespace
}  // namespace gazeflow
