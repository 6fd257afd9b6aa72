// The two NCC workloads (docs/architecture.md "Tests and benchmarks"; thesis §4.1.2, §5.1),
// shared by perf/bench_kernels and `gazeflow demo`:
// tracking (40 features x 2 cameras x 2 textures, 21/41/61, 33x33 windows) and stereo
// (150 features, 7-px band over 256 px of disparity, 25/61/91), on 1392x1040 frames.
#pragma once
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "kernels/ncc.h"

namespace gazeflow::selfcheck {

struct Workload {
  std::string name;
  std::vector<cv::Mat> images;
  std::vector<NccTexture> textures;
  std::vector<NccJob> jobs;  // job.texture indexes `textures`
};

// Where aloeL.jpg is: GAZEFLOW_SAMPLES_DIR when set (the GPU bundle, perf/gpu/, carries it),
// else `built_in` (opencv-doc's examples/data).
inline std::string samples_dir(const std::string& built_in) {
  const char* env = std::getenv("GAZEFLOW_SAMPLES_DIR");
  return env && *env ? std::string(env) : built_in;
}

// A 1392x1040 grey frame from a real photograph (opencv-doc), the other camera shifted.
inline std::vector<cv::Mat> stereo_frames(const std::string& samples) {
  cv::Mat photo = cv::imread(samples + "/aloeL.jpg", cv::IMREAD_GRAYSCALE);
  if (photo.empty()) {
    photo.create(520, 696, CV_8UC1);
    cv::randu(photo, 0, 256);
    cv::GaussianBlur(photo, photo, cv::Size(0, 0), 2);
  }
  cv::Mat right, left;
  cv::resize(photo, right, cv::Size(1392, 1040), 0, 0, cv::INTER_LINEAR);
  const cv::Matx23d shift(1, 0, -40, 0, 1, 0);
  cv::warpAffine(right, left, shift, right.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return {right, left};
}

inline Workload tracking_workload(const std::string& samples) {
  Workload w{"tracking", stereo_frames(samples), {}, {}};
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> ux(400, 1000), uy(300, 750), jitter(-4, 4);
  for (int f = 0; f < 40; ++f) {
    const int x = ux(rng), y = uy(rng);
    for (int cam = 0; cam < 2; ++cam) {
      for (int tex = 0; tex < 2; ++tex) {
        const int cx = x + (cam ? -40 : 0) + jitter(rng), cy = y + jitter(rng);
        w.textures.push_back({w.images[cam](cv::Rect(cx - 30, cy - 30, 61, 61)).clone(), {21, 41, 61}});
        w.jobs.push_back({cam, static_cast<int>(w.textures.size()) - 1,
                          cv::Rect(x + (cam ? -40 : 0) - 16, y - 16, 33, 33)});
      }
    }
  }
  return w;
}

inline Workload stereo_workload(const std::string& samples) {
  Workload w{"stereo", stereo_frames(samples), {}, {}};
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> ux(450, 1000), uy(300, 750);
  for (int f = 0; f < 150; ++f) {
    const int x = ux(rng), y = uy(rng);
    w.textures.push_back({w.images[0](cv::Rect(x - 45, y - 45, 91, 91)).clone(), {25, 61, 91}});
    w.jobs.push_back({1, f, cv::Rect(x - 256 + 16, y - 3, 256, 7)});
  }
  return w;
}

// Loads the workload's textures into a kernel and rewrites job texture ids.
inline std::vector<NccJob> load_workload(NccKernel& k, const Workload& w) {
  std::vector<int> ids;
  for (const auto& t : w.textures) {
    int id = -1;
    if (!k.add_texture(t, &id).ok()) return {};
    ids.push_back(id);
  }
  std::vector<NccJob> jobs = w.jobs;
  for (auto& j : jobs) j.texture = ids[j.texture];
  return jobs;
}

}  // namespace gazeflow::selfcheck
