// Mesh construction helpers.
#include "host/sim/mesh.h"

#include <cmath>

namespace gazeflow {

void Mesh::append(const Mesh& o) {
  const int base = static_cast<int>(pos.size());
  pos.insert(pos.end(), o.pos.begin(), o.pos.end());
  normal.insert(normal.end(), o.normal.begin(), o.normal.end());
  uv.insert(uv.end(), o.uv.begin(), o.uv.end());
  for (const auto& t : o.tris) tris.emplace_back(t[0] + base, t[1] + base, t[2] + base);
}

void Mesh::compute_normals() {
  std::vector<cv::Vec3d> acc(pos.size(), cv::Vec3d(0, 0, 0));
  for (const auto& t : tris) {
    const cv::Vec3d a(pos[t[0]]), b(pos[t[1]]), c(pos[t[2]]);
    const cv::Vec3d n = (b - a).cross(c - a);  // length = 2 * area: area weighting
    for (int k = 0; k < 3; ++k) acc[t[k]] += n;
  }
  normal.resize(pos.size());
  for (size_t i = 0; i < pos.size(); ++i) {
    const double l = cv::norm(acc[i]);
    normal[i] = l > 0 ? cv::Vec3f(acc[i] / l) : cv::Vec3f(0, 0, -1);
  }
}

void Mesh::bounds(cv::Vec3f* center, float* radius) const {
  cv::Vec3f lo(1e30f, 1e30f, 1e30f), hi(-1e30f, -1e30f, -1e30f);
  for (const auto& p : pos)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  *center = (lo + hi) * 0.5f;
  float r = 0;
  for (const auto& p : pos) r = std::max(r, static_cast<float>(cv::norm(p - *center)));
  *radius = r;
}

cv::Vec3d grid_direction(double theta, double phi) {
  return {std::cos(phi) * std::sin(theta), std::sin(phi), -std::cos(phi) * std::cos(theta)};
}

std::vector<double> linspace_step(double a, double b, double step) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a) / step - 1e-9)));
  std::vector<double> v(n + 1);
  for (int i = 0; i <= n; ++i) v[i] = a + (b - a) * i / n;
  return v;
}

Mesh make_grid_mesh(const std::vector<double>& thetas, const std::vector<double>& phis,
                    const std::function<cv::Vec3d(double, double)>& point, int tex_w,
                    int tex_h) {
  Mesh m;
  const int nt = static_cast<int>(thetas.size()), np = static_cast<int>(phis.size());
  const double t0 = thetas.front(), t1 = thetas.back(), p0 = phis.front(), p1 = phis.back();
  for (int j = 0; j < np; ++j)
    for (int i = 0; i < nt; ++i) {
      m.pos.emplace_back(point(thetas[i], phis[j]));
      m.uv.emplace_back(static_cast<float>((thetas[i] - t0) / (t1 - t0) * tex_w),
                        static_cast<float>((phis[j] - p0) / (p1 - p0) * tex_h));
    }
  // Seen from outside, +theta goes towards +x (right) and +phi towards +y (down) on the front;
  // (i,j) -> (i+1,j) -> (i,j+1) is then clockwise in a y-down view, so wind the other way.
  for (int j = 0; j + 1 < np; ++j)
    for (int i = 0; i + 1 < nt; ++i) {
      const int a = j * nt + i, b = a + 1, c = a + nt, d = c + 1;
      if (j > 0) m.tris.emplace_back(a, c, b);           // skip degenerate pole triangles
      if (j + 2 < np) m.tris.emplace_back(b, c, d);
    }
  m.compute_normals();
  return m;
}

Mesh make_superellipsoid(const cv::Vec3d& center, const cv::Vec3d& s, double n, int n_theta,
                         int n_phi, int tex_w, int tex_h) {
  std::vector<double> th(n_theta + 1), ph(n_phi + 1);
  for (int i = 0; i <= n_theta; ++i) th[i] = -M_PI + 2 * M_PI * i / n_theta;
  for (int j = 0; j <= n_phi; ++j) ph[j] = -M_PI / 2 + M_PI * j / n_phi;
  auto point = [&](double t, double p) {
    const cv::Vec3d d = grid_direction(t, p);
    const double f = std::pow(std::pow(std::abs(d[0] / s[0]), n) +
                                  std::pow(std::abs(d[1] / s[1]), n) +
                                  std::pow(std::abs(d[2] / s[2]), n),
                              -1.0 / n);
    return center + f * d;
  };
  return make_grid_mesh(th, ph, point, tex_w, tex_h);
}

}  // namespace gazeflow
