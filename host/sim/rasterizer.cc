// Edge-function rasteriser with perspective-correct barycentrics.
#include "host/sim/rasterizer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gazeflow {

void VisBuffer::reset(const cv::Rect& r) {
  roi = r;
  const size_t n = static_cast<size_t>(std::max(0, r.area()));
  depth.assign(n, std::numeric_limits<float>::infinity());
  tri.assign(n, -1);
  object.assign(n, kObjNone);
  w1.assign(n, 0.f);
  w2.assign(n, 0.f);
}

void project_mesh(const Mesh& mesh, const cv::Matx33d& R, const cv::Vec3d& t,
                  const SimCamera& cam, ProjectedMesh* out) {
  const size_t n = mesh.pos.size();
  out->px.resize(n);
  out->inv_z.resize(n);
  const cv::Matx33f Rf(R);
  const cv::Vec3f tf(t);
  const bool dist = cam.distorted();
  for (size_t i = 0; i < n; ++i) {
    const cv::Vec3f X = Rf * mesh.pos[i] + tf;
    if (X[2] < 1.f) {
      out->inv_z[i] = 0.f;
      out->px[i] = cv::Vec2f(0, 0);
      continue;
    }
    out->inv_z[i] = 1.f / X[2];
    if (dist) {
      const cv::Point2d p = cam.project_cam(cv::Vec3d(X));
      out->px[i] = cv::Vec2f(static_cast<float>(p.x), static_cast<float>(p.y));
    } else {
      out->px[i] = cv::Vec2f(static_cast<float>(cam.fx * X[0] * out->inv_z[i] + cam.cx),
                             static_cast<float>(cam.fy * X[1] * out->inv_z[i] + cam.cy));
    }
  }
}

int rasterize(const Mesh& mesh, const ProjectedMesh& proj, SimObject id, VisBuffer* vis,
              SimObject watch) {
  const cv::Rect roi = vis->roi;
  if (roi.area() <= 0) return 0;
  const int x_lo = roi.x, y_lo = roi.y, x_hi = roi.x + roi.width - 1,
            y_hi = roi.y + roi.height - 1;
  int taken = 0;
  const int ntris = static_cast<int>(mesh.tris.size());
  for (int ti = 0; ti < ntris; ++ti) {
    const cv::Vec3i& tr = mesh.tris[ti];
    const float iza = proj.inv_z[tr[0]], izb = proj.inv_z[tr[1]], izc = proj.inv_z[tr[2]];
    if (iza == 0.f || izb == 0.f || izc == 0.f) continue;
    cv::Vec2f a = proj.px[tr[0]], b = proj.px[tr[1]], c = proj.px[tr[2]];
    // In a y-down image an outward-facing (counter-clockwise) triangle has negative area.
    const float area = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    if (!(area < 0.f)) continue;  // back-facing or degenerate
    // Swap b and c for a positive orientation; remember which weight is the mesh's v1/v2.
    std::swap(b, c);
    const float izB = izc, izC = izb;  // inverse depths at the swapped b, c
    const float inv_area = -1.f / area;
    const int minx = std::max(x_lo, static_cast<int>(std::ceil(std::min({a[0], b[0], c[0]}))));
    const int maxx = std::min(x_hi, static_cast<int>(std::floor(std::max({a[0], b[0], c[0]}))));
    const int miny = std::max(y_lo, static_cast<int>(std::ceil(std::min({a[1], b[1], c[1]}))));
    const int maxy = std::min(y_hi, static_cast<int>(std::floor(std::max({a[1], b[1], c[1]}))));
    if (minx > maxx || miny > maxy) continue;
    // Edge functions e(u,v,p) = (v-u) x (p-u), stepped along x.
    const float e0x = -(c[1] - b[1]), e1x = -(a[1] - c[1]), e2x = -(b[1] - a[1]);
    for (int y = miny; y <= maxy; ++y) {
      const float py = static_cast<float>(y), px0 = static_cast<float>(minx);
      float w0 = (c[0] - b[0]) * (py - b[1]) - (c[1] - b[1]) * (px0 - b[0]);
      float w1 = (a[0] - c[0]) * (py - c[1]) - (a[1] - c[1]) * (px0 - c[0]);
      float w2 = (b[0] - a[0]) * (py - a[1]) - (b[1] - a[1]) * (px0 - a[0]);
      int idx = vis->index(minx, y);
      for (int x = minx; x <= maxx; ++x, ++idx, w0 += e0x, w1 += e1x, w2 += e2x) {
        if (w0 < 0.f || w1 < 0.f || w2 < 0.f) continue;
        // Screen-space barycentrics -> perspective-correct ones via 1/z interpolation.
        const float q0 = w0 * inv_area * iza, q1 = w1 * inv_area * izB, q2 = w2 * inv_area * izC;
        const float s = q0 + q1 + q2;
        const float z = 1.f / s;
        if (z >= vis->depth[idx]) continue;
        if (watch != kObjNone && vis->object[idx] == watch) ++taken;
        vis->depth[idx] = z;
        vis->tri[idx] = ti;
        vis->object[idx] = id;
        // Swapped b is the mesh's v2, swapped c its v1.
        vis->w1[idx] = q2 * z;
        vis->w2[idx] = q1 * z;
      }
    }
  }
  return taken;
}

cv::Rect sphere_bbox(const cv::Vec3d& cc, double radius, const SimCamera& cam, int margin) {
  if (cc[2] - radius < 10) {
    // Too close or behind: cover the whole image if any part may be in front.
    if (cc[2] + radius < 10) return {};
    return {0, 0, cam.width, cam.height};
  }
  // Project the 8 corners of the bounding cube; conservative for a sphere.
  double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
  for (int k = 0; k < 8; ++k) {
    const cv::Vec3d X = cc + radius * cv::Vec3d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
    const cv::Point2d p = cam.project_cam(X);
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  }
  cv::Rect r(static_cast<int>(std::floor(x0)) - margin, static_cast<int>(std::floor(y0)) - margin,
             static_cast<int>(std::ceil(x1 - x0)) + 2 * margin + 2,
             static_cast<int>(std::ceil(y1 - y0)) + 2 * margin + 2);
  return r & cv::Rect(0, 0, cam.width, cam.height);
}

}  // namespace gazeflow
