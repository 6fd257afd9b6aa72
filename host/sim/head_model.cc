// Head geometry, albedo atlas and landmarks.
#include "host/sim/head_model.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include "host/sim/face_layout.h"
#include "host/sim/procedural.h"

namespace gazeflow {
namespace {

constexpr int kAtlasW = 1536, kAtlasH = 768;
constexpr double kDeg = M_PI / 180.0;
constexpr double kEarTheta = 97 * kDeg, kEarPhi = 0.0;

double gauss(double x, double y, double sx, double sy) {
  return std::exp(-0.5 * (x * x / (sx * sx) + y * y / (sy * sy)));
}

// Facial relief in mm towards the camera (-z), over the frontal (x, y) of the head frame.
double face_relief(double x, double y) {
  using namespace face;
  const double ax = std::abs(x);
  double h = 0;
  h -= 7.0 * gauss(ax - kEyeX, y - kEyeY, 13, 9);             // eye sockets
  h += 4.5 * gauss(ax - 29, y - (kBrowY - 1), 17, 5);         // brow ridge
  h += 2.0 * gauss(x, y - (kEyeY - 12), 8, 6);                // glabella
  // Nose: a ridge from the bridge to the tip, widening downwards, ending under the tip.
  const double s = std::clamp((y - (kEyeY - 6)) / (kNoseTipY - kEyeY + 6), 0.0, 1.0);
  const double ridge = 4.0 + 17.0 * std::pow(s, 1.4);
  const double width = 5.0 + 4.5 * s;
  double along = 1.0;
  if (y > kNoseTipY) along = std::exp(-0.5 * std::pow((y - kNoseTipY) / 3.2, 2));
  if (y < kEyeY - 6) along = std::exp(-0.5 * std::pow((y - (kEyeY - 6)) / 6.0, 2));
  h += ridge * along * std::exp(-0.5 * x * x / (width * width));
  h += 5.0 * gauss(x, y - (kNoseTipY - 2), 6.5, 5.5);         // tip bulb
  h += 6.5 * gauss(ax - 14, y - (kNoseTipY + 1), 5, 4.5);     // alae
  h += 5.0 * gauss(ax - 44, y - 8, 13, 11);                   // cheekbones
  h -= 2.5 * gauss(ax - 36, y - 44, 8, 12);                   // cheek hollows beside the mouth
  h += 4.5 * gauss(x, y - (kMouthY - 7), 19, 5.0);            // upper lip
  h += 4.0 * gauss(x, y - (kMouthY + 6), 17, 4.5);            // lower lip
  h -= 3.0 * gauss(x, y - kMouthY, 21, 1.4);                  // mouth line
  h -= 2.0 * gauss(x, y - (kMouthY + 17), 14, 3.5);           // mentolabial sulcus
  h += 7.0 * gauss(x, y - (kChinY - 10), 16, 10);             // chin
  h -= 3.0 * gauss(ax - 62, y + 28, 9, 14);                   // temples
  return h;
}

}  // namespace

double HeadModel::ear_bump(double theta, double phi, double* concha) const {
  const double dt = (std::abs(theta) - kEarTheta) / (12 * kDeg);
  const double dp = (phi - kEarPhi) / (21 * kDeg);
  const double rho2 = dt * dt + dp * dp;
  *concha = 0;
  if (rho2 >= 1) return 0;
  const double inner = std::max(0.0, 1 - rho2 / 0.35);
  *concha = inner;
  return 15.0 * std::sqrt(1 - rho2) - 7.0 * inner;
}

double HeadModel::hair_weight(double theta, const cv::Vec3d& p) const {
  // Hairline height (head-frame y) as a function of |theta|: forehead, temples, above the
  // ears, down to the nape.
  static const double tab[][2] = {{0, -50}, {40, -47}, {70, -36}, {90, -32},
                                  {110, -26}, {140, 22}, {180, 48}};
  const double a = std::abs(theta) / kDeg;
  double hy = tab[6][1];
  for (int i = 0; i < 6; ++i)
    if (a <= tab[i + 1][0]) {
      const double w = (a - tab[i][0]) / (tab[i + 1][0] - tab[i][0]);
      hy = tab[i][1] * (1 - w) + tab[i + 1][1] * w;
      break;
    }
  return 1 - smoothstep(hy - 10, hy + 10, p[1]);  // above the hairline
}

double HeadModel::radius(const cv::Vec3d& d, bool with_eyes) const {
  // Skull: superellipsoid, narrower towards the jaw and chin.
  const double ay = d[1] < 0 ? 122 : 116, az = d[2] < 0 ? 95 : 102, n = 2.4;
  auto skull = [&](double ax) {
    return std::pow(std::pow(std::abs(d[0] / ax), n) + std::pow(std::abs(d[1] / ay), n) +
                        std::pow(std::abs(d[2] / az), n),
                    -1.0 / n);
  };
  double r = skull(76);
  for (int it = 0; it < 2; ++it) {
    const double y = r * d[1];
    const double jaw = smoothstep(10, 105, y) * (d[2] < 0.3 ? 1.0 : 0.4);
    r = skull(76 - 24 * jaw);
  }
  const double theta = std::atan2(d[0], -d[2]), phi = std::asin(std::clamp(d[1], -1.0, 1.0));
  const cv::Vec3d p0 = r * d;
  // Face relief on front-facing directions, converted from depth to radius.
  const double front = smoothstep(0.2, 0.6, -d[2]);
  if (front > 0) r += front * face_relief(p0[0], p0[1]) / std::max(-d[2], 0.4);
  double concha;
  r += ear_bump(theta, phi, &concha);
  r += 3.0 * hair_weight(theta, p0) * (1 - smoothstep(0.0, 0.3, ear_bump(theta, phi, &concha)));
  if (with_eyes) {
    for (const cv::Vec3d& c : {eye_r_, eye_l_}) {
      const double dc = d.dot(c), disc = dc * dc - c.dot(c) + face::kEyeballRadius * face::kEyeballRadius;
      if (disc > 0) r = std::max(r, dc + std::sqrt(disc));  // the eyeball's outer surface
    }
  }
  return r;
}

cv::Vec3d HeadModel::surface_point(double theta, double phi) const {
  const cv::Vec3d d = grid_direction(theta, phi);
  return radius(d, true) * d;
}

cv::Vec3d HeadModel::front_point(double x, double y) const {
  cv::Vec3d d(x, y, -90);
  cv::Vec3d p;
  for (int it = 0; it < 30; ++it) {
    d /= cv::norm(d);
    p = radius(d, true) * d;
    d = cv::Vec3d(x, y, p[2]);
  }
  return p;
}

HeadModel::HeadModel(const FacePhoto* photo) {
  using namespace face;
  // Eyeballs protrude 3 mm in front of the socket surface at the eye centre.
  eye_r_ = eye_l_ = cv::Vec3d(0, 0, 1e6);  // far away while locating the socket surface
  for (int side : {-1, 1}) {
    cv::Vec3d d(side * kEyeX, kEyeY, -90), p;
    for (int it = 0; it < 30; ++it) {
      d /= cv::norm(d);
      p = radius(d, false) * d;
      d = cv::Vec3d(side * kEyeX, kEyeY, p[2]);
    }
    const cv::Vec3d c(side * kEyeX, kEyeY, p[2] - 3.0 + kEyeballRadius);
    (side < 0 ? eye_r_ : eye_l_) = c;
  }

  // Grid: fine over the face, coarser on the sides and at the back.
  std::vector<double> th, ph;
  auto append = [](std::vector<double>* v, const std::vector<double>& seg) {
    for (double x : seg)
      if (v->empty() || x > v->back() + 1e-9) v->push_back(x);
  };
  append(&th, linspace_step(-180 * kDeg, -115 * kDeg, 3 * kDeg));
  append(&th, linspace_step(-115 * kDeg, -75 * kDeg, 1.5 * kDeg));
  append(&th, linspace_step(-75 * kDeg, 75 * kDeg, 0.9 * kDeg));
  append(&th, linspace_step(75 * kDeg, 115 * kDeg, 1.5 * kDeg));
  append(&th, linspace_step(115 * kDeg, 180 * kDeg, 3 * kDeg));
  append(&ph, linspace_step(-90 * kDeg, -60 * kDeg, 3 * kDeg));
  append(&ph, linspace_step(-60 * kDeg, 58 * kDeg, 0.9 * kDeg));
  append(&ph, linspace_step(58 * kDeg, 90 * kDeg, 3 * kDeg));
  mesh_ = make_grid_mesh(th, ph, [this](double t, double p) { return surface_point(t, p); },
                         kAtlasW, kAtlasH);
  expressions_ = std::make_unique<ExpressionRig>(mesh_);
  bake_albedo(photo);

  auto add = [&](const char* name, const cv::Vec3d& p) { landmarks_.push_back({name, p}); };
  cv::Vec3d tip(0, 0, 0);
  for (const auto& v : mesh_.pos)
    if (std::abs(v[0]) < 8 && v[1] > 0 && v[1] < 40 && v[2] < tip[2]) tip = cv::Vec3d(v);
  add("nose_tip", tip);
  add("nose_bridge", front_point(0, kEyeY - 4));
  add("eye_right_outer", front_point(-(kEyeX + kApertureHalfWidth), kEyeY));
  add("eye_right_inner", front_point(-(kEyeX - kApertureHalfWidth), kEyeY));
  add("eye_left_inner", front_point(kEyeX - kApertureHalfWidth, kEyeY));
  add("eye_left_outer", front_point(kEyeX + kApertureHalfWidth, kEyeY));
  add("brow_right", front_point(-kBrowX, kBrowY));
  add("brow_left", front_point(kBrowX, kBrowY));
  add("cheek_right", front_point(-kCheekX, kCheekY));
  add("cheek_left", front_point(kCheekX, kCheekY));
  add("mouth_right", front_point(-kMouthCornerX, kMouthY));
  add("mouth_left", front_point(kMouthCornerX, kMouthY));
  add("chin", front_point(0, kChinY - 8));
  add("forehead", front_point(0, -62));
  add("ear_right", surface_point(-kEarTheta, kEarPhi));
  add("ear_left", surface_point(kEarTheta, kEarPhi));
}

bool HeadModel::landmark(const std::string& name, cv::Vec3d* point) const {
  for (const auto& l : landmarks_)
    if (l.name == name) {
      *point = l.point;
      return true;
    }
  return false;
}

void HeadModel::bake_albedo(const FacePhoto* photo) {
  using namespace face;
  photo_textured_ = photo != nullptr;
  const double skin = photo ? photo->skin : 0.62, hair = photo ? photo->hair : 0.28;
  albedo_.create(kAtlasH, kAtlasW, CV_32F);
  for (int j = 0; j < kAtlasH; ++j) {
    const double phi = -M_PI / 2 + M_PI * (j + 0.5) / kAtlasH;
    float* row = albedo_.ptr<float>(j);
    for (int i = 0; i < kAtlasW; ++i) {
      const double theta = -M_PI + 2 * M_PI * (i + 0.5) / kAtlasW;
      const cv::Vec3d d = grid_direction(theta, phi);
      const cv::Vec3d p = radius(d, true) * d;
      // Procedural skin: slow blotches and fine pores; hair: strands along phi.
      double a = skin * (1 + 0.07 * fbm3(p[0] / 14, p[1] / 14, p[2] / 14, 3) +
                         0.035 * value_noise3(p[0] / 1.3, p[1] / 1.3, p[2] / 1.3));
      double concha;
      if (ear_bump(theta, phi, &concha) > 0) a *= 1 - 0.35 * concha;
      const double hw = hair_weight(theta, p) * (1 - std::min(1.0, concha * 3));
      const double strands = value_noise3(theta * 260, phi * 9, 0.5) * 0.6 +
                             value_noise3(theta * 70, phi * 3, 3.5) * 0.4;
      a = a * (1 - hw) + hw * hair * (1 + 0.35 * strands);
      if (photo) {
        float m = 0;
        const float ph = photo->sample(p[0], p[1], &m);
        // Only the face itself and the hair above it; the photo's side hair would paint
        // sideburns across the cheeks seen from the side.
        const double side = p[1] < -40 ? 1.0 : 1 - smoothstep(54, 64, std::abs(p[0]));
        const double w = m * side * smoothstep(0.3, 0.62, -d[2]);
        a = a * (1 - w) + w * ph;
      } else if (-d[2] > 0.3) {
        // Procedural face features: brows, lid creases, nostrils, lips.
        const double ax = std::abs(p[0]), y = p[1];
        const double front = smoothstep(0.3, 0.6, -d[2]);
        double f = 1.0;
        f -= 0.55 * gauss(ax - 29, y - kBrowY, 13, 2.8);
        f -= 0.25 * gauss(ax - kEyeX, y - (kEyeY - 8), 11, 2.0);
        f -= 0.45 * gauss(ax - 9, y - (kNoseTipY + 4), 3.0, 2.0);
        f -= 0.30 * gauss(p[0], y - kMouthY, 18, 4.5);
        f -= 0.15 * gauss(ax - kEyeX, y - kEyeY, 16, 9);
        a *= 1 - front * (1 - f);
      }
      row[i] = static_cast<float>(std::clamp(a, 0.02, 1.0));
    }
  }
}

std::shared_ptr<const HeadModel> HeadModel::shared(const std::string& key,
                                                   const FacePhoto* photo) {
  static std::mutex mu;
  static std::map<std::string, std::shared_ptr<const HeadModel>> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto& slot = cache[key];
  if (!slot) slot = std::make_shared<const HeadModel>(photo);
  return slot;
}

}  // namespace gazeflow
