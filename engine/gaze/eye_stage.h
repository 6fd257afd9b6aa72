// The per-session gaze stage (chapter 6, Fig. 6.3): eyes located and triangulated at model
// creation and stored as non-tracking landmarks (§6.1.1), tracked with the two smaller
// multisize sizes in the same NCC batch as the face features (§6.1.2), pupils fitted on
// hat-transformed patches whose projections run on the kernel layer, all eyes of a frame
// in one batch (§6.1.3), openness, eye direction (eq. 6.6-6.12), gaze ray (eq. 6.13-6.15),
// the online ocular radius (§6.1.5) and the zone (eq. 6.16) with the head-only fallback.
#pragma once
#include <memory>
#include <span>
#include <vector>

#include "base/status.h"
#include "engine/gaze/eye_locator.h"
#include "engine/gaze/gaze_options.h"
#include "engine/gaze/gaze_result.h"
#include "engine/gaze/lid_closure.h"
#include "engine/gaze/value_histogram.h"
#include "engine/gaze/ocular_calibration.h"
#include "engine/geometry/stereo_rig.h"
#include "engine/model/face_model.h"
#include "engine/pipeline/stereo_frame.h"
#include "engine/pose/pose.h"
#include "kernels/ncc.h"
#include "kernels/projections.h"

namespace gazeflow {

// Describes one eye NCC job of a frame.
struct EyeSlot {
  int eye = 0;  // 0 = subject's right, 1 = left
  Camera camera = Camera::kRight;
};

class EyeStage {
 public:
  static Status Create(const StereoRig& rig, const GazeOptions& options,
                       std::unique_ptr<EyeStage>* out);

  // After a model creation from `frame`: finds the eyes in both images, stores them in the
  // model as landmarks and loads their textures (replacing the previous model's). An eye
  // not found in both images is left out; with none, measure() reports no gaze.
  Status init(const StereoFrame& frame, FaceModel* model, NccKernel& ncc,
              ProjectionKernel& projections);
  // Eyes located on the current model.
  int eyes() const;

  // NCC jobs for the eyes around the predicted pose (job images {0: right, 1: left}).
  void add_jobs(const Pose& predicted, int search_radius_px, std::vector<NccJob>* jobs,
                std::vector<EyeSlot>* slots) const;

  // The frame's gaze from its tracked pose and the eye jobs' results.
  Status measure(const StereoFrame& frame, const Pose& right_from_model,
                 std::span<const EyeSlot> slots, std::span<const NccResult> results,
                 ProjectionKernel& projections, GazeResult* out);

  Status release(NccKernel& ncc);
  const OcularCalibration& ocular() const { return ocular_; }

 private:
  EyeStage(const StereoRig& rig, const GazeOptions& options);
  struct Eye {
    bool present = false;
    cv::Vec3d pupil{0, 0, 0};             // X_e, model frame (§6.1.1)
    double aperture_mm = 0;               // corner to corner
    int texture[2] = {-1, -1};            // atlas ids, per camera
  };
  // Aperture in pixels of camera `cam` at a right-frame eye position.
  double aperture_px(const Eye& e, Camera cam, const cv::Vec3d& X) const;
  // Expected iris radius in pixels of camera `cam` at a right-frame eye position.
  double iris_px(Camera cam, const cv::Vec3d& X) const;
  bool sees(Camera cam, const cv::Vec3d& X, const cv::Vec3d& rest_dir) const;
  void head_only(const Pose& pose, GazeResult* out) const;

  StereoRig rig_;
  GazeOptions options_;
  std::unique_ptr<EyeLocator> locator_;
  OcularCalibration ocular_;
  Eye eye_[2];
  // Each eye's learned open and shut lid apertures; kept across model re-creations (the
  // driver is the same).
  LidClosure lid_closure_[2];
  // Each eye's lower lid margin below its head-fixed point, in iris radii, where measured.
  ValueHistogram lower_lid_[2];
  cv::Vec3d v0_{0, 0, -1};      // V0, model frame
  bool has_last_ = false;
  cv::Vec3d last_dir_model_{0, 0, -1};  // last measured eye direction, model frame
  double last_time_s_ = 0;               // ... and when
};

}  // namespace gazeflow
