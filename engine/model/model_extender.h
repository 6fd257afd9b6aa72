// Model extension with new feature points (§5.4.1): when too few model features are tracked
// in a camera, new ones are detected on the newly exposed side of the face with the
// initialisation's detector (grid Harris) and matcher (multisize stereo along the epipolar
// band), filtered by face shape and size, and added in model coordinates through the
// current pose, with their own occlusion limits (the model's half range around their own
// azimuth), provenance and keyframe.
//
//   ModelExtender ext(rig, options, stereo);
//   ext.reset(model);                                   // a new model
//   if (ext.wants_extension(pose, inliers, reproj_px))
//     ext.extend(frame, pose, kernel, &model, &report);  // then upload report.new_ids
#pragma once
#include <span>
#include <vector>

#include "base/status.h"
#include "engine/geometry/stereo_rig.h"
#include "engine/match/stereo_matcher.h"
#include "engine/model/face_model.h"
#include "engine/pipeline/stereo_frame.h"
#include "engine/pose/pose.h"
#include "kernels/ncc.h"

namespace gazeflow {

struct ModelExtensionOptions {
  bool enabled = true;
  // §5.4.1: extend when the features tracked as inliers in a camera fall below this. The
  // thesis says "usually 10"; measured on yaw sweeps (docs/pipeline.md), 10 extends so late
  // that the pose the new points inherit is already off, and the head is lost on the side
  // the left camera sees obliquely; 30 extends while ~30 features still hold the pose.
  int min_tracked = 30;
  // ... and only from a pose whose inliers reproject within this (px, mean): new points
  // inherit the pose's error (§5.4.1). The RANSAC confidence is not used: it also counts the
  // outliers, which are many exactly when features run out.
  double max_pose_reproj_px = 2.0;
  // ... seen from at least min_view_step_deg away from the creation view and from every
  // earlier extension's view (one extension per newly exposed side, not one per frame).
  double min_view_step_deg = 10;
  // The initialisation's detector over the search region (§4.1.1).
  int grid_cells = 6;
  int corners_per_cell = 5;
  // Corners this close (px) to the projection of a feature the model already has are not
  // new: the region left is the newly exposed side.
  double min_corner_separation_px = 14;
  // The search region: the model cylinder's surface facing the right camera within this
  // view angle (deg), over the model's height range widened by height_margin_mm.
  double max_view_angle_deg = 75;
  double height_margin_mm = 15;
  // Face shape and size (§4.2.1): new points lie this far from the model axis (mm), like the
  // creation filter, reproject within max_reprojection_px and are at least
  // min_point_separation_mm from every model point.
  double min_axis_distance_mm = 50;
  double max_axis_distance_mm = 120;
  double max_reprojection_px = 2.0;
  double min_point_separation_mm = 4;
  int max_new_features = 40;  // per extension (the best-correlating ones)
  // The model's bound: past it, the extension features that duplicate others' surface points
  // leave (engine/track/feature_usage.h), so that an hour of turns cannot grow the model, its
  // textures and BA without limit. 300 is about 1.5x what the ±90° yaw sweep builds (204);
  // the soak's hour of turns, bends and re-entries grew past 500 unbounded (docs/soak.md).
  int max_features = 300;
  // Warp each right texture to the left camera's view of the model cylinder before the
  // stereo search (the two cameras see the turned side foreshortened differently).
  bool warp_stereo = true;

  Status Check() const;
};

// What one extension did, for summary.json and the tests.
struct ExtensionReport {
  int corners = 0;       // detected in the search region
  int matched = 0;       // accepted by the stereo matcher
  int rejected_shape = 0;  // triangulated but off the face (axis distance, height, facing)
  std::vector<int> new_ids;  // the features added
  int keyframe = -1;     // the keyframe holding their observations
};

// The stereo matcher's sizes, threshold, multisize rule and the texture side.
struct StereoSettings {
  std::vector<int> sizes{25, 61, 91};
  float threshold = 0.5f;
  int texture_side = 61;
  // A head seen at 40-90 deg is a slanted surface with depth edges (nose, cheek and ear
  // against the background), where the 91 px patch locks onto another surface: the sizes'
  // peaks must agree (engine/match/multisize_rule.h).
  MultisizeRule rule = MultisizeRule::kConsistent;
};

class ModelExtender {
 public:
  ModelExtender(const StereoRig& rig, const ModelExtensionOptions& options,
                const StereoSettings& stereo);

  // A new model: its creation view is the first covered view.
  void reset(const FaceModel& model);
  // The §5.4.1 trigger, after a tracked frame: tracked_inliers[c] features of camera c.
  bool wants_extension(const Pose& right_from_model, const int tracked_inliers[2],
                       double mean_reproj_px) const;
  // Detects, matches, filters and adds new features seen at `right_from_model` in `frame`;
  // they get a keyframe of their own (both pixels of each). A Status error is a kernel
  // failure; finding nothing new is a report with no ids.
  Status extend(const StereoFrame& frame, const Pose& right_from_model, NccKernel& kernel,
                FaceModel* model, ExtensionReport* report);

  // Features that left the model: a view whose features have all left may be extended from
  // again. Returns the keyframes of those views (ExtensionReport::keyframe), for the caller
  // to remove: nothing of the view is left to refine.
  std::vector<int> forget(std::span<const int> feature_ids);

  int extensions() const { return extensions_; }
  int views() const { return static_cast<int>(views_.size()); }  // creation + kept extensions

 private:
  struct View {
    cv::Matx33d R;          // the rotation of the creation or of an extension
    std::vector<int> ids;   // the features it added that are still in the model
    int keyframe = -1;      // the keyframe holding their first observations; -1: added none
  };
  StereoRig rig_;
  ModelExtensionOptions options_;
  StereoSettings stereo_;
  std::vector<View> views_;
  int extensions_ = 0;
};

}  // namespace gazeflow
