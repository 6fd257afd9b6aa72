// The frontal face photograph mapped onto the head: skimage's astronaut.png (a public-domain
// portrait of Eileen Collins) turned into a near-infrared-like grey albedo, aligned to the
// head frame by the eye centres, with the eye openings inpainted as closed-lid skin.
#pragma once
#include <string>

#include <opencv2/core.hpp>

#include "base/status.h"

namespace gazeflow {

struct FacePhoto {
  cv::Mat albedo;  // CV_32F in [0, 1]; inside the eye openings: inpainted lid skin
  cv::Mat mask;    // CV_32F in [0, 1]: where the photo shows face or hair (soft edge)
  cv::Vec2d origin_px{0, 0};       // photo pixel of head-frame (0, kEyeY)
  cv::Vec2d ax_px{1, 0}, ay_px{0, 1};  // photo pixels per head-frame mm along x and y
  double skin = 0.6;   // mean albedo of the cheeks
  double hair = 0.3;   // mean albedo of the hair

  // Photo albedo and mask at head-frame (x, y) mm; mask 0 outside the photo.
  float sample(double x_mm, double y_mm, float* mask_out) const;
};

// Path of astronaut.png in the installed python3-skimage, or "" when not installed.
std::string find_face_photo();

// Loads and prepares a portrait photo. The alignment (eye centres, face region) is measured
// for astronaut.png; other portraits need their eyes at the same relative place.
Status load_face_photo(const std::string& path, FacePhoto* photo);

}  // namespace gazeflow
