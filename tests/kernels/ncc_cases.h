// NCC test inputs shared by the kernel tests: images, textures cut from them, jobs around
// the cut positions, a run with every map, and ZNCC straight from its definition.
#pragma once
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "kernels/ncc.h"

namespace gazeflow {

inline cv::Mat random_image(int w, int h, uint32_t seed) {
  cv::Mat img(h, w, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 2.0);
  cv::normalize(img, img, 0, 255, cv::NORM_MINMAX);
  return img;
}

inline cv::Mat sample_image(const char* name) {
  cv::Mat img = cv::imread(std::string(GAZEFLOW_OPENCV_SAMPLES) + "/" + name, cv::IMREAD_GRAYSCALE);
  return img;
}

struct Case {
  std::vector<cv::Mat> images;
  std::vector<NccTexture> textures;
  std::vector<NccJob> jobs;  // texture field indexes `textures`
};

// Textures cut from image 0 (optionally perturbed), searched in every image around the
// cut position with a random offset.
inline Case make_case(std::vector<cv::Mat> images, std::vector<int> sizes, int n_jobs, int win_w,
               int win_h, uint32_t seed) {
  Case c;
  c.images = std::move(images);
  std::mt19937 rng(seed);
  const int side = sizes.back(), h = side / 2;
  const cv::Mat& src = c.images[0];
  std::uniform_int_distribution<int> ux(h + win_w, src.cols - h - win_w - 1);
  std::uniform_int_distribution<int> uy(h + win_h, src.rows - h - win_h - 1);
  std::uniform_int_distribution<int> off(-3, 3);
  for (int i = 0; i < n_jobs; ++i) {
    const int x = ux(rng), y = uy(rng);
    NccTexture t;
    t.patch = src(cv::Rect(x - h, y - h, side, side)).clone();
    t.sizes = sizes;
    c.textures.push_back(t);
    NccJob j;
    j.image = i % static_cast<int>(c.images.size());
    j.texture = i;
    j.window = cv::Rect(x - win_w / 2 + off(rng), y - win_h / 2 + off(rng), win_w, win_h);
    c.jobs.push_back(j);
  }
  return c;
}

struct Run {
  std::vector<NccResult> results;
  NccMaps maps;
};

inline Run run_case(NccKernel& k, const Case& c) {
  std::vector<int> ids;
  for (const auto& t : c.textures) {
    int id = -1;
    Status s = k.add_texture(t, &id);
    EXPECT_TRUE(s.ok()) << s.message();
    ids.push_back(id);
  }
  std::vector<NccJob> jobs = c.jobs;
  for (auto& j : jobs) j.texture = ids[j.texture];
  Run r;
  r.results.resize(jobs.size());
  NccRunOptions o;
  o.want_maps = o.want_size_maps = true;
  Status s = k.run(c.images, jobs, r.results, o, &r.maps);
  EXPECT_TRUE(s.ok()) << s.message();
  return r;
}

// ZNCC of one square in double precision, straight from the definition (eq. 4.7 per size).
inline double exact_zncc(const cv::Mat& img, const cv::Mat& templ, int cx, int cy) {
  const int h = templ.rows / 2;
  const cv::Mat win = img(cv::Rect(cx - h, cy - h, templ.cols, templ.rows));
  cv::Mat a, b;
  win.convertTo(a, CV_64F);
  templ.convertTo(b, CV_64F);
  a -= cv::mean(a)[0];
  b -= cv::mean(b)[0];
  const double den = std::sqrt(a.dot(a) * b.dot(b));
  return den > 0 ? a.dot(b) / den : 0.0;
}

}  // namespace gazeflow
