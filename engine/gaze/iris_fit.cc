// Limbus edge points along rays and an exhaustive robust circle fit (iris_fit.h).
#include "engine/gaze/iris_fit.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace gazeflow {
namespace {

// Bilinear sample of a CV_32F image at (x, y), pixel centres at integers; clamps inside.
// (OpenCV samples rectangles, not single points; the simulator's samplers live in host/,
// which the engine may not use.)
float sample(const cv::Mat& m, double x, double y) {
  x = std::clamp(x, 0.0, m.cols - 1.001);
  y = std::clamp(y, 0.0, m.rows - 1.001);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const float* r0 = m.ptr<float>(y0);
  const float* r1 = m.ptr<float>(y0 + 1);
  return (r0[x0] * (1 - fx) + r0[x0 + 1] * fx) * (1 - fy) +
         (r1[x0] * (1 - fx) + r1[x0 + 1] * fx) * fy;
}

struct Edge {
  cv::Point2d p;
  double strength = 0;  // signed derivative along the ray (brighter outward > 0)
  bool right = false;   // on the image's right side of the guess
};

struct Circle {
  cv::Point2d c;
  double r = 0;
};

bool circle_through(const cv::Point2d& a, const cv::Point2d& b, const cv::Point2d& c, Circle* out) {
  const double d = 2 * (a.x * (b.y - c.y) + b.x * (c.y - a.y) + c.x * (a.y - b.y));
  if (std::abs(d) < 1e-9) return false;
  const double a2 = a.dot(a), b2 = b.dot(b), c2 = c.dot(c);
  out->c = {(a2 * (b.y - c.y) + b2 * (c.y - a.y) + c2 * (a.y - b.y)) / d,
            (a2 * (c.x - b.x) + b2 * (a.x - c.x) + c2 * (b.x - a.x)) / d};
  out->r = cv::norm(a - out->c);
  return true;
}

// Algebraic least-squares circle (Kasa): x^2 + y^2 + D x + E y + F = 0.
bool circle_least_squares(const std::vector<cv::Point2d>& pts, Circle* out) {
  if (pts.size() < 3) return false;
  cv::Mat A(static_cast<int>(pts.size()), 3, CV_64F), b(static_cast<int>(pts.size()), 1, CV_64F);
  for (size_t i = 0; i < pts.size(); ++i) {
    A.at<double>(static_cast<int>(i), 0) = pts[i].x;
    A.at<double>(static_cast<int>(i), 1) = pts[i].y;
    A.at<double>(static_cast<int>(i), 2) = 1;
    b.at<double>(static_cast<int>(i)) = -(pts[i].x * pts[i].x + pts[i].y * pts[i].y);
  }
  cv::Mat x;
  if (!cv::solve(A, b, x, cv::DECOMP_SVD)) return false;
  const double D = x.at<double>(0), E = x.at<double>(1), F = x.at<double>(2);
  const double r2 = 0.25 * (D * D + E * E) - F;
  if (!(r2 > 0)) return false;
  out->c = {-0.5 * D, -0.5 * E};
  out->r = std::sqrt(r2);
  return true;
}

}  // namespace

