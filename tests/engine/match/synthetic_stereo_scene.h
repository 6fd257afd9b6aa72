// Synthetic rectified stereo pairs with depth edges, ray-traced with exact ground-truth
// disparity: textured planes (fronto-parallel or slanted) and vertical cylinders.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace gazeflow::synthetic {

// A rectified pair: both cameras look along +z (y down), the right one sits `baseline_mm`
// along +x, so a point at depth z has disparity u_left - u_right = f * baseline / z.
struct Rig {
  double f = 800, cx = 399.5, cy = 299.5, baseline_mm = 120;
  cv::Size size{800, 600};
};

// A CV_32F texture sampled bilinearly, mirrored beyond its border; `px_per_mm` maps
// surface coordinates (mm) to texture pixels.
struct Texture {
  cv::Mat image;
  double px_per_mm = 1;
  cv::Point2d offset_px{0, 0};

  double sample(double s, double t) const {
    const double x = s * px_per_mm + offset_px.x, y = t * px_per_mm + offset_px.y;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double ax = x - x0, ay = y - y0;
    auto at = [&](int xx, int yy) {
      return image.at<float>(cv::borderInterpolate(yy, image.rows, cv::BORDER_REFLECT_101),
                             cv::borderInterpolate(xx, image.cols, cv::BORDER_REFLECT_101));
    };
    return (1 - ay) * ((1 - ax) * at(x0, y0) + ax * at(x0 + 1, y0)) +
           ay * ((1 - ax) * at(x0, y0 + 1) + ax * at(x0 + 1, y0 + 1));
  }
};

// An opencv-doc sample photo as a texture (empty image when missing).
inline Texture photo_texture(const std::string& name, double px_per_mm) {
  Texture t;
  cv::Mat img = cv::imread(std::string(GAZEFLOW_OPENCV_SAMPLES) + "/" + name, cv::IMREAD_GRAYSCALE);
  if (!img.empty()) img.convertTo(t.image, CV_32F);
  t.px_per_mm = px_per_mm;
  return t;
}

