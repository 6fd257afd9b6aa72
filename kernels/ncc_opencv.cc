// The reference NCC backend: what a user would write with OpenCV - one
// cv::matchTemplate(TM_CCOEFF_NORMED) call per size per job, summed (eq. 4.7).
// Used by the equivalence tests and as the baseline of perf/bench_kernels.
#include <string>

#include <opencv2/imgproc.hpp>

#include "kernels/ncc.h"
#include "kernels/ncc_atlas.h"
#include "kernels/ncc_peak.h"

namespace gazeflow {
namespace {

class NccKernelOpenCv final : public NccKernel {
 public:
  const char* name() const override { return "opencv"; }
  Status add_texture(const NccTexture& t, int* id) override { return atlas_.add(t, id); }
  Status update_texture(int id, const cv::Mat& p) override { return atlas_.update(id, p); }
  Status remove_texture(int id) override { return atlas_.remove(id); }

  Status run(std::span<const cv::Mat> images, std::span<const NccJob> jobs,
             std::span<NccResult> results, const NccRunOptions& opt, NccMaps* maps) override {
    if (maps) {
      maps->combined.assign(jobs.size(), cv::Mat());
      maps->per_size.assign(jobs.size(), {});
    }
    for (size_t i = 0; i < jobs.size(); ++i) {
      const NccJob& j = jobs[i];
      const NccAtlasEntry* t = atlas_.find(j.texture);
      if (j.image < 0 || j.image >= static_cast<int>(images.size()) || !t)
        return Status::Error("NCC job " + std::to_string(i) + ": bad image or texture");
      const cv::Mat& img = images[j.image];
      if (t->side > img.cols || t->side > img.rows)
        return Status::Error("NCC job " + std::to_string(i) + ": texture larger than its image");
      NccResult& r = results[i];
      r = NccResult{};
      const int h = t->side / 2, K = static_cast<int>(t->sizes.size());
      r.window = clip_ncc_window(j.window, img.size(), h);
      r.n_sizes = K;
      if (r.window.area() <= 0) continue;
      r.valid = true;
      cv::Mat combined = cv::Mat::zeros(r.window.size(), CV_32F);
      std::vector<cv::Mat> per(K);
      const float* ptrs[kMaxNccSizes];
      for (int k = 0; k < K; ++k) {
        const int hk = t->sizes[k] / 2;
        const cv::Mat templ = t->patch(cv::Rect(h - hk, h - hk, t->sizes[k], t->sizes[k]));
        const cv::Rect area(r.window.x - hk, r.window.y - hk, r.window.width + 2 * hk,
                            r.window.height + 2 * hk);
        cv::matchTemplate(img(area), templ, per[k], cv::TM_CCOEFF_NORMED);
        combined += per[k];
        ptrs[k] = per[k].ptr<float>();
      }
      analyse_ncc_peak(combined.ptr<float>(), std::span<const float* const>(ptrs, K), r.window, &r);
      if (maps && opt.want_maps) maps->combined[i] = combined;
      if (maps && opt.want_size_maps) maps->per_size[i] = per;
    }
    return Status::Ok();
  }

 private:
  NccAtlas atlas_;
};

}  // namespace

std::unique_ptr<NccKernel> make_ncc_kernel_opencv() { return std::make_unique<NccKernelOpenCv>(); }

}  // namespace gazeflow
