// The rotation reference survives a long loss (docs/pipeline.md "Keeping the rotation
// reference across long losses", docs/soak.md): once a loss outlasts
// rebuild_after, the old model is first searched for where the face detector sees the face
// again, and found there, instead of the first frontal detection building a new model (a
// new reference) over it.
#include "tests/e2e/e2e_session.h"

#include <cmath>

#include "engine/geometry/rotation.h"

namespace gazeflow::e2e {
namespace {

struct Reentry {
  E2eRun run;
  int poses_after = 0;      // tracked frames after the dropout
  double mean_err_deg = 0;  // their rotation error in the first model's frame
};

// The driving scenario with both cameras black over frames [30, 60) (1 s; REALISM.md:
// illuminator or camera dropouts), rebuild_after = 20 frames, tracked to frame 120.
Reentry dropout_longer_than_rebuild_after(int old_model_tries) {
  SimOptions so;
  so.scenario = "driving";
  so.seconds = 30;
  TrackerOptions o;
  o.state.rebuild_after = 20;
  o.state.old_model_tries = old_model_tries;
  constexpr int kBlack0 = 30, kBlack1 = 60;
  Reentry r;
  r.run = run_frames(so, 0, 120, o, [](StereoFrame* f) {
    if (f->index >= kBlack0 && f->index < kBlack1) {
      f->left.setTo(0);
      f->right.setTo(0);
    }
  });
  const E2eRun& run = r.run;
  EXPECT_EQ(run.stats.init_frame, 0);
  if (run.stats.init_frame != 0) return r;
  const TruthRow& t0 = run.truth[0];
  const cv::Matx33d R_init = rotation_from_ypr({t0.yaw_deg, t0.pitch_deg, t0.roll_deg});
  double sum = 0;
  for (size_t i = kBlack1; i < run.poses.size(); ++i) {
    const PoseRow& p = run.poses[i];
    const TruthRow& t = run.truth[i];
    if (!p.success) continue;
    const cv::Matx33d R_true = rotation_from_ypr({t.yaw_deg, t.pitch_deg, t.roll_deg}) * R_init.t();
    sum += rotation_angle_deg(rotation_from_ypr({p.yaw_deg, p.pitch_deg, p.roll_deg}), R_true);
    ++r.poses_after;
  }
  r.mean_err_deg = r.poses_after ? sum / r.poses_after : std::nan("");
  return r;
}

TEST(RotationReference, KeptAcrossALossLongerThanRebuildAfter) {
  const Reentry r = dropout_longer_than_rebuild_after(TrackingStateOptions{}.old_model_tries);
  EXPECT_EQ(r.run.stats.models_built, 1);
  EXPECT_EQ(r.run.stats.losses, 1);
  EXPECT_GE(r.run.stats.reacquired_at_detection, 1);
  EXPECT_GE(r.poses_after, 55);  // of 60 frames
  EXPECT_LT(r.mean_err_deg, 2.0);
}

// Without the detector-seeded search (old_model_tries = 0: the behaviour before it) the first
// frontal detection after the dropout builds a new model over the old one: the case above is
// one the seeded search changes.
TEST(RotationReference, RebuiltWithoutTheSeededSearch) {
  const Reentry r = dropout_longer_than_rebuild_after(0);
  EXPECT_EQ(r.run.stats.models_built, 2);
  EXPECT_EQ(r.run.stats.reacquired_at_detection, 0);
}

}  // namespace
}  // namespace gazeflow::e2e
