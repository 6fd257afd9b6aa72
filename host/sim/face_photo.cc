// Loading, grey conversion, alignment and eye inpainting of the face photograph.
#include "host/sim/face_photo.h"

#include <cmath>
#include <cstdio>
#include <fcntl.h>
#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "host/sim/face_layout.h"

namespace gazeflow {
namespace {

// Measured on astronaut.png (512x512): pupil centres of the subject's right (image left) and
// left eye, and the box holding face and hair.
const cv::Point2d kPhotoEyeRight(202.5, 100.5);
const cv::Point2d kPhotoEyeLeft(246.2, 103.4);
const cv::Rect kPhotoHeadBox(140, 5, 175, 180);
constexpr double kPhotoChinY = 180;  // photo row below which the neck starts

float bilinear(const cv::Mat& m, double x, double y) {
  if (x < 0 || y < 0 || x > m.cols - 1.001 || y > m.rows - 1.001) return 0.f;
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const float* r0 = m.ptr<float>(y0);
  const float* r1 = m.ptr<float>(y0 + 1);
  return (r0[x0] * (1 - fx) + r0[x0 + 1] * fx) * (1 - fy) +
         (r1[x0] * (1 - fx) + r1[x0 + 1] * fx) * fy;
}

// Membrane inpainting: masked pixels relax to the mean of their 4 neighbours (Jacobi
// iterations from the masked region's border inwards), a smooth skin-like fill.
void diffuse_fill(const cv::Mat& mask8, cv::Mat* img) {
  std::vector<cv::Point> holes;
  for (int y = 1; y < img->rows - 1; ++y)
    for (int x = 1; x < img->cols - 1; ++x)
      if (mask8.at<uint8_t>(y, x)) holes.emplace_back(x, y);
  for (const auto& q : holes) img->at<float>(q) = 0.f;
  // Initialise with the row-wise blend of the unmasked pixels above and below.
  for (const auto& q : holes) {
    int up = q.y, down = q.y;
    while (up > 0 && mask8.at<uint8_t>(up, q.x)) --up;
    while (down < img->rows - 1 && mask8.at<uint8_t>(down, q.x)) ++down;
    const double w = (q.y - up) / std::max(1.0, static_cast<double>(down - up));
    img->at<float>(q) = static_cast<float>((1 - w) * img->at<float>(up, q.x) +
                                           w * img->at<float>(down, q.x));
  }
  for (int it = 0; it < 150; ++it)
    for (const auto& q : holes)
      img->at<float>(q) = 0.25f * (img->at<float>(q.y - 1, q.x) + img->at<float>(q.y + 1, q.x) +
                                   img->at<float>(q.y, q.x - 1) + img->at<float>(q.y, q.x + 1));
}

}  // namespace

float FacePhoto::sample(double x, double y, float* mask_out) const {
  const double dy = y - face::kEyeY;
  const double px = origin_px[0] + ax_px[0] * x + ay_px[0] * dy;
  const double py = origin_px[1] + ax_px[1] * x + ay_px[1] * dy;
  *mask_out = bilinear(mask, px, py);
  return bilinear(albedo, px, py);
}

std::string find_face_photo() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("GAZEFLOW_FACE_PHOTO"); env && fs::exists(env)) return env;
  std::vector<fs::path> roots = {"/usr/lib/python3/dist-packages", "/usr/share/python3-skimage"};
  std::error_code ec;
  for (const char* base : {"/usr/lib", "/usr/local/lib"})
    for (const auto& e : fs::directory_iterator(base, ec))
      if (e.path().filename().string().rfind("python3", 0) == 0) {
        roots.push_back(e.path() / "dist-packages");
        roots.push_back(e.path() / "site-packages");
      }
  for (const auto& r : roots) {
    const fs::path p = r / "skimage" / "data" / "astronaut.png";
    if (fs::exists(p, ec)) return p.string();
  }
  return "";
}

