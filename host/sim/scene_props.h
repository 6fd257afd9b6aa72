// The other objects of the scene: the static cabin around the driver (seat back, headrest,
// torso, neck, rear wall) and the occluding hand, each a mesh with a baked albedo texture.
#pragma once
#include <functional>
#include <vector>

#include <opencv2/core.hpp>

#include "host/sim/mesh.h"

namespace gazeflow {

struct Prop {
  Mesh mesh;
  cv::Mat albedo;        // CV_32F texture addressed by mesh.uv
  float specular = 0.02f;
  float shininess = 12.f;
};

// Superquadric with a texture baked from albedo(point) at each texel's surface point.
Prop make_blob(const cv::Vec3d& center, const cv::Vec3d& semi_axes, double exponent,
               int n_theta, int n_phi, int tex_w, int tex_h,
               const std::function<double(const cv::Vec3d&)>& albedo);

// Static cabin for a driver whose head centre is at `head` (right camera frame, mm).
std::vector<Prop> make_cabin_props(const cv::Vec3d& head);

// Hand and forearm in the hand frame: palm centre at the origin, fingers towards -y, the
// back of the hand facing -z (towards the cameras), the forearm going down (+y).
Prop make_hand_prop();

}  // namespace gazeflow
