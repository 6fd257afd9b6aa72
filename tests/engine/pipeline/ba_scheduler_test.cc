// BaScheduler (§5.4.2): keyframes by minimum pose change, jobs applied at a frame fixed by
// frame count whoever runs them, extension points corrected around the held creation
// points, and the stop once the model stops changing (restarted by an extension).
#include "engine/pipeline/ba_scheduler.h"

#include <thread>

#include <gtest/gtest.h>

#include "engine/geometry/rotation.h"
#include "tests/engine/ba/ba_scene.h"

namespace gazeflow {
namespace {

using testing::BaScene;

// The scene as a face model: points within 45 deg of the front are the creation model
// (exact), the others extension points (perturbed by the scene); keyframe 0 is creation.
FaceModel scene_model(const BaScene& s) {
  FaceModel m;
  m.centre_in_cam = s.true_keyframes[0].right_from_model.t;
  for (size_t i = 0; i < s.problem.points.size(); ++i) {
    Feature f;
    const bool front = std::abs(m.azimuth_deg(s.true_points[i].X_model)) <= 45;
    f.position = front ? s.true_points[i].X_model : s.problem.points[i].X_model;
    f.provenance.origin = front ? FeatureOrigin::kInitialModel : FeatureOrigin::kExtension;
    f.azimuth_deg = m.azimuth_deg(f.position);
    f.limits = m.occlusion_limits(f.position);
    m.add_feature(f);  // ids 0.. in scene order
  }
  for (const BaKeyframe& k : s.problem.keyframes) {
    Keyframe key;
    key.right_from_model = k.right_from_model;
    m.add_keyframe(key);
  }
  for (const BaObservation& o : s.problem.observations)
    m.keyframes[o.keyframe_id].observations.push_back(
        {o.point_id - testing::kFirstPointId, o.camera, o.pixel});
  return m;
}

double rms_extension_error(const FaceModel& m, const BaScene& s) {
  double sum = 0;
  int n = 0;
  for (const Feature& f : m.features) {
    if (f.provenance.origin != FeatureOrigin::kExtension) continue;
    sum += std::pow(cv::norm(f.position - s.true_points[f.id].X_model), 2);
    ++n;
  }
  return std::sqrt(sum / n);
}

StereoPoseResult good_pose(const Pose& p, int inliers = 40, double reproj = 0.4) {
  StereoPoseResult r;
  r.success = r.used_right = r.used_left = true;
  r.right_from_model = p;
  r.num_inliers = inliers;
  r.mean_reproj_px = reproj;
  return r;
}

std::unique_ptr<BaScheduler> scheduler(BaScheduleOptions o = {}) {
  std::unique_ptr<BaScheduler> s;
  EXPECT_TRUE(BaScheduler::Create(testing::converged_test_rig(true), o, &s).ok());
  return s;
}

TEST(BaScheduler, KeyframesByMinimumPoseChangeFromGoodPosesOnly) {
  FaceModel m;
  m.centre_in_cam = {0, 0, 750};
  Keyframe k0;
  k0.right_from_model = m.initial_pose();
  m.add_keyframe(k0);
  auto ba = scheduler();
  const TrackedFeatures none;
  for (int f = 1; f <= 5; ++f) {
    const double yaw[] = {0, 2, 5, 7, 12, 14};
    ba->after_frame(f, none, good_pose({rotation_from_ypr({yaw[f], 0, 0}), m.centre_in_cam}), -1, &m);
  }
  ASSERT_EQ(m.keyframes.size(), 3u);  // creation, 7 (>= 6 from 0), 14 (>= 6 from 7)
  EXPECT_EQ(m.keyframes[1].frame, 3);
  EXPECT_EQ(m.keyframes[2].frame, 5);
  // A new view, but a poor pose: no keyframe.
  ba->after_frame(6, none, good_pose({rotation_from_ypr({25, 0, 0}), m.centre_in_cam}, 40, 2.0), -1, &m);
  ba->after_frame(7, none, good_pose({rotation_from_ypr({25, 0, 0}), m.centre_in_cam}, 8), -1, &m);
  EXPECT_EQ(m.keyframes.size(), 3u);
}

TEST(BaScheduler, AppliesTheJobAtAFixedFrameAndCorrectsTheExtensionPoints) {
  testing::BaSceneOptions so;
  so.rotation_perturbation_min_deg = so.rotation_perturbation_max_deg = 1.0;
  const BaScene scene = testing::make_ba_scene(so);
  FaceModel m = scene_model(scene);
  const FaceModel before = m;
  const double err_before = rms_extension_error(m, scene);
  auto ba = scheduler();
  // An extension at frame 40 (its keyframe: the last one) submits a job.
  ba->after_frame(40, {}, good_pose(m.keyframes.back().right_from_model), m.keyframes.back().id, &m);
  std::shared_ptr<BackgroundJob> job = ba->take_job();
  ASSERT_TRUE(job);
  EXPECT_FALSE(ba->take_job());  // handed over once
  bool applied = true;
  ASSERT_TRUE(ba->apply_due(44, &m, &applied).ok());
  EXPECT_FALSE(applied);  // due at 40 + apply_after_frames = 45
  EXPECT_EQ(m.features[30].position, before.features[30].position);
  ASSERT_TRUE(ba->apply_due(45, &m, &applied).ok());
  EXPECT_TRUE(applied);  // nobody ran it: the scheduler did
  EXPECT_TRUE(job->done());
  EXPECT_EQ(ba->stats().runs, 1);
  const double err_after = rms_extension_error(m, scene);
  std::printf("extension points: %.2f mm -> %.2f mm RMS\n", err_before, err_after);
  EXPECT_GT(err_before, 1.5);
  EXPECT_LT(err_after, 0.5);
  // The creation points and keyframe (the gauge) do not move.
  for (size_t i = 0; i < m.features.size(); ++i)
    if (m.features[i].provenance.origin == FeatureOrigin::kInitialModel)
      EXPECT_EQ(m.features[i].position, before.features[i].position);
  EXPECT_EQ(m.keyframes[0].right_from_model.R, before.keyframes[0].right_from_model.R);
  EXPECT_EQ(m.keyframes[0].right_from_model.t, before.keyframes[0].right_from_model.t);
}

TEST(BaScheduler, WhoeverRunsTheJobTheModelIsTheSame) {
  const BaScene scene = testing::make_ba_scene({});
  FaceModel inline_model = scene_model(scene), threaded_model = inline_model;
  auto a = scheduler(), b = scheduler();
  a->after_frame(10, {}, good_pose(inline_model.keyframes.back().right_from_model),
                 inline_model.keyframes.back().id, &inline_model);
  b->after_frame(10, {}, good_pose(threaded_model.keyframes.back().right_from_model),
                 threaded_model.keyframes.back().id, &threaded_model);
  std::shared_ptr<BackgroundJob> job = b->take_job();
  std::thread worker([job] { job->run(); });  // a graph node, say
  bool applied;
  ASSERT_TRUE(a->apply_due(15, &inline_model, &applied).ok());
  ASSERT_TRUE(b->apply_due(15, &threaded_model, &applied).ok());  // waits for the worker
  worker.join();
  for (size_t i = 0; i < inline_model.features.size(); ++i)
    EXPECT_EQ(inline_model.features[i].position, threaded_model.features[i].position) << i;
}

TEST(BaScheduler, LiveModeAppliesWhenDoneAndNotBefore) {
  const BaScene scene = testing::make_ba_scene({});
  FaceModel m = scene_model(scene);
  BaScheduleOptions o;
  o.apply_when_ready = true;
  auto ba = scheduler(o);
  ba->after_frame(10, {}, good_pose(m.keyframes.back().right_from_model), m.keyframes.back().id, &m);
  std::shared_ptr<BackgroundJob> job = ba->take_job();
  bool applied = true;
  ASSERT_TRUE(ba->apply_due(100, &m, &applied).ok());
  EXPECT_FALSE(applied);  // not run yet, and live mode never waits
  job->run();
  ASSERT_TRUE(ba->apply_due(11, &m, &applied).ok());
  EXPECT_TRUE(applied);
}

TEST(BaScheduler, StopsOnceTheModelStopsChangingAndAnExtensionRestartsIt) {
  const BaScene scene = testing::make_ba_scene({});
  FaceModel m = scene_model(scene);
  BaScheduleOptions o;
  o.stop_correction_mm = 0.05;
  o.quiet_runs_to_stop = 2;
  auto ba = scheduler(o);
  const int last = m.keyframes.back().id;
  int frame = 10;
  bool applied;
  // The extension's run moves the model; then new views bring keyframes (without new
  // observations here) whose runs move it no more.
  ba->after_frame(frame, {}, good_pose(m.keyframes.back().right_from_model), last, &m);
  frame += o.apply_after_frames;
  ASSERT_TRUE(ba->apply_due(frame, &m, &applied).ok());
  ASSERT_TRUE(applied);
  EXPECT_GT(ba->stats().last_correction_mm, o.stop_correction_mm);
  for (int view = 0; view < 4 && !ba->stats().stopped; ++view) {
    ba->after_frame(frame, {},
                    good_pose({rotation_from_ypr({70.0 + 8 * view, 0, 0}), m.centre_in_cam}), -1, &m);
    frame += o.apply_after_frames;
    ASSERT_TRUE(ba->apply_due(frame, &m, &applied).ok());
    ASSERT_TRUE(applied) << view;
  }
  EXPECT_TRUE(ba->stats().stopped);
  EXPECT_EQ(ba->stats().runs, 3);  // one that moved the model, then two quiet ones
  // Stopped: a new view makes no job; an extension does.
  ba->after_frame(frame, {}, good_pose({rotation_from_ypr({-80, 0, 0}), m.centre_in_cam}), -1, &m);
  EXPECT_FALSE(ba->take_job());
  ba->after_frame(frame + 1, {}, good_pose(m.keyframes.back().right_from_model), last, &m);
  EXPECT_TRUE(ba->take_job());
  EXPECT_FALSE(ba->stats().stopped);
}

TEST(BaScheduler, OptionsCheck) {
  EXPECT_TRUE(BaScheduleOptions{}.Check().ok());
  BaScheduleOptions o;
  o.apply_after_frames = 0;
  EXPECT_NE(o.Check().message().find("apply_after_frames"), std::string::npos);
}

}  // namespace
}  // namespace gazeflow
