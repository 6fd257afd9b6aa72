// Multisize ZNCC batch kernel (thesis §4.1.2, eq. 4.7-4.9): many (image, texture, window)
// jobs in one call, per-size ZNCC maps summed into r = sum_k r_k, argmax with sub-pixel fit.
#pragma once
#include <array>
#include <memory>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "base/status.h"

namespace gazeflow {

// At most this many concentric sizes per texture (the thesis uses three).
inline constexpr int kMaxNccSizes = 4;

// Half side (px) of the square around a peak in which NccPeak::size_peaks looks for each
// size's own maximum.
inline constexpr int kNccSizePeakRadius = 3;

// One texture of the atlas: a square CV_8UC1 patch of side sizes.back(), centred on the
// feature, matched at every size in `sizes` (odd, ascending, concentric).
struct NccTexture {
  cv::Mat patch;
  std::vector<int> sizes;
};

// A job: correlate texture `texture` over candidate centres `window` of image `image`.
struct NccJob {
  int image = 0;    // index into the images passed to run()
  int texture = 0;  // atlas id returned by add_texture()
  cv::Rect window;  // candidate centres (pixel coordinates of the patch centre)
};

// The peak of a partial sum r_1 + ... + r_j over the j smallest sizes (eq. 4.7-4.8 on
// those sizes only), with where each size's own map peaks near it.
struct NccPeak {
  cv::Point peak{-1, -1};        // integer argmax, image coordinates
  cv::Point2f subpixel{-1, -1};  // parabolic refinement, as NccResult::subpixel
  float score = 0;               // r_1 + ... + r_j at peak
  std::array<float, kMaxNccSizes> size_scores{};  // r_k at peak, for every size k
  // Per size k: sub-pixel argmax of r_k alone within kNccSizePeakRadius px (Chebyshev) of
  // peak. On the border of that square it means r_k has no maximum near this peak.
  std::array<cv::Point2f, kMaxNccSizes> size_peaks{};
};

struct NccResult {
  // False when no candidate centre remains after clipping (the largest patch must fit).
  bool valid = false;
  cv::Rect window;               // the clipped window actually searched
  cv::Point peak{-1, -1};        // integer argmax of r (eq. 4.8), image coordinates
  cv::Point2f subpixel{-1, -1};  // peak refined by a parabola through r in x and in y
  float score = 0;               // r at the peak: sum of per-size scores, in [-K, K]
  int n_sizes = 0;
  std::array<float, kMaxNccSizes> size_scores{};  // r_k at the peak (for eq. 4.9)
  // Peak over the best other local maximum of r (> 1 px away); +inf when there is none
  // or it is <= 0. Large means unambiguous.
  float peak_ratio = 0;
  // prefix_peaks[j]: the peak of the sum over the j+1 smallest sizes (j < n_sizes), so that
  // a caller can check that the sizes agree and fall back to the smaller ones at depth
  // edges; prefix_peaks[n_sizes-1] repeats peak, subpixel, score and size_scores above.
  std::array<NccPeak, kMaxNccSizes> prefix_peaks{};
};

// Optional per-job maps, shaped like the clipped window (rows = window.height).
struct NccMaps {
  std::vector<cv::Mat> combined;               // CV_32F, r
  std::vector<std::vector<cv::Mat>> per_size;  // [job][k] CV_32F, r_k
};

struct NccRunOptions {
  bool want_maps = false;      // fill NccMaps::combined
  bool want_size_maps = false; // also fill NccMaps::per_size
};

// A batch submitted to a kernel and not yet collected (NccKernel::submit / collect).
struct NccTicket {
  int slot = -1;  // the kernel's in-flight slot; -1: the batch already ran in submit()
};

// Zero-variance patches or image regions score 0 (never NaN). Scores follow
// cv::matchTemplate(TM_CCOEFF_NORMED) per size.
class NccKernel {
 public:
  virtual ~NccKernel() = default;
  virtual const char* name() const = 0;

  // Texture atlas. Textures stay resident (on the device) until replaced or removed;
  // only changed textures are re-uploaded. Errors name the problem (size, type).
  virtual Status add_texture(const NccTexture& texture, int* id) = 0;
  virtual Status update_texture(int id, const cv::Mat& patch) = 0;
  virtual Status remove_texture(int id) = 0;

  // Runs every job in one batch; results[i] answers jobs[i]. Images are CV_8UC1 and are
  // uploaded once per call. A texture larger than its image is an error for the batch.
  virtual Status run(std::span<const cv::Mat> images, std::span<const NccJob> jobs,
                     std::span<NccResult> results, const NccRunOptions& options = {},
                     NccMaps* maps = nullptr) = 0;

  // The pipelined host (docs/backends.md): submit() checks a batch and starts it; collect()
  // blocks until it has run and fills the `results` (and `maps`) given to submit(), whose
  // storage must stay alive and untouched until then. The images may go once submit()
  // returns. At most max_in_flight() batches are submitted and not yet collected (one more
  // is an error). collect() may run on another thread, at the same time as submit() and the
  // texture calls (it reads only its batch's own buffers); every other call is one thread at
  // a time. A texture changed after submit() is not seen by that batch. Each ticket is
  // collected once. The default runs the batch inside submit(): a CPU kernel has no device
  // to overlap with.
  virtual int max_in_flight() const { return 1; }
  virtual Status submit(std::span<const cv::Mat> images, std::span<const NccJob> jobs,
                        std::span<NccResult> results, const NccRunOptions& options,
                        NccMaps* maps, NccTicket* ticket) {
    ticket->slot = -1;
    return run(images, jobs, results, options, maps);
  }
  virtual Status collect(NccTicket* ticket) {
    ticket->slot = -1;
    return Status::Ok();
  }
};

// The portable, vectorised CPU implementation (always available).
std::unique_ptr<NccKernel> make_ncc_kernel_cpu();
// The OpenCV reference: cv::matchTemplate(TM_CCOEFF_NORMED) per size, summed. Slow; for
// tests and benchmarks.
std::unique_ptr<NccKernel> make_ncc_kernel_opencv();

}  // namespace gazeflow
