// Pose stage benchmark (§5.3): RANSAC+POSIT, RANSAC+LM and cv::solvePnPRansac, time per frame
// per camera and accuracy, plus the two stereo fusions; summary to perf/results/pose.json.
//
// Data: the synthetic face of tests/engine/pose/synthetic_face.h, 30 points, 30% gross outliers
// (20-60 px), 0.5 px noise, 200 random poses. Times are CPU times (the machine is shared).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "engine/geometry/rotation.h"
#include "engine/pose/camera_points.h"
#include "engine/pose/pose_estimator.h"
#include "engine/pose/stereo_pose.h"
#include "host/io/atomic_file.h"
#include "tests/engine/pose/synthetic_face.h"

namespace gazeflow {
namespace {

constexpr int kFrames = 200;
constexpr double kNoisePx = 0.5;
constexpr double kOutliers = 0.3;
constexpr double kThresholdPx = 3.0;
constexpr int kMaxIterations = 200;
constexpr double kConfidence = 0.99;

struct Frame {
  Pose truth;  // right_from_model
  testing::SyntheticView right, left;
};

const std::vector<Frame>& frames() {
  static const std::vector<Frame> f = [] {
    const StereoRig rig = testing::converged_rig();
    const std::vector<cv::Point3d> model = testing::face_points();
    std::mt19937 rng(2024);
    std::vector<Frame> out;
    for (int k = 0; k < kFrames; ++k) {
      Frame fr;
      fr.truth = testing::head_pose(testing::uniform(rng, -40, 40), testing::uniform(rng, -20, 20),
                                    testing::uniform(rng, -10, 10),
                                    {testing::uniform(rng, -150, -50), testing::uniform(rng, -40, 40),
                                     testing::uniform(rng, 650, 850)});
      fr.right = testing::make_view(model, fr.truth, rig.right, kNoisePx, kOutliers, rng);
      fr.left = testing::make_view(model, to_left_camera(fr.truth, rig), rig.left, kNoisePx,
                                   kOutliers, rng);
      out.push_back(std::move(fr));
    }
    return out;
  }();
  return f;
}

CameraPoseOptions camera_options(PoseSolver solver) {
  CameraPoseOptions o;
  o.solver = solver;
  o.ransac.max_residual = kThresholdPx;
  o.ransac.max_iterations = kMaxIterations;
  o.ransac.confidence = kConfidence;
  return o;
}

struct Estimate {
  bool ok = false;
  Pose right_from_model;
  std::vector<char> mask;  // right camera
  int ransac_iterations = 0;  // hypotheses per camera (not reported by OpenCV: 0)
};

// One method = one frame in, one pose out. Pixel points in, as the pipeline gets them.
using Method = std::function<Estimate(const Frame&, std::mt19937&)>;

Method ours(PoseSolver solver) {
  return [solver](const Frame& f, std::mt19937& rng) {
    static const StereoRig rig = testing::converged_rig();
    CameraObservations obs;
    obs.model_points = f.right.obs.model_points;
    obs.normalized_points = normalize_points(f.right.pixels, rig.right);
    obs.focal_px = focal_px(rig.right);
    const CameraPoseResult r = estimate_camera_pose(obs, camera_options(solver), rng);
    return Estimate{r.success, r.cam_from_model, r.inlier_mask, r.ransac_iterations};
  };
}

Estimate opencv_ransac(const Frame& f, std::mt19937&) {
  static const StereoRig rig = testing::converged_rig();
  cv::Vec3d rvec, tvec;
  std::vector<int> inliers;
  const bool ok = cv::solvePnPRansac(f.right.obs.model_points, f.right.pixels, cv::Mat(rig.right.K),
                                     cv::Mat(rig.right.D), rvec, tvec, false, kMaxIterations,
                                     static_cast<float>(kThresholdPx), kConfidence, inliers,
                                     cv::SOLVEPNP_ITERATIVE);
  Estimate e;
  e.ok = ok;
  cv::Rodrigues(rvec, e.right_from_model.R);
  e.right_from_model.t = tvec;
  e.mask.assign(f.right.pixels.size(), 0);
  for (int i : inliers) e.mask[i] = 1;
  return e;
}

Method stereo(StereoFusion fusion) {
  return [fusion](const Frame& f, std::mt19937& rng) {
    static const StereoRig rig = testing::converged_rig();
    StereoPoseOptions o;
    o.camera = camera_options(PoseSolver::kLm);
    o.fusion = fusion;
    CameraObservations r = f.right.obs, l = f.left.obs;
    r.normalized_points = normalize_points(f.right.pixels, rig.right);
    l.normalized_points = normalize_points(f.left.pixels, rig.left);
    const StereoPoseResult s = estimate_stereo_pose(rig, r, l, o, rng);
    return Estimate{s.success, s.right_from_model, s.right.inlier_mask,
                    (s.right.ransac_iterations + s.left.ransac_iterations) / 2};
  };
}

struct Accuracy {
  double rot_deg = 0, t_mm = 0, mask_agreement = 0, failures = 0, ransac_iterations = 0;
};

// Over all frames, each with its own seed so the figure does not depend on benchmark timing.
Accuracy accuracy(const Method& m) {
  Accuracy a;
  int ok = 0, labels = 0, agree = 0;
  for (int k = 0; k < kFrames; ++k) {
    const Frame& f = frames()[k];
    std::mt19937 rng(k);
    const Estimate e = m(f, rng);
    if (!e.ok) {
      ++a.failures;
      continue;
    }
    ++ok;
    a.rot_deg += rotation_angle_deg(e.right_from_model.R, f.truth.R);
    a.t_mm += testing::translation_error_mm(e.right_from_model, f.truth);
    a.ransac_iterations += e.ransac_iterations;
    for (size_t i = 0; i < e.mask.size(); ++i) agree += e.mask[i] == f.right.truth_inlier[i];
    labels += static_cast<int>(e.mask.size());
  }
  if (ok > 0) {
    a.rot_deg /= ok;
    a.t_mm /= ok;
    a.ransac_iterations /= ok;
  }
  a.mask_agreement = labels > 0 ? static_cast<double>(agree) / labels : 0;
  return a;
}

struct Row {
  std::string name;
  Accuracy acc;
  double cpu_us_per_frame = 0;   // CPU time: the machine is shared, wall time is noisy
  double wall_us_per_frame = 0;
};
std::map<std::string, Row>& rows() {
  static std::map<std::string, Row> r;
  return r;
}

void run(benchmark::State& state, const std::string& name, const Method& m) {
  const Accuracy acc = accuracy(m);
  std::mt19937 rng(7);
  int k = 0;
  for (auto _ : state) {
    const Estimate e = m(frames()[k], rng);
    benchmark::DoNotOptimize(e.right_from_model.t);
    k = (k + 1) % kFrames;
  }
  state.counters["rot_err_deg"] = acc.rot_deg;
  state.counters["t_err_mm"] = acc.t_mm;
  state.counters["mask_agree"] = acc.mask_agreement;
  state.counters["failures"] = acc.failures;
  state.counters["ransac_iters"] = acc.ransac_iterations;
  rows()[name].name = name;
  rows()[name].acc = acc;
}

void BM_RansacPosit(benchmark::State& s) { run(s, "ransac_posit", ours(PoseSolver::kPosit)); }
void BM_RansacLm(benchmark::State& s) { run(s, "ransac_lm", ours(PoseSolver::kLm)); }
void BM_OpenCvSolvePnPRansac(benchmark::State& s) {
  run(s, "opencv_solvepnpransac", opencv_ransac);
}
void BM_StereoWeighted(benchmark::State& s) {
  run(s, "stereo_lm_weighted", stereo(StereoFusion::kInlierWeighted));
}
void BM_StereoJointLm(benchmark::State& s) {
  run(s, "stereo_lm_joint", stereo(StereoFusion::kJointLm));
}
BENCHMARK(BM_RansacPosit)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RansacLm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OpenCvSolvePnPRansac)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StereoWeighted)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StereoJointLm)->Unit(benchmark::kMicrosecond);

