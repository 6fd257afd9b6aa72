// NccResult from the device's peak record: the same fit and ratio as kernels/ncc_peak.cc.
#include "kernels/vk/peak_record.h"

#include <limits>

#include "kernels/ncc_peak.h"

namespace gazeflow::vk {
namespace {

cv::Point2f fit(const PeakFit& f, const cv::Rect& w) {
  const int px = static_cast<int>(f.index) % w.width, py = static_cast<int>(f.index) / w.width;
  float dx = 0, dy = 0;
  if (px > 0 && px < w.width - 1) dx = ncc_parabola_offset(f.v[1], f.v[0], f.v[2]);
  if (py > 0 && py < w.height - 1) dy = ncc_parabola_offset(f.v[3], f.v[0], f.v[4]);
  return {(w.x + px) + dx, (w.y + py) + dy};
}

NccPeak peak_of(const PeakPrefix& p, const cv::Rect& w, int n_sizes) {
  NccPeak out;
  const int i = static_cast<int>(p.sum.index);
  out.peak = {w.x + i % w.width, w.y + i / w.width};
  out.subpixel = fit(p.sum, w);
  out.score = p.sum.v[0];
  out.size_scores.fill(0);
  out.size_peaks.fill(cv::Point2f(-1, -1));
  for (int k = 0; k < n_sizes; ++k) {
    out.size_scores[k] = p.size_scores[k];
    out.size_peaks[k] = fit(p.size_peaks[k], w);
  }
  return out;
}

}  // namespace

void result_from_record(const PeakRecord& record, const cv::Rect& window, int n_sizes,
                        NccResult* out) {
  out->n_sizes = n_sizes;
  out->prefix_peaks.fill(NccPeak{});
  for (int j = 0; j < n_sizes; ++j) out->prefix_peaks[j] = peak_of(record.prefix[j], window, n_sizes);
  if (n_sizes == 0) return;
  const NccPeak& all = out->prefix_peaks[n_sizes - 1];
  out->peak = all.peak;
  out->subpixel = all.subpixel;
  out->score = all.score;
  out->size_scores = all.size_scores;
  const float second = record.second;
  out->peak_ratio = second > 0 ? all.score / second : std::numeric_limits<float>::infinity();
}

}  // namespace gazeflow::vk
