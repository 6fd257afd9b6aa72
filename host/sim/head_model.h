// The 3D head: a superellipsoid skull carrying a facial relief heightfield (brow ridge, eye
// sockets, nose with alae, cheekbones, lips, chin), eyeballs, ears and a hair layer, as one
// star-shaped (theta, phi) triangle mesh; plus its albedo atlas baked from the face photo
// (frontal projection) blended into procedural skin and hair; and the expression rig that
// deforms the mesh (expression.h). Head frame: origin at the head centre, x right (camera
// view), y down, the face looking towards -z (docs/formats.md).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "host/sim/expression.h"
#include "host/sim/face_photo.h"
#include "host/sim/mesh.h"

namespace gazeflow {

struct HeadLandmark {
  std::string name;  // e.g. nose_tip, eye_right_outer (the subject's own right/left)
  cv::Vec3d point;   // head frame, mm, on the surface
};

class HeadModel {
 public:
  // `photo` null: the procedural face (fallback when the photo is absent).
  explicit HeadModel(const FacePhoto* photo);

  const Mesh& mesh() const { return mesh_; }  // neutral expression
  // Deforms mesh() by an expression (talking, smiling, raised brows).
  const ExpressionRig& expressions() const { return *expressions_; }
  const cv::Mat& albedo() const { return albedo_; }  // CV_32F atlas over (theta, phi)
  bool photo_textured() const { return photo_textured_; }

  // Eyeball centres, side -1 = the subject's right eye (at -x), +1 = left eye (+x).
  cv::Vec3d eyeball_center(int side) const { return side < 0 ? eye_r_ : eye_l_; }
  // Gaze origin: between the eyeball centres (§6.1.5 e_off).
  cv::Vec3d gaze_origin() const { return (eye_r_ + eye_l_) * 0.5; }
  const std::vector<HeadLandmark>& landmarks() const { return landmarks_; }
  // HeadLandmark by name; false when unknown.
  bool landmark(const std::string& name, cv::Vec3d* point) const;

  // The analytic surface along grid direction (theta, phi), and the frontal surface point
  // whose (x, y) is given (the face, seen along z).
  cv::Vec3d surface_point(double theta, double phi) const;
  cv::Vec3d front_point(double x, double y) const;

  // One head per photo path ("" = procedural), built once per process and shared.
  static std::shared_ptr<const HeadModel> shared(const std::string& photo_path,
                                                 const FacePhoto* photo);

 private:
  double radius(const cv::Vec3d& dir, bool with_eyes) const;
  double hair_weight(double theta, const cv::Vec3d& p) const;
  double ear_bump(double theta, double phi, double* concha) const;
  void bake_albedo(const FacePhoto* photo);

  Mesh mesh_;
  std::unique_ptr<ExpressionRig> expressions_;
  cv::Mat albedo_;
  bool photo_textured_ = false;
  cv::Vec3d eye_r_, eye_l_;
  std::vector<HeadLandmark> landmarks_;
};

}  // namespace gazeflow
