// Per-pixel shading of the visibility buffer.
#include "host/sim/shading.h"

#include <algorithm>
#include <cmath>

#include "host/sim/face_layout.h"

namespace gazeflow {
namespace {

constexpr float kRef2 = 750.f * 750.f;  // IR intensity reference distance, squared

struct LocalLights {  // lights in one object's frame
  cv::Vec3f ir[4];
  int n_ir = 0;
  float ir_scale = 0;
  cv::Vec3f sun;
  float sun_scale = 0, ambient = 0;
  cv::Vec3f eye;  // camera centre
};

inline float clamp01(float x) { return x < 0 ? 0 : x > 1 ? 1 : x; }
inline float smooth(float e0, float e1, float x) {
  const float t = clamp01((x - e0) / (e1 - e0));
  return t * t * (3 - 2 * t);
}

// Diffuse + specular radiance for albedo a at point P with normal N (object frame).
inline float light(const LocalLights& L, const cv::Vec3f& P, const cv::Vec3f& N, float a,
                   float ks, float shin) {
  cv::Vec3f V = L.eye - P;
  V *= 1.f / std::sqrt(V.dot(V));
  float diff = 0, spec = 0;
  for (int k = 0; k < L.n_ir; ++k) {
    cv::Vec3f l = L.ir[k] - P;
    const float d2 = l.dot(l);
    l *= 1.f / std::sqrt(d2);
    const float nl = N.dot(l);
    if (nl <= 0) continue;
    const float fall = kRef2 / d2;
    diff += nl * fall;
    cv::Vec3f h = l + V;
    const float hn = N.dot(h) / std::sqrt(h.dot(h));
    if (hn > 0) spec += std::pow(hn, shin) * fall;
  }
  const float sun = std::max(0.f, N.dot(L.sun)) * L.sun_scale;
  return a * (diff * L.ir_scale + sun + L.ambient) + ks * spec * L.ir_scale;
}

// Eye region of the head at P (head frame): sets the radiance and returns true when P shows
// the eyeball or an eyelid.
inline bool shade_eye(const ShadeObject& o, const LocalLights& L, const cv::Vec3f& P,
                      const cv::Vec3f& N, float albedo, float* out) {
  using namespace face;
  const EyeState& e = *o.eyes;
  const EyeAppearance& k = e.look;
  // The lids follow the eye's vertical rotation (the pupil's height on the eyeball, y down),
  // and never cross: a lid that comes down further than the other goes up is clamped.
  const double pupil_dy = kEyeballRadius * (e.head_from_eye * cv::Vec3d(0, 0, -1))[1];
  const double lower_h = std::max(1.0, k.lower_lid_mm + k.lower_follow * pupil_dy);
  const double upper_h = std::max(-lower_h + 0.5, k.upper_lid_mm - k.upper_follow * pupil_dy);
  for (int s = 0; s < 2; ++s) {
    const cv::Vec3d& c = e.center[s];
    const float dx = P[0] - static_cast<float>(c[0]), dy = P[1] - static_cast<float>(c[1]);
    if (std::abs(dx) >= kApertureHalfWidth || dy < -std::max(upper_h, k.upper_lid_mm) - 2 ||
        dy > lower_h + 1.5 || P[2] > c[2])
      continue;
    const float lo = static_cast<float>(lower_lid(dx, lower_h));
    const float up = static_cast<float>(upper_lid(dx, e.open, upper_h, lower_h));
    if (dy > up && dy < lo) {
      // Eyeball: its own rotation decides where iris and pupil are.
      const cv::Vec3d v(P[0] - c[0], P[1] - c[1], P[2] - c[2]);
      const cv::Vec3d u = e.head_from_eye.t() * (v / cv::norm(v));
      const double rho = kEyeballRadius * std::sqrt(u[0] * u[0] + u[1] * u[1]);
      float a;
      if (u[2] > 0) {
        a = 0.6f;  // behind the equator: never visible through the aperture
      } else if (rho < k.pupil_radius_mm) {
        a = k.pupil_albedo;
      } else if (rho < k.iris_radius_mm) {
        const double ang = std::atan2(u[1], u[0]);
        a = static_cast<float>(k.iris_albedo *
                               (1 + 0.22 * std::sin(ang * 23) * std::sin(ang * 7 + 1)) *
                               (rho > k.iris_radius_mm - 0.8 ? k.limbus_factor : 1.0));
      } else {
        a = k.sclera_albedo * (1 - 0.35f * (dx / kApertureHalfWidth) * (dx / kApertureHalfWidth));
      }
      cv::Vec3f Ns(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
      Ns *= 1.f / std::sqrt(Ns.dot(Ns));
      const float lid_shadow = 0.5f + 0.5f * smooth(0.f, 2.2f, dy - up);
      *out = light(L, P, Ns, a, 1.8f, 350.f) * lid_shadow;
      return true;
    }
    const float up_open = static_cast<float>(upper_lid_open(dx, std::max(upper_h, k.upper_lid_mm)));
    if (dy <= up && dy > up_open - 2.5f) {
      // Eyelid skin (the inpainted photo), a dark lash line at its edge, a crease above.
      float a = albedo;
      if (up - dy < 0.9f) a *= k.lash_factor;
      else if (dy < up_open - 1.2f) a *= 0.85f;
      *out = light(L, P, N, a, o.specular, o.shininess);
      return true;
    }
    if (dy >= lo && dy < lo + 0.6f) {
      *out = light(L, P, N, albedo * 0.6f, o.specular, o.shininess);  // lower lash line
      return true;
    }
  }
  return false;
}

}  // namespace

float sample_texture(const cv::Mat& tex, float u, float v) {
  const float x = std::clamp(u - 0.5f, 0.f, tex.cols - 1.001f);
  const float y = std::clamp(v - 0.5f, 0.f, tex.rows - 1.001f);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float fx = x - x0, fy = y - y0;
  const float* r0 = tex.ptr<float>(y0);
  const float* r1 = tex.ptr<float>(y0 + 1);
  return (r0[x0] * (1 - fx) + r0[x0 + 1] * fx) * (1 - fy) +
         (r1[x0] * (1 - fx) + r1[x0 + 1] * fx) * fy;
}

void shade(const VisBuffer& vis, const std::vector<const ShadeObject*>& objects,
           const Lights& lights, const cv::Vec3d& cam_center, const cv::Mat& background,
           cv::Mat* out) {
  const cv::Rect roi = vis.roi;
  out->create(roi.height, roi.width, CV_32F);
  std::vector<LocalLights> local(objects.size());
  for (size_t k = 0; k < objects.size(); ++k) {
    if (!objects[k]) continue;
    const ShadeObject& o = *objects[k];
    const cv::Matx33d Rt = o.R.t();
    LocalLights& L = local[k];
    L.n_ir = static_cast<int>(std::min<size_t>(4, lights.ir_pos.size()));
    for (int i = 0; i < L.n_ir; ++i) L.ir[i] = cv::Vec3f(Rt * (lights.ir_pos[i] - o.t));
    L.ir_scale = static_cast<float>(lights.ir);
    L.sun = cv::Vec3f(Rt * lights.sun_dir);
    L.sun_scale = static_cast<float>(lights.sun);
    L.ambient = static_cast<float>(lights.ambient);
    L.eye = cv::Vec3f(Rt * (cam_center - o.t));
  }
  for (int y = 0; y < roi.height; ++y) {
    float* row = out->ptr<float>(y);
    const float* bg = background.ptr<float>(y + roi.y) + roi.x;
    for (int x = 0; x < roi.width; ++x) {
      const int i = y * roi.width + x;
      const int id = vis.object[i];
      const ShadeObject* o = id < static_cast<int>(objects.size()) ? objects[id] : nullptr;
      if (!o || vis.tri[i] < 0) {
        row[x] = bg[x];
        continue;
      }
      const Mesh& m = *o->mesh;
      const cv::Vec3i& t = m.tris[vis.tri[i]];
      const float w1 = vis.w1[i], w2 = vis.w2[i], w0 = 1.f - w1 - w2;
      const cv::Vec3f P = w0 * m.pos[t[0]] + w1 * m.pos[t[1]] + w2 * m.pos[t[2]];
      cv::Vec3f N = w0 * m.normal[t[0]] + w1 * m.normal[t[1]] + w2 * m.normal[t[2]];
      N *= 1.f / std::sqrt(N.dot(N));
      const cv::Vec2f uv = w0 * m.uv[t[0]] + w1 * m.uv[t[1]] + w2 * m.uv[t[2]];
      const float a = sample_texture(*o->albedo, uv[0], uv[1]);
      const LocalLights& L = local[id];
      if (o->markers) {
        bool hit = false;
        for (const auto& mk : *o->markers) {
          const cv::Vec3f d = P - cv::Vec3f(mk);
          if (d.dot(d) < o->marker_radius * o->marker_radius) hit = true;
        }
        if (hit) {
          row[x] = o->marker_radiance;
          continue;
        }
      }
      if (o->eyes && shade_eye(*o, L, P, N, a, &row[x])) continue;
      row[x] = light(L, P, N, a, o->specular, o->shininess);
    }
  }
}

}  // namespace gazeflow