IrisFit fit_iris(const cv::Mat& gray, cv::Point2d guess, double R, const IrisFitOptions& o) {
  IrisFit fit;
  if (gray.empty() || !(R >= 2)) return fit;
  const int reach = static_cast<int>(std::ceil(o.max_radius * R + 0.5 * R + 3));
  const cv::Rect roi = cv::Rect(cvRound(guess.x) - reach, cvRound(guess.y) - reach, 2 * reach + 1,
                                2 * reach + 1) &
                       cv::Rect(0, 0, gray.cols, gray.rows);
  if (roi.width < reach || roi.height < reach) return fit;
  cv::Mat f, gx, gy;
  gray(roi).convertTo(f, CV_32F);
  cv::GaussianBlur(f, f, {0, 0}, o.smooth_sigma_px, o.smooth_sigma_px, cv::BORDER_REPLICATE);
  cv::Sobel(f, gx, CV_32F, 1, 0, 3, 1.0 / 8);
  cv::Sobel(f, gy, CV_32F, 0, 1, 3, 1.0 / 8);
  const cv::Point2d g0 = guess - cv::Point2d(roi.tl());

  // Per ray the strongest brightening and the strongest darkening outward.
  std::vector<Edge> pos, neg;
  const double step = 0.25;
  for (int side = 0; side < 2; ++side) {
    for (double a = -o.side_span_deg; a <= o.side_span_deg + 1e-9; a += o.ray_step_deg) {
      const double th = (side ? 0.0 : 180.0) + a;
      const cv::Point2d d(std::cos(th * M_PI / 180), std::sin(th * M_PI / 180));
      Edge best[2];  // [0] brightening, [1] darkening
      double best_r[2] = {0, 0};
      for (double r = o.min_radius * R; r <= o.max_radius * R; r += step) {
        const cv::Point2d p = g0 + r * d;
        const double D = sample(f, p.x + 0.5 * d.x, p.y + 0.5 * d.y) -
                         sample(f, p.x - 0.5 * d.x, p.y - 0.5 * d.y);
        const int k = D >= 0 ? 0 : 1;
        if (std::abs(D) > std::abs(best[k].strength)) {
          best[k].strength = D;
          best_r[k] = r;
        }
      }
      for (int k = 0; k < 2; ++k) {
        if (best[k].strength == 0) continue;
        const cv::Point2d p = g0 + best_r[k] * d;
        const cv::Point2d g(sample(gx, p.x, p.y), sample(gy, p.x, p.y));
        const double gn = cv::norm(g);
        if (!(gn > 0) || std::abs(g.dot(d)) / gn < o.min_alignment) continue;
        best[k].p = p + cv::Point2d(roi.tl());
        best[k].right = side == 1;
        (k ? neg : pos).push_back(best[k]);
      }
    }
  }
  // One polarity for the whole limbus (a dark iris on a bright sclera brightens outward; an
  // iris brighter than the sclera's edge darkens): the one with the stronger total.
  auto total = [](const std::vector<Edge>& v) {
    double s = 0;
    for (const Edge& e : v) s += std::abs(e.strength);
    return s;
  };
  std::vector<Edge> edges = total(pos) >= total(neg) ? pos : neg;
  double strongest = 0;
  for (const Edge& e : edges) strongest = std::max(strongest, std::abs(e.strength));
  std::erase_if(edges, [&](const Edge& e) { return std::abs(e.strength) < o.min_strength * strongest; });
  fit.edges = static_cast<int>(edges.size());
  if (fit.edges < o.min_inliers) return fit;

  auto support = [&](const Circle& c, std::vector<cv::Point2d>* in, double* rms) {
    int left = 0, right = 0;
    double ss = 0;
    if (in) in->clear();
    for (const Edge& e : edges) {
      const double dist = std::abs(cv::norm(e.p - c.c) - c.r);
      if (dist > o.inlier_px) continue;
      (e.right ? right : left)++;
      ss += dist * dist;
      if (in) in->push_back(e.p);
    }
    const int n = left + right;
    if (rms) *rms = n ? std::sqrt(ss / n) : 0;
    return (left >= o.min_side_inliers && right >= o.min_side_inliers) ? n : 0;
  };
  auto plausible = [&](const Circle& c) {
    return std::abs(c.r - R) <= o.radius_tolerance * R && cv::norm(c.c - guess) <= 0.5 * R;
  };
  // Every triple: with at most a few dozen edge points this is bounded and deterministic.
  Circle best;
  int best_n = 0;
  double best_rms = 0;
  const size_t n = edges.size();
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      for (size_t k = j + 1; k < n; ++k) {
        Circle c;
        if (!circle_through(edges[i].p, edges[j].p, edges[k].p, &c) || !plausible(c)) continue;
        double rms;
        const int s = support(c, nullptr, &rms);
        if (s > best_n || (s == best_n && s > 0 && rms < best_rms)) best = c, best_n = s, best_rms = rms;
      }
  if (best_n < o.min_inliers) return fit;
  // Least squares over the support, once more over the refined circle's support.
  std::vector<cv::Point2d> in;
  for (int round = 0; round < 2; ++round) {
    support(best, &in, nullptr);
    Circle c;
    if (!circle_least_squares(in, &c) || !plausible(c) || support(c, nullptr, nullptr) < o.min_inliers) break;
    best = c;
  }
  fit.inliers = support(best, &in, &fit.rms_px);
  if (fit.inliers < o.min_inliers) return fit;
  fit.ok = true;
  fit.centre = best.c;
  fit.radius_px = best.r;
  return fit;
}

IrisFit fit_iris_refined(const cv::Mat& gray, cv::Point2d guess, double radius_px, int passes,
                         const IrisFitOptions& options) {
  IrisFit f;
  for (int pass = 0; pass < passes; ++pass) {
    const IrisFit g = fit_iris(gray, guess, radius_px, options);
    if (!g.ok) break;
    f = g;
    guess = g.centre;
  }
  return f;
}

}  // namespace gazeflow
