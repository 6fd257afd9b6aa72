// Timing and caching for the auto backend's probe (backend_probe.h).
#include "kernels/backend_probe.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include <unistd.h>

#include <opencv2/imgproc.hpp>

namespace gazeflow {
namespace fs = std::filesystem;

namespace {

// A blurred-noise frame pair, the left shifted by 40 px: textured like a face region, fixed.
// The shape of host/selfcheck's tracking workload, rebuilt here because kernels/ sits below
// host/ (and must not read a photograph from disk at start-up).
void probe_frames(cv::Mat* right, cv::Mat* left) {
  cv::Mat small(520, 696, CV_8UC1);
  cv::RNG rng(42);
  rng.fill(small, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(small, small, cv::Size(0, 0), 2);
  cv::resize(small, *right, cv::Size(1392, 1040), 0, 0, cv::INTER_LINEAR);
  const cv::Matx23d shift(1, 0, -40, 0, 1, 0);
  cv::warpAffine(*right, *left, shift, right->size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
}

}  // namespace

Status time_tracking_batch(NccKernel& kernel, int runs, double* ms) {
  if (runs < 1) return Status::Error("probe: runs must be at least 1");
  cv::Mat images[2];
  probe_frames(&images[0], &images[1]);
  std::vector<int> ids;
  std::vector<NccJob> jobs;
  Status st = Status::Ok();
  cv::RNG rng(7);
  for (int f = 0; f < 40 && st.ok(); ++f) {
    const int x = rng.uniform(400, 1000), y = rng.uniform(300, 750);
    for (int cam = 0; cam < 2 && st.ok(); ++cam) {
      for (int tex = 0; tex < 2 && st.ok(); ++tex) {
        const int cx = x - 40 * cam + rng.uniform(-4, 5), cy = y + rng.uniform(-4, 5);
        int id = -1;
        st = kernel.add_texture({images[cam](cv::Rect(cx - 30, cy - 30, 61, 61)).clone(), {21, 41, 61}},
                                &id);
        if (!st.ok()) break;
        ids.push_back(id);
        jobs.push_back({cam, id, cv::Rect(x - 40 * cam - 16, y - 16, 33, 33)});
      }
    }
  }
  std::vector<NccResult> results(jobs.size());
  std::vector<double> times;
  if (st.ok()) st = kernel.run(images, jobs, results);  // warm-up: uploads, pipelines
  for (int i = 0; i < runs && st.ok(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    st = kernel.run(images, jobs, results);
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  for (int id : ids) {
    const Status r = kernel.remove_texture(id);
    if (st.ok() && !r.ok()) st = r;
  }
  if (!st.ok()) return Status::Error(std::string("probe on ") + kernel.name() + ": " + st.message());
  std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
  *ms = times[times.size() / 2];
  return Status::Ok();
}

std::string default_probe_cache_path() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x)
    return std::string(x) + "/gazeflow/backend-probe.tsv";
  if (const char* h = std::getenv("HOME"); h && *h)
    return std::string(h) + "/.cache/gazeflow/backend-probe.tsv";
  return "";
}

bool read_probe_cache(const std::string& path, const std::string& key, ProbeTiming* out) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const size_t tab = line.find('\t');
    if (tab == std::string::npos || line.compare(0, tab, key) != 0 || tab != key.size()) continue;
    std::istringstream rest(line.substr(tab + 1));
    ProbeTiming t;
    if (!(rest >> t.cpu_ms >> t.vulkan_ms) || t.cpu_ms <= 0 || t.vulkan_ms <= 0) return false;
    t.cached = true;
    *out = t;
    return true;
  }
  return false;
}

// Temporary file + rename by hand: host/io/atomic_file is a layer above kernels/.
Status write_probe_cache(const std::string& path, const std::string& key, const ProbeTiming& t) {
  if (key.find_first_of("\t\n") != std::string::npos)
    return Status::Error("probe cache: a key holds a tab or newline");
  std::ostringstream text;
  {
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line))
      if (line.compare(0, key.size() + 1, key + "\t") != 0) text << line << '\n';
  }
  char nums[64];
  std::snprintf(nums, sizeof nums, "\t%.4f\t%.4f\n", t.cpu_ms, t.vulkan_ms);
  text << key << nums;
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  if (ec) return Status::Error(path + ": cannot create its folder: " + ec.message());
  const std::string tmp = path + ".tmp" + std::to_string(static_cast<long>(::getpid()));
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text.str();
    out.flush();
    if (!out) {
      fs::remove(tmp, ec);
      return Status::Error(tmp + ": cannot write the probe cache");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return Status::Error(path + ": cannot replace the probe cache: " + ec.message());
  }
  return Status::Ok();
}

std::string cpu_description() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "unknown cpu";
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(line.find_first_not_of(' ', colon + 1));
      break;
    }
  }
  return model + " x" + std::to_string(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace gazeflow
