// Triangle meshes of the simulator's objects: positions, normals and texture coordinates in
// the object's frame, triangles wound counter-clockwise seen from outside.
#pragma once
#include <functional>
#include <vector>

#include <opencv2/core.hpp>

namespace gazeflow {

struct Mesh {
  std::vector<cv::Vec3f> pos;     // mm, object frame
  std::vector<cv::Vec3f> normal;  // unit, object frame
  std::vector<cv::Vec2f> uv;      // texel coordinates in the object's albedo texture
  std::vector<cv::Vec3i> tris;

  void append(const Mesh& other);
  // Recomputes vertex normals as area-weighted face normals.
  void compute_normals();
  // Bounding sphere (centre, radius) in the object frame.
  void bounds(cv::Vec3f* center, float* radius) const;
};

// A closed (theta, phi) grid: theta in [-pi, pi] around y (0 = towards -z), phi in
// [-pi/2, pi/2] (negative = -y, up), point(theta, phi) gives the surface; uv spans
// [0, tex_w] x [0, tex_h]. thetas/phis are the grid lines, increasing.
Mesh make_grid_mesh(const std::vector<double>& thetas, const std::vector<double>& phis,
                    const std::function<cv::Vec3d(double theta, double phi)>& point, int tex_w,
                    int tex_h);
// Direction of (theta, phi): (cos phi sin theta, sin phi, -cos phi cos theta).
cv::Vec3d grid_direction(double theta, double phi);
// Evenly spaced values in [a, b] with about `step` spacing (both ends included).
std::vector<double> linspace_step(double a, double b, double step);
// An ellipsoid with semi-axes (a, b, c) centred at `center`, superquadric exponent `n` (2 =
// ellipsoid, larger = boxier), with a tex_w x tex_h texture.
Mesh make_superellipsoid(const cv::Vec3d& center, const cv::Vec3d& semi_axes, double n,
                         int n_theta, int n_phi, int tex_w, int tex_h);

}  // namespace gazeflow