Status load_face_photo(const std::string& path, FacePhoto* out) {
  // libpng warns about astronaut.png's colour profile on stderr; keep the CLI's stderr clean.
  std::fflush(stderr);
  const int saved = ::dup(2);
  const int devnull = ::open("/dev/null", O_WRONLY);
  if (devnull >= 0) ::dup2(devnull, 2);
  cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (saved >= 0) ::dup2(saved, 2), ::close(saved);
  if (devnull >= 0) ::close(devnull);
  if (bgr.empty()) return Status::Error(path + ": cannot read the face photo");
  if (bgr.cols < kPhotoHeadBox.br().x || bgr.rows < kPhotoHeadBox.br().y)
    return Status::Error(path + ": face photo smaller than the expected 512x512 portrait");
  FacePhoto p;
  // Skin under near-IR looks like the red channel: bright and even, lips of low contrast.
  std::vector<cv::Mat> ch;
  cv::split(bgr, ch);
  cv::Mat b, g, r;
  ch[0].convertTo(b, CV_32F, 1 / 255.0);
  ch[1].convertTo(g, CV_32F, 1 / 255.0);
  ch[2].convertTo(r, CV_32F, 1 / 255.0);
  cv::Mat grey = 0.6 * r + 0.3 * g + 0.1 * b;

  // Face and hair are warm (red above blue); background and suit are not.
  cv::Mat warm = (r - b) > 0.07;
  cv::Mat box = cv::Mat::zeros(warm.size(), CV_8U);
  box(kPhotoHeadBox).setTo(255);
  warm &= box;
  cv::morphologyEx(warm, warm, cv::MORPH_CLOSE,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, {9, 9}));
  // Fill the holes (teeth, eye whites): flood the outside, keep everything not reached.
  cv::Mat flood = warm.clone();
  cv::copyMakeBorder(flood, flood, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  cv::floodFill(flood, cv::Point(0, 0), 128);
  cv::Mat filled = flood(cv::Rect(1, 1, warm.cols, warm.rows)) != 128;
  cv::Mat m;
  filled.convertTo(m, CV_32F, 1 / 255.0);
  cv::erode(m, m, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
  for (int y = 0; y < m.rows; ++y)
    m.row(y) *= 1.0 - std::clamp((y - kPhotoChinY) / 6.0, 0.0, 1.0);
  cv::GaussianBlur(m, p.mask, {0, 0}, 2.0);

  // Similarity head frame -> photo from the eye centres (the subject's right eye is at -x).
  const cv::Point2d e = kPhotoEyeLeft - kPhotoEyeRight;
  const double s = std::hypot(e.x, e.y) / (2 * face::kEyeX);
  const cv::Vec2d ux(e.x / std::hypot(e.x, e.y), e.y / std::hypot(e.x, e.y));
  p.ax_px = s * ux;
  p.ay_px = s * cv::Vec2d(-ux[1], ux[0]);
  const cv::Point2d mid = (kPhotoEyeLeft + kPhotoEyeRight) * 0.5;
  p.origin_px = cv::Vec2d(mid.x, mid.y);

  // Inpaint the eye openings (plus a lash margin) so a closing lid shows skin, not the eye.
  cv::Mat eyes = cv::Mat::zeros(grey.size(), CV_8U);
  for (double side : {-1.0, 1.0}) {
    std::vector<cv::Point> poly;
    for (int k = 0; k <= 40; ++k) {
      const double dx = face::kApertureHalfWidth * 1.12 * (-1 + 2.0 * k / 40);
      const double dy = face::upper_lid_open(dx / 1.12) - 1.8;
      const cv::Vec2d q = p.origin_px + (side * face::kEyeX + dx) * p.ax_px + dy * p.ay_px;
      poly.emplace_back(cvRound(q[0]), cvRound(q[1]));
    }
    for (int k = 40; k >= 0; --k) {
      const double dx = face::kApertureHalfWidth * 1.12 * (-1 + 2.0 * k / 40);
      const double dy = face::lower_lid(dx / 1.12) + 1.5;
      const cv::Vec2d q = p.origin_px + (side * face::kEyeX + dx) * p.ax_px + dy * p.ay_px;
      poly.emplace_back(cvRound(q[0]), cvRound(q[1]));
    }
    cv::fillPoly(eyes, std::vector<std::vector<cv::Point>>{poly}, 255);
  }
  p.albedo = grey.clone();
  diffuse_fill(eyes, &p.albedo);

  // Mean skin (cheeks, below the eyes) and hair (top of the head) albedo, for the procedural
  // texture that continues the photo around the head.
  auto mean_at = [&](double x, double y, double rad) {
    const cv::Vec2d q = p.origin_px + x * p.ax_px + (y - face::kEyeY) * p.ay_px;
    const int rr = std::max(2, static_cast<int>(rad * s));
    const cv::Rect roi(cvRound(q[0]) - rr, cvRound(q[1]) - rr, 2 * rr + 1, 2 * rr + 1);
    return cv::mean(p.albedo(roi & cv::Rect(0, 0, grey.cols, grey.rows)))[0];
  };
  p.skin = 0.5 * (mean_at(-40, 15, 6) + mean_at(40, 15, 6));
  p.hair = mean_at(0, -85, 8);
  *out = std::move(p);
  return Status::Ok();
}

}  // namespace gazeflow
