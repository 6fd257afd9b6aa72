// Shading of a visibility buffer: near-IR point sources beside the cameras with 1/d^2
// fall-off (§1.5: pulsed IR illuminators synchronised with the cameras), a directional
// ambient source (sunlight through a window, oncoming headlights), Blinn-Phong highlights,
// and the head's eyes: rotating eyeballs with iris, pupil and corneal glint behind eyelids.
#pragma once
#include <vector>

#include <opencv2/core.hpp>

#include "host/sim/eye_appearance.h"

#include "host/sim/mesh.h"
#include "host/sim/rasterizer.h"

namespace gazeflow {

struct Lights {
  std::vector<cv::Vec3d> ir_pos;  // right camera frame, mm
  double ir = 1;                  // radiance scale of each source at 750 mm
  cv::Vec3d sun_dir{0, 0, -1};    // unit, from the surface towards the source
  double sun = 0;
  double ambient = 0.02;
};

struct EyeState {
  cv::Matx33d head_from_eye = cv::Matx33d::eye();  // eye-in-head rotation
  double open = 1;
  EyeAppearance look;
  cv::Vec3d center[2];  // eyeball centres (head frame), subject's right (-x) then left
};

struct ShadeObject {
  const Mesh* mesh = nullptr;
  const cv::Mat* albedo = nullptr;
  cv::Matx33d R = cv::Matx33d::eye();  // right_from_object
  cv::Vec3d t{0, 0, 0};
  float specular = 0.03f, shininess = 20.f;
  const EyeState* eyes = nullptr;              // the head only
  const std::vector<cv::Vec3d>* markers = nullptr;  // object-frame points drawn as discs
  double marker_radius = 2.5;
  float marker_radiance = 1.f;
};

// Shades vis (whose pixels carry object ids indexing `objects`, null = not shaded) seen from
// a camera centred at cam_center (right frame). Pixels without a shaded object copy
// `background` (full image, CV_32F). out: CV_32F of vis.roi's size.
void shade(const VisBuffer& vis, const std::vector<const ShadeObject*>& objects,
           const Lights& lights, const cv::Vec3d& cam_center, const cv::Mat& background,
           cv::Mat* out);

// Bilinear texture lookup at texel coordinates (u, v), clamped to the texture.
float sample_texture(const cv::Mat& tex, float u, float v);

}  // namespace gazeflow