// Smooth random texture (skin-like when blurred strongly), values in [20, 235].
inline Texture noise_texture(int side, double blur_sigma, uint64_t seed, double px_per_mm) {
  cv::Mat n(side, side, CV_32F);
  cv::RNG rng(seed);
  rng.fill(n, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(n, n, cv::Size(0, 0), blur_sigma, blur_sigma, cv::BORDER_REFLECT_101);
  cv::normalize(n, n, 20, 235, cv::NORM_MINMAX);
  return Texture{n, px_per_mm, {0, 0}};
}

struct Hit {
  double t = std::numeric_limits<double>::infinity();  // ray parameter (dir has z = 1)
  double value = 0;                                    // shaded texture value
};

// A textured rectangle: centre `p0`, in-plane unit axes `es` (texture s) and `et`
// (texture t), half extents in mm.
struct Plane {
  cv::Vec3d p0, es, et;
  double half_s = 1e9, half_t = 1e9;
  Texture texture;

  void intersect(const cv::Vec3d& o, const cv::Vec3d& d, Hit* best) const {
    const cv::Vec3d n = es.cross(et);
    const double den = n.dot(d);
    if (std::abs(den) < 1e-12) return;
    const double t = n.dot(p0 - o) / den;
    if (!(t > 0) || t >= best->t) return;
    const cv::Vec3d q = o + t * d - p0;
    const double s = es.dot(q), u = et.dot(q);
    if (std::abs(s) > half_s || std::abs(u) > half_t) return;
    *best = {t, texture.sample(s, u)};
  }
};

// A vertical cylinder (axis along y through (axis_x, ·, axis_z)), textured by arc length
// from its front and height, shaded by a light at the cameras (the same in both views).
struct Cylinder {
  double axis_x = 0, axis_z = 1000, radius = 100, y_min = -1e9, y_max = 1e9;
  Texture texture;

  void intersect(const cv::Vec3d& o, const cv::Vec3d& d, Hit* best) const {
    const double ox = o[0] - axis_x, oz = o[2] - axis_z;
    const double a = d[0] * d[0] + d[2] * d[2], b = 2 * (ox * d[0] + oz * d[2]);
    const double c = ox * ox + oz * oz - radius * radius;
    const double disc = b * b - 4 * a * c;
    if (disc < 0) return;
    const double t = (-b - std::sqrt(disc)) / (2 * a);  // the near side
    if (!(t > 0) || t >= best->t) return;
    const cv::Vec3d p = o + t * d;
    if (p[1] < y_min || p[1] > y_max) return;
    const double nx = (p[0] - axis_x) / radius, nz = (p[2] - axis_z) / radius;
    const double arc = radius * std::atan2(nx, -nz);
    const double shade = 0.55 + 0.45 * std::max(0.0, -nz);
    *best = {t, shade * texture.sample(arc, p[1])};
  }
};

// Photometry of one camera: gain and offset on the rendered radiance, optics blur and
// sensor noise (grey levels). The two cameras of a pair differ, as independent
// auto-exposure and focus make them.
struct Photometry {
  double gain = 1, offset = 0, blur_sigma = 0.5, noise_sigma = 2.5;
  uint64_t noise_seed = 1;
};

struct Scene {
  std::string name;
  Rig rig;
  Photometry left_camera{1.0, 0, 0.5, 2.5, 1}, right_camera{0.9, 10, 0.8, 2.5, 2};
  std::vector<Plane> planes;
  std::vector<Cylinder> cylinders;

  Hit trace(const cv::Vec3d& o, const cv::Vec3d& d) const {
    Hit h;
    for (const Plane& p : planes) p.intersect(o, d, &h);
    for (const Cylinder& c : cylinders) c.intersect(o, d, &h);
    return h;
  }
  cv::Vec3d centre(bool right) const { return {right ? rig.baseline_mm : 0.0, 0.0, 0.0}; }
  cv::Vec3d ray(double u, double v) const { return {(u - rig.cx) / rig.f, (v - rig.cy) / rig.f, 1.0}; }
};

// One view, 4x4 supersampled per pixel (so depth edges are anti-aliased), then the
// camera's photometry; deterministic.
inline cv::Mat render(const Scene& s, bool right) {
  constexpr int kSub = 4;
  const Photometry& cam = right ? s.right_camera : s.left_camera;
  cv::Mat img(s.rig.size, CV_32F);
  const cv::Vec3d o = s.centre(right);
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      double sum = 0;
      for (int j = 0; j < kSub; ++j)
        for (int i = 0; i < kSub; ++i)
          sum += s.trace(o, s.ray(u + (i + 0.5) / kSub - 0.5, v + (j + 0.5) / kSub - 0.5)).value;
      img.at<float>(v, u) = static_cast<float>(sum / (kSub * kSub));
    }
  if (cam.blur_sigma > 0) cv::GaussianBlur(img, img, cv::Size(0, 0), cam.blur_sigma);
  img = img * cam.gain + cam.offset;
  cv::Mat noise(img.size(), CV_32F);
  cv::RNG rng(cam.noise_seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, cam.noise_sigma);
  cv::Mat out;
  cv::Mat(img + noise).convertTo(out, CV_8U);  // rounds and saturates
  return out;
}

// Exact disparity of the left-image point p, or NaN when its surface point is hidden
// from the right camera (no correct match exists, like the zeros of Middlebury's truth).
inline double true_disparity(const Scene& s, const cv::Point2f& p) {
  const cv::Vec3d d = s.ray(p.x, p.y);
  const Hit h = s.trace(s.centre(false), d);
  if (!std::isfinite(h.t)) return std::numeric_limits<double>::quiet_NaN();
  const cv::Vec3d X = h.t * d;
  const cv::Vec3d from_right = X - s.centre(true);
  const Hit hr = s.trace(s.centre(true), from_right / from_right[2]);
  if (std::abs(hr.t - X[2]) > 1e-6 * X[2]) return std::numeric_limits<double>::quiet_NaN();
  return s.rig.f * s.rig.baseline_mm / X[2];
}

