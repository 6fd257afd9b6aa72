// Expression weights over the face layout and the per-frame deformation of the head mesh.
#include "host/sim/expression.h"

#include <algorithm>
#include <cmath>

#include "host/sim/face_layout.h"

namespace gazeflow {
namespace {

// The temporomandibular joints: the jaw's hinge axis runs along x just in front of the ears
// (the ears are at y = 0, z = +10), head-frame y and z in mm.
constexpr double kHingeY = 2, kHingeZ = -8;
constexpr double kDeg = M_PI / 180;

// 0 below e0, 1 above e1, 6t^5 - 15t^4 + 10t^3 between: continuous curvature at both ends.
// (A plain smoothstep leaves a curvature step there, which the shading shows as a crease
// along the edge of a moved region.)
double smootherstep(double e0, double e1, double x) {
  const double t = x <= e0 ? 0.0 : x >= e1 ? 1.0 : (x - e0) / (e1 - e0);
  return t * t * t * (t * (6 * t - 15) + 10);
}

// Compact bump (1 - r^2)^3 over an ellipse: smooth, and exactly 0 outside it, which is what
// keeps the skull rigid rather than nearly so.
double bump(double dx, double dy, double rx, double ry) {
  const double r2 = (dx * dx) / (rx * rx) + (dy * dy) / (ry * ry);
  return r2 >= 1 ? 0.0 : (1 - r2) * (1 - r2) * (1 - r2);
}

// The smile and the brows only act on the face: the same (x, y) recur at the back of the
// head, which this keeps still (z > -20 has weight 0; the face regions lie at z < -60).
double front(double z) { return 1 - smootherstep(-45, -20, z); }

// The mandible: everything below the mouth line, the boundary rising from the mouth corners
// towards the hinge and widening there (the cheek skin stretches rather than tears); sharp at
// the lips, so the opening shows between them. It fades out under the chin, round the hinge
// (the rotation moves skin along that angle, so a fade over 30 deg compresses it by at most
// 0.4 at jaw_open = 1, never folds it), and in front of the ears.
double jaw_weight(const cv::Vec3d& p) {
  using namespace face;
  // (Capped: beside the hinge the boundary stays below y = 6.5, clear of the temples.)
  const double beyond = std::clamp(std::abs(p[0]) - kMouthCornerX, 0.0, 40.0);
  const double yb = kMouthY - 0.6 * beyond, half = 1.5 + 0.45 * beyond;
  const double below_mouth = smootherstep(yb - half, yb + half, p[1]);
  if (below_mouth == 0) return 0;
  // Angle round the hinge axis from straight down (0) towards the face (chin: 40 deg).
  const double around = std::atan2(-(p[2] - kHingeZ), p[1] - kHingeY) / kDeg;
  // Angle round the head's vertical axis from straight ahead (ears from 85 deg).
  const double side = std::atan2(std::abs(p[0]), -p[2]) / kDeg;
  return below_mouth * smootherstep(0, 40, around) * (1 - smootherstep(50, 85, side));
}

// The mouth corners (zygomaticus pull) and the cheeks above them.
double smile_corner_weight(const cv::Vec3d& p) {
  using namespace face;
  // 26 x 20 mm: the pull squeezes the skin ahead of it by at most 0.4 at smile = 1; the top
  // edge stays below the nose.
  return bump(std::abs(p[0]) - kMouthCornerX, p[1] - kMouthY, 26, 20) * front(p[2]);
}
double smile_cheek_weight(const cv::Vec3d& p) {
  using namespace face;
  // Its top edge (y = -2) stays below the lower lids and the outer eye corners.
  return bump(std::abs(p[0]) - kCheekX, p[1] - kCheekY, 20, 16) * front(p[2]);
}

// The brows and the lower forehead (frontalis): full from just above the upper lids to the
// forehead's middle, fading out towards the hairline (zero above y = -60) and before the
// temples. Zero below y = -17, so the lids, the eye corners and the nose bridge stay put.
double brow_weight(const cv::Vec3d& p) {
  const double lateral = 1 - smootherstep(36, 54, std::abs(p[0]));
  const double above_lids = 1 - smootherstep(-24, -17, p[1]);
  // Wide enough that the compression under the hairline stays below 0.4 at brow_raise = 1.
  const double below_hairline = smootherstep(-60, -30, p[1]);
  return lateral * above_lids * below_hairline * front(p[2]);
}

// `dir` scaled to `mm`, turned into the tangent plane of normal n: skin slides over the
// skull instead of lifting off it.
cv::Vec3d tangent(const cv::Vec3d& dir, const cv::Vec3d& n, double mm) {
  cv::Vec3d t = dir - dir.dot(n) * n;
  const double l = cv::norm(t);
  return l > 1e-9 ? t * (mm / l) : cv::Vec3d(0, 0, 0);
}

}  // namespace

ExpressionRig::ExpressionRig(const Mesh& m) {
  using namespace face;
  // Jaw angle: the one that moves the chin (0, kChinY - 8) by kJawOpenChinMm.
  double best = 1e30, chin_r = 1;
  for (const auto& v : m.pos) {
    if (v[2] > -40) continue;
    const double d = v[0] * v[0] + (v[1] - (kChinY - 8)) * (v[1] - (kChinY - 8));
    if (d < best) best = d, chin_r = std::hypot(v[1] - kHingeY, v[2] - kHingeZ);
  }
  jaw_rad_ = 2 * std::asin(kJawOpenChinMm / (2 * chin_r));

  const int n = static_cast<int>(m.pos.size());
  std::vector<char> moves(n, 0);
  for (int i = 0; i < n; ++i) {
    const cv::Vec3d p(m.pos[i]), nrm(m.normal[i]);
    const double jaw = jaw_weight(p), corner = smile_corner_weight(p),
                 cheek = smile_cheek_weight(p), brow = brow_weight(p);
    if (jaw == 0 && corner == 0 && cheek == 0 && brow == 0) continue;
    const double side = p[0] < 0 ? -1 : 1;
    const cv::Vec3d smile = tangent(cv::Vec3d(side, -1, 0), nrm, kSmileCornerMm * corner) +
                            tangent(cv::Vec3d(0, -1, 0), nrm, kSmileCheekMm * cheek);
    moving_.push_back({i, m.pos[i], static_cast<float>(jaw), cv::Vec3f(smile),
                       cv::Vec3f(tangent(cv::Vec3d(0, -1, 0), nrm, kBrowRaiseMm * brow))});
    moves[i] = 1;
  }

  // The one-ring: triangles with a moving vertex change their normal, and so do all three of
  // their vertices' normals.
  std::vector<int> slot(n, -1);
  std::vector<char> tri_moves(m.tris.size(), 0);
  for (size_t k = 0; k < m.tris.size(); ++k) {
    const cv::Vec3i& t = m.tris[k];
    if (!moves[t[0]] && !moves[t[1]] && !moves[t[2]]) continue;
    tri_moves[k] = 1;
    for (int j = 0; j < 3; ++j)
      if (slot[t[j]] < 0) {
        slot[t[j]] = static_cast<int>(ring_.size());
        ring_.push_back(t[j]);
      }
  }
  ring_fixed_.assign(ring_.size(), cv::Vec3d(0, 0, 0));
  for (size_t k = 0; k < m.tris.size(); ++k) {
    const cv::Vec3i& t = m.tris[k];
    if (tri_moves[k]) {
      tri_slots_.emplace_back(slot[t[0]], slot[t[1]], slot[t[2]]);
      continue;
    }
    if (slot[t[0]] < 0 && slot[t[1]] < 0 && slot[t[2]] < 0) continue;
    // Area-weighted face normal, as Mesh::compute_normals sums it.
    const cv::Vec3d a(m.pos[t[0]]), b(m.pos[t[1]]), c(m.pos[t[2]]);
    const cv::Vec3d fn = (b - a).cross(c - a);
    for (int j = 0; j < 3; ++j)
      if (slot[t[j]] >= 0) ring_fixed_[slot[t[j]]] += fn;
  }
}

void ExpressionRig::apply(const Expression& e, Mesh* out) const {
  // Jaw: a rotation about the hinge axis (x), blended by the weight; positive opens (the chin
  // goes down, +y, and back, +z).
  const double a = e.jaw_open * jaw_rad_, ca = std::cos(a), sa = std::sin(a);
  for (const Moving& mv : moving_) {
    cv::Vec3d p(mv.pos);
    const double y = p[1] - kHingeY, z = p[2] - kHingeZ;
    p[1] += mv.jaw * (ca * y - sa * z - y);
    p[2] += mv.jaw * (sa * y + ca * z - z);
    p += e.smile * cv::Vec3d(mv.smile) + e.brow_raise * cv::Vec3d(mv.brow);
    out->pos[mv.index] = cv::Vec3f(p);
  }
  std::vector<cv::Vec3d> acc(ring_fixed_);
  for (const cv::Vec3i& t : tri_slots_) {
    const cv::Vec3d A(out->pos[ring_[t[0]]]), B(out->pos[ring_[t[1]]]), C(out->pos[ring_[t[2]]]);
    const cv::Vec3d fn = (B - A).cross(C - A);
    for (int j = 0; j < 3; ++j) acc[t[j]] += fn;
  }
  for (size_t i = 0; i < ring_.size(); ++i) {
    const double l = cv::norm(acc[i]);
    out->normal[ring_[i]] = l > 0 ? cv::Vec3f(acc[i] / l) : cv::Vec3f(0, 0, -1);
  }
}

}  // namespace gazeflow
