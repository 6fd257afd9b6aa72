// Software z-buffer rasteriser producing a visibility buffer (object, triangle, perspective-
// correct barycentrics, depth) over a region of one camera; shading happens afterwards, once
// per visible pixel. Vertices are projected with the camera's distortion model, so the
// rendered images obey exactly the intrinsics written to rig.yml.
#pragma once
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "host/sim/mesh.h"
#include "host/sim/sim_rig.h"

namespace gazeflow {

// Object ids in the visibility buffer.
enum SimObject : uint8_t { kObjNone = 0, kObjStatic = 1, kObjHead = 2, kObjHand = 3 };

struct VisBuffer {
  cv::Rect roi;                // image region covered; index = (y - roi.y) * roi.width + x - roi.x
  std::vector<float> depth;    // camera z in mm (+inf where empty)
  std::vector<int32_t> tri;    // triangle index within its object's mesh, -1 where empty
  std::vector<uint8_t> object; // SimObject
  std::vector<float> w1, w2;   // perspective-correct barycentric weights of the tri's v1, v2

  void reset(const cv::Rect& r);
  int index(int x, int y) const { return (y - roi.y) * roi.width + (x - roi.x); }
};

// Screen-space vertices of one mesh in one camera, kept for the shading pass.
struct ProjectedMesh {
  std::vector<cv::Vec2f> px;
  std::vector<float> inv_z;  // 1 / camera depth; 0 marks a vertex behind the near plane
};

// Projects `mesh` (object frame) into `cam`, object pose cam_from_object = (R, t).
void project_mesh(const Mesh& mesh, const cv::Matx33d& R, const cv::Vec3d& t,
                  const SimCamera& cam, ProjectedMesh* out);

// Rasterises the front-facing triangles into `vis` with a depth test. Returns how many
// pixels it took over from object `watch` (occlusion bookkeeping), 0 if watch == kObjNone.
int rasterize(const Mesh& mesh, const ProjectedMesh& proj, SimObject id, VisBuffer* vis,
              SimObject watch = kObjNone);

// Image-space bounding box of a sphere (object-frame centre and radius) under pose (R, t),
// padded by `margin` px and clipped to the image; empty when behind the camera or outside.
cv::Rect sphere_bbox(const cv::Vec3d& center_cam, double radius, const SimCamera& cam,
                     int margin);

}  // namespace gazeflow