const std::map<std::string, std::string> kBenchToRow = {
    {"BM_RansacPosit", "ransac_posit"},
    {"BM_RansacLm", "ransac_lm"},
    {"BM_OpenCvSolvePnPRansac", "opencv_solvepnpransac"},
    {"BM_StereoWeighted", "stereo_lm_weighted"},
    {"BM_StereoJointLm", "stereo_lm_joint"}};

// Console output as usual, plus the wall time per frame of every run for the summary.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      const auto it = kBenchToRow.find(r.benchmark_name());
      if (it == kBenchToRow.end() || r.iterations == 0) continue;
      const double n = static_cast<double>(r.iterations);
      rows()[it->second].cpu_us_per_frame = r.cpu_accumulated_time / n * 1e6;
      rows()[it->second].wall_us_per_frame = r.real_accumulated_time / n * 1e6;
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

std::string summary_json() {
  std::ostringstream j;
  j << "{\n  \"benchmark\": \"pose\",\n  \"frames\": " << kFrames << ",\n  \"points\": 30,\n"
    << "  \"outlier_ratio\": " << kOutliers << ",\n  \"noise_px\": " << kNoisePx
    << ",\n  \"threshold_px\": " << kThresholdPx << ",\n  \"max_iterations\": " << kMaxIterations
    << ",\n  \"results\": [\n";
  bool first = true;
  for (const auto& [name, r] : rows()) {
    if (!first) j << ",\n";
    first = false;
    j << "    {\"method\": \"" << name << "\", \"cpu_us_per_frame\": " << r.cpu_us_per_frame
      << ", \"wall_us_per_frame\": " << r.wall_us_per_frame
      << ", \"rot_err_deg\": " << r.acc.rot_deg << ", \"t_err_mm\": " << r.acc.t_mm
      << ", \"mask_agreement\": " << r.acc.mask_agreement << ", \"failures\": " << r.acc.failures
      << ", \"ransac_iterations\": " << r.acc.ransac_iterations << "}";
  }
  j << "\n  ]\n}\n";
  return j.str();
}

}  // namespace
}  // namespace gazeflow

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  gazeflow::SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  std::printf("\n%-24s %12s %12s %12s %10s %11s %9s %7s\n", "method", "cpu_us/frame",
              "wall_us/frame", "rot_err_deg", "t_err_mm", "mask_agree", "failures", "iters");
  for (const auto& [name, r] : gazeflow::rows())
    std::printf("%-24s %12.1f %12.1f %12.4f %10.3f %11.4f %9.0f %7.1f\n", name.c_str(),
                r.cpu_us_per_frame, r.wall_us_per_frame, r.acc.rot_deg, r.acc.t_mm,
                r.acc.mask_agreement, r.acc.failures, r.acc.ransac_iterations);
  // A filtered run must not overwrite the full summary with a partial one.
  if (gazeflow::rows().size() != gazeflow::kBenchToRow.size()) {
    std::printf("partial run: perf/results/pose.json not written\n");
    return 0;
  }
  const std::string path = std::string(GAZEFLOW_SOURCE_DIR) + "/perf/results/pose.json";
  const gazeflow::Status st = gazeflow::write_file_atomic(path, gazeflow::summary_json());
  if (!st.ok()) {
    std::fprintf(stderr, "bench_pose: %s\n", st.message().c_str());
    return 1;
  }
  std::printf("wrote %s\n", path.c_str());
  return 0;
}
