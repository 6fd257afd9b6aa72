// Facial expressions on the head mesh (talking, smiling, raised brows): smooth, compactly
// supported vertex displacements laid out on the face (face_layout.h); the skull has weight 0.
#pragma once
#include <vector>

#include <opencv2/core.hpp>

#include "host/sim/mesh.h"

namespace gazeflow {

// Expression parameters, nominally in [0, 1]; SimOptions::expressions scales them (up to 2,
// which exaggerates beyond the nominal range).
struct Expression {
  double jaw_open = 0;    // jaw rotated about the hinge in front of the ears
  double smile = 0;       // mouth corners up and out, cheeks up
  double brow_raise = 0;  // brows and lower forehead up, fading out below the hairline
  bool neutral() const { return jaw_open == 0 && smile == 0 && brow_raise == 0; }
};

// Displacements at parameter 1, mm.
constexpr double kJawOpenChinMm = 12;  // the chin landmark, down and back
constexpr double kSmileCornerMm = 5;   // the mouth corners, up and outwards
constexpr double kSmileCheekMm = 2.5;  // the cheek centres, up
constexpr double kBrowRaiseMm = 6;     // the brows and the lower forehead, up

class ExpressionRig {
 public:
  // Precomputes the weights of every vertex of `neutral` (head frame: x right, y down, the face
  // towards -z). Vertices outside every region get no entry: they never move.
  explicit ExpressionRig(const Mesh& neutral);

  // Writes the mesh under expression `e` into `out`, which must be a copy of the neutral mesh
  // or an earlier output of this rig: only the moving vertices' positions and the normals of
  // their one-ring are rewritten. uv and triangles stay, so the texture moves with the skin.
  void apply(const Expression& e, Mesh* out) const;

  // How many vertices move under some expression; every other vertex has weight 0 exactly.
  size_t moving_vertices() const { return moving_.size(); }

 private:
  struct Moving {
    int index;
    cv::Vec3f pos;    // neutral position
    float jaw;        // weight of the jaw rotation
    cv::Vec3f smile;  // displacement at smile = 1, tangent to the surface
    cv::Vec3f brow;   // displacement at brow_raise = 1, tangent to the surface
  };
  double jaw_rad_ = 0;  // jaw rotation at jaw_open = 1
  std::vector<Moving> moving_;
  // Triangles touching a moving vertex, as slots into ring_; ring_ holds their vertices, and
  // ring_fixed_ each ring vertex's area-weighted normal sum over the triangles that never move.
  std::vector<cv::Vec3i> tri_slots_;
  std::vector<int> ring_;
  std::vector<cv::Vec3d> ring_fixed_;
};

}  // namespace gazeflow
