// Cabin and hand geometry with procedural cloth, fabric, skin and panel textures.
#include "host/sim/scene_props.h"

#include <cmath>

#include "host/sim/procedural.h"

namespace gazeflow {

Prop make_blob(const cv::Vec3d& center, const cv::Vec3d& s, double n, int n_theta, int n_phi,
               int tex_w, int tex_h, const std::function<double(const cv::Vec3d&)>& albedo) {
  Prop p;
  p.mesh = make_superellipsoid(center, s, n, n_theta, n_phi, tex_w, tex_h);
  p.albedo.create(tex_h, tex_w, CV_32F);
  for (int j = 0; j < tex_h; ++j)
    for (int i = 0; i < tex_w; ++i) {
      const double th = -M_PI + 2 * M_PI * (i + 0.5) / tex_w;
      const double ph = -M_PI / 2 + M_PI * (j + 0.5) / tex_h;
      const cv::Vec3d d = grid_direction(th, ph);
      const double f = std::pow(std::pow(std::abs(d[0] / s[0]), n) +
                                    std::pow(std::abs(d[1] / s[1]), n) +
                                    std::pow(std::abs(d[2] / s[2]), n),
                                -1.0 / n);
      p.albedo.at<float>(j, i) = static_cast<float>(albedo(center + f * d));
    }
  return p;
}

namespace {

Prop make_wall(const cv::Vec3d& head) {
  // A vertical panel wall behind the seat, tessellated so distortion bends its edges.
  Prop p;
  const double z = head[2] + 950, x0 = -2200, x1 = 2200, y0 = -1700, y1 = 1700;
  const int nx = 44, ny = 34, tw = 512, th = 400;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      p.mesh.pos.emplace_back(static_cast<float>(x0 + (x1 - x0) * i / nx),
                              static_cast<float>(y0 + (y1 - y0) * j / ny), static_cast<float>(z));
      p.mesh.uv.emplace_back(static_cast<float>(tw * i / nx), static_cast<float>(th * j / ny));
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      p.mesh.tris.emplace_back(a, c, b);  // normal towards -z, the cameras
      p.mesh.tris.emplace_back(b, c, d);
    }
  p.mesh.compute_normals();
  p.albedo.create(th, tw, CV_32F);
  for (int j = 0; j < th; ++j)
    for (int i = 0; i < tw; ++i) {
      const double x = x0 + (x1 - x0) * (i + 0.5) / tw, y = y0 + (y1 - y0) * (j + 0.5) / th;
      // Panels with seams and a window band.
      const double seam = std::abs(std::fmod(x + 5000, 600.0) - 300) > 290 ? 0.5 : 1.0;
      const double window = y < -500 ? 0.6 : 1.0;
      p.albedo.at<float>(j, i) = static_cast<float>(
          0.45 * seam * window * (1 + 0.15 * fbm3(x / 90, y / 90, 0.3, 3)));
    }
  return p;
}

}  // namespace

std::vector<Prop> make_cabin_props(const cv::Vec3d& h) {
  auto fabric = [](double base, double scale) {
    return [=](const cv::Vec3d& p) {
      return base * (1 + 0.18 * fbm3(p[0] / scale, p[1] / scale, p[2] / scale, 3) +
                     0.08 * value_noise3(p[0] / 2.5, p[1] / 2.5, p[2] / 2.5));
    };
  };
  std::vector<Prop> props;
  props.push_back(make_wall(h));
  props.push_back(make_blob(h + cv::Vec3d(0, 360, 260), {290, 300, 60}, 4, 48, 32, 256, 128,
                            fabric(0.22, 40)));  // seat back
  props.push_back(make_blob(h + cv::Vec3d(0, -30, 185), {135, 105, 50}, 4, 48, 32, 256, 128,
                            fabric(0.2, 25)));   // headrest
  props.push_back(make_blob(h + cv::Vec3d(0, 330, 80), {215, 175, 115}, 3, 64, 40, 512, 256,
                            [](const cv::Vec3d& p) {  // shirt with folds and a collar line
                              const double folds = std::sin(p[0] / 9 + 3 * fbm3(p[0] / 60, p[1] / 60, 1, 2));
                              return 0.34 * (1 + 0.1 * folds + 0.12 * fbm3(p[0] / 30, p[1] / 30, p[2] / 30, 3));
                            }));                 // torso
  props.push_back(make_blob(h + cv::Vec3d(0, 120, 12), {50, 85, 52}, 2.2, 48, 32, 256, 128,
                            fabric(0.55, 20)));  // neck (skin)
  props.back().specular = 0.05f;
  return props;
}

Prop make_hand_prop() {
  auto skin = [](const cv::Vec3d& p) {
    return 0.58 * (1 + 0.08 * fbm3(p[0] / 10, p[1] / 10, p[2] / 10, 3) +
                   0.04 * value_noise3(p[0] / 1.2, p[1] / 1.2, p[2] / 1.2));
  };
  Prop hand = make_blob({0, 0, 0}, {42, 48, 15}, 2.6, 40, 24, 128, 64, skin);  // palm
  const double xs[4] = {-27, -9, 9, 26}, lens[4] = {34, 40, 38, 30};
  for (int f = 0; f < 4; ++f) {
    const Prop finger = make_blob({xs[f], -48 - lens[f], 0}, {8.5, lens[f], 8}, 2.2, 16, 16, 64,
                                  32, skin);
    hand.mesh.append(finger.mesh);
  }
  hand.mesh.append(make_blob({48, 5, -3}, {9, 30, 9}, 2.2, 16, 16, 64, 32, skin).mesh);  // thumb
  hand.mesh.append(make_blob({0, 150, 8}, {36, 115, 30}, 2.2, 32, 16, 64, 32, skin).mesh);  // arm
  hand.specular = 0.05f;
  return hand;
}

}  // namespace gazeflow
