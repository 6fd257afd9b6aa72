// Affine warping of a stored feature texture to the view of the current frame (thesis
// §5.1.1, eq. 5.1-5.5: T_i -> P_i,t), from the feature's local surface plane.
#pragma once
#include <opencv2/core.hpp>

#include "engine/geometry/projection.h"
#include "engine/geometry/stereo_rig.h"
#include "engine/pose/pose.h"

namespace gazeflow {

// The local linear map A (2x2) taking pixel offsets around the feature in the destination
// view to offsets in the source texture (the inverse warp W of eq. 5.3, without the
// translation, which the correlation search supplies). The surface around X is the plane
// through X with normal n (model frame); three points of it, X and X + s*u, X + s*v, play
// the role of the thesis' three model points in eq. 5.5. False for a degenerate view.
bool texture_warp(const StereoRig& rig, const cv::Vec3d& X_model, const cv::Vec3d& n_model,
                  Camera src_camera, const Pose& src_right_from_model, Camera dst_camera,
                  const Pose& dst_right_from_model, cv::Matx22d* A);

// dst(x') = src(c + A (x' - c)), c the patch centre, bilinear, borders replicated.
void warp_texture(const cv::Mat& src, const cv::Matx22d& A, cv::Mat* dst);

// |A - I| (max abs entry): how far from identity a warp is.
double warp_strength(const cv::Matx22d& A);

}  // namespace gazeflow