// Distance (px) of every left pixel to the nearest depth edge (a jump of more than 1 px
// of disparity between neighbouring pixels).
inline cv::Mat depth_edge_distance(const Scene& s) {
  cv::Mat disp(s.rig.size, CV_64F);
  for (int v = 0; v < disp.rows; ++v)
    for (int u = 0; u < disp.cols; ++u) {
      const Hit h = s.trace(s.centre(false), s.ray(u, v));
      disp.at<double>(v, u) = s.rig.f * s.rig.baseline_mm / h.t;
    }
  cv::Mat not_edge(disp.size(), CV_8U, cv::Scalar(255));
  for (int v = 0; v + 1 < disp.rows; ++v)
    for (int u = 0; u + 1 < disp.cols; ++u) {
      const double c = disp.at<double>(v, u);
      if (std::abs(c - disp.at<double>(v, u + 1)) > 1 || std::abs(c - disp.at<double>(v + 1, u)) > 1)
        not_edge.at<uint8_t>(v, u) = 0;
    }
  cv::Mat dist;
  cv::distanceTransform(not_edge, dist, cv::DIST_L2, 5);
  return dist;
}

// The background of every scene: a fronto-parallel photo plane 2.6 m away (37 px).
inline Plane background() {
  Texture t = photo_texture("graf1.png", 0.3);
  t.offset_px = {400, 320};
  return Plane{{0, 0, 2600}, {1, 0, 0}, {0, 1, 0}, 1e9, 1e9, t};
}

// Two fronto-parallel boards (80 and 56 px) in front of the background: step edges.
inline Scene step_scene() {
  Scene s;
  s.name = "step";
  s.planes.push_back(background());
  Texture a = photo_texture("baboon.jpg", 1.0);
  a.offset_px = {256, 256};
  s.planes.push_back(Plane{{-220, -20, 1200}, {1, 0, 0}, {0, 1, 0}, 170, 230, a});
  Texture b = photo_texture("fruits.jpg", 0.9);
  b.offset_px = {256, 240};
  s.planes.push_back(Plane{{330, 40, 1700}, {1, 0, 0}, {0, 1, 0}, 230, 280, b});
  return s;
}

// A board turned 65 degrees about the vertical axis (disparity 50-92 px, ~0.2 px of
// disparity per pixel across it) in front of the background.
inline Scene slanted_scene() {
  Scene s;
  s.name = "slanted";
  s.planes.push_back(background());
  const double a = 65 * CV_PI / 180;
  Texture t = photo_texture("board.jpg", 0.7);
  t.offset_px = {320, 240};
  s.planes.push_back(Plane{{-40, 0, 1500}, {std::cos(a), 0, std::sin(a)}, {0, 1, 0}, 480, 300, t});
  return s;
}

// A head-sized cylinder (r = 90 mm) 0.9 m away with a smooth skin-like texture: its sides
// are seen at 40-90 degrees against the background, like a turned face.
inline Scene cylinder_scene() {
  Scene s;
  s.name = "cylinder";
  s.planes.push_back(background());
  Cylinder c;
  c.axis_x = 20;
  c.axis_z = 990;
  c.radius = 90;
  c.y_min = -220;
  c.y_max = 200;
  c.texture = noise_texture(1024, 6.0, 17, 1.0);
  c.texture.offset_px = {512, 512};
  s.cylinders.push_back(c);
  Cylinder d = c;
  d.axis_x = -260;
  d.axis_z = 1390;
  d.radius = 110;
  d.texture = photo_texture("leuvenA.jpg", 1.2);
  d.texture.offset_px = {375, 280};
  s.cylinders.push_back(d);
  return s;
}

}  // namespace gazeflow::synthetic
