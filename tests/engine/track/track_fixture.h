// Fixtures for the tracking-part tests: a small face model on the shared converged rig, a
// textured image pair rendered from it, and a kernel wrapper that counts and fails atlas calls.
#pragma once
#include <atomic>
#include <memory>

#include <opencv2/imgproc.hpp>

#include "engine/model/face_model.h"
#include "engine/pose/pose.h"
#include "kernels/ncc.h"
#include "tests/engine/test_rig.h"

namespace gazeflow::testing {

// Five features on a face-sized cylinder (r = 80 mm) 750 mm in front of the right camera,
// each with the two creation textures (random patches of side `side`).
inline FaceModel small_face_model(int side = 61) {
  FaceModel m;
  m.centre_in_cam = {0, 0, 750};
  cv::RNG rng(7);
  for (int i = 0; i < 5; ++i) {
    const double a = (-40.0 + 20.0 * i) * CV_PI / 180;
    Feature f;
    f.position = {80 * std::sin(a), -30.0 + 15 * i, -80 * std::cos(a)};
    f.azimuth_deg = m.azimuth_deg(f.position);
    f.limits = m.occlusion_limits(f.position);
    for (Camera c : {Camera::kRight, Camera::kLeft}) {
      Texture t;
      t.patch.create(side, side, CV_8UC1);
      rng.fill(t.patch, cv::RNG::UNIFORM, 0, 256);
      t.camera = c;
      t.frame = 0;
      t.right_from_model = m.initial_pose();
      f.cluster.push_back(t);
    }
    m.add_feature(std::move(f));
  }
  return m;
}

// Forwards to another kernel, counting atlas calls; add_texture fails after `fail_after` adds.
class AtlasCountingKernel final : public NccKernel {
 public:
  explicit AtlasCountingKernel(NccKernel& inner, int fail_after = -1)
      : inner_(inner), fail_after_(fail_after) {}
  const char* name() const override { return "counting"; }
  Status add_texture(const NccTexture& t, int* id) override {
    if (fail_after_ >= 0 && adds >= fail_after_) return Status::Error("atlas full");
    ++adds;
    return inner_.add_texture(t, id);
  }
  Status update_texture(int id, const cv::Mat& p) override {
    ++updates;
    return inner_.update_texture(id, p);
  }
  Status remove_texture(int id) override {
    ++removes;
    return inner_.remove_texture(id);
  }
  Status run(std::span<const cv::Mat> images, std::span<const NccJob> jobs,
             std::span<NccResult> results, const NccRunOptions& options = {},
             NccMaps* maps = nullptr) override {
    return inner_.run(images, jobs, results, options, maps);
  }
  int adds = 0, updates = 0, removes = 0;

 private:
  NccKernel& inner_;
  int fail_after_;
};

}  // namespace gazeflow::testing
