// CPU backend of the multisize ZNCC kernel (eq. 4.7-4.9). One pass over the largest patch
// accumulates every size: the template is walked ring by ring (innermost square first),
// and the running sums are snapshotted after each ring, so square k = rings 1..k.
// Accumulators for a strip of 8*NV candidate centres stay in SIMD registers. On AVX2 the
// products are exact 16-bit integer pairs (vpmaddwd: two multiply-adds per lane); elsewhere
// a portable float path (GCC vector extensions) does the same walk.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#if defined(__AVX2__)
#include <immintrin.h>
#endif

#include "kernels/ncc.h"
#include "kernels/ncc_atlas.h"
#include "kernels/ncc_peak.h"

namespace gazeflow {
namespace {

typedef float v8f __attribute__((vector_size(32)));
typedef float v8f_u __attribute__((vector_size(32), aligned(4)));

inline v8f load8(const float* p) { return *reinterpret_cast<const v8f_u*>(p); }
inline void store8(float* p, v8f v) { *reinterpret_cast<v8f_u*>(p) = v; }

// Adds sum_{(dy,dx) in span} b(dy,dx) * a(y+dy, x+dx) for 8*NV consecutive x into acc.
// `a` points at the image sample under template column dx0 for the strip's first centre.
template <int NV>
inline void accumulate_span(const float* a, const float* b, int len, v8f* acc) {
  for (int i = 0; i < len; ++i) {
    const float t = b[i];
    const v8f tv = {t, t, t, t, t, t, t, t};
    for (int j = 0; j < NV; ++j) acc[j] += tv * load8(a + i + 8 * j);
  }
}

// Sum of a*b over every ring of the template, for one row of 8*NV centres.
// out[k][j] receives the cumulative sum over square k for centre j of the strip.
template <int NV>
void strip_sums(const float* a_centre, int stride, const NccAtlasEntry& t, float* out,
                int out_stride) {
  const int side = t.side, c = side / 2;
  v8f acc[NV];
  for (int j = 0; j < NV; ++j) acc[j] = v8f{};
  int inner = -1;  // half side of the previous (inner) square
  for (size_t k = 0; k < t.sizes.size(); ++k) {
    const int h = t.sizes[k] / 2;
    for (int dy = -h; dy <= h; ++dy) {
      const float* arow = a_centre + dy * stride;
      const float* brow = t.shifted.data() + (c + dy) * side + c;
      if (std::abs(dy) <= inner) {
        // Left and right parts of the ring on this row.
        accumulate_span<NV>(arow - h, brow - h, h - inner, acc);
        accumulate_span<NV>(arow + inner + 1, brow + inner + 1, h - inner, acc);
      } else {
        accumulate_span<NV>(arow - h, brow - h, 2 * h + 1, acc);
      }
    }
    for (int j = 0; j < NV; ++j) store8(out + k * out_stride + 8 * j, acc[j]);
    inner = h;
  }
}

#if defined(__AVX2__)
// The template walked as spans of (T[dx], T[dx+1]) int16 pairs, ring by ring.
struct PairSpan {
  int dy, dx, pairs, offset;
};
struct PairTexture {
  std::vector<PairSpan> spans;
  std::vector<int> ring_end;  // spans[ring_end[k-1] .. ring_end[k]) belong to ring k
  std::vector<int32_t> weights;
};

PairTexture make_pair_texture(const NccAtlasEntry& t) {
  PairTexture p;
  const int c = t.side / 2;
  auto add_span = [&](int dy, int dx0, int len) {
    PairSpan sp{dy, dx0, (len + 1) / 2, static_cast<int>(p.weights.size())};
    for (int i = 0; i < len; i += 2) {
      const uint16_t a = t.patch.at<uint8_t>(c + dy, c + dx0 + i);
      const uint16_t b = i + 1 < len ? t.patch.at<uint8_t>(c + dy, c + dx0 + i + 1) : 0;
      p.weights.push_back(static_cast<int32_t>(a | (uint32_t(b) << 16)));
    }
    p.spans.push_back(sp);
  };
  int inner = -1;
  for (int size : t.sizes) {
    const int h = size / 2;
    for (int dy = -h; dy <= h; ++dy) {
      if (std::abs(dy) <= inner) {
        add_span(dy, -h, h - inner);
        add_span(dy, inner + 1, h - inner);
      } else {
        add_span(dy, -h, 2 * h + 1);
      }
    }
    p.ring_end.push_back(static_cast<int>(p.spans.size()));
    inner = h;
  }
  return p;
}

// Exact sum of (I - 128) * T per square k for 8*NV centres; `pairs` holds
// ((I[x]-128), (I[x+1]-128)) int16 pairs, `centre` is the strip's first centre.
template <int NV>
void strip_sums_int(const int32_t* centre, int stride, const PairTexture& t, int32_t* out,
                    int out_stride) {
  __m256i acc[NV];
  for (int j = 0; j < NV; ++j) acc[j] = _mm256_setzero_si256();
  size_t span = 0;
  for (size_t k = 0; k < t.ring_end.size(); ++k) {
    for (; span < static_cast<size_t>(t.ring_end[k]); ++span) {
      const PairSpan& sp = t.spans[span];
      const int32_t* row = centre + sp.dy * stride + sp.dx;
      const int32_t* w = t.weights.data() + sp.offset;
      for (int p = 0; p < sp.pairs; ++p) {
        const __m256i wv = _mm256_set1_epi32(w[p]);
        for (int j = 0; j < NV; ++j) {
          const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row + 2 * p + 8 * j));
          acc[j] = _mm256_add_epi32(acc[j], _mm256_madd_epi16(v, wv));
        }
      }
    }
    for (int j = 0; j < NV; ++j)
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + k * out_stride + 8 * j), acc[j]);
  }
}
#endif

#if !defined(__AVX2__)
struct PairTexture {};  // the float path reads the atlas entry directly
PairTexture make_pair_texture(const NccAtlasEntry&) { return {}; }
#endif

struct Scratch {
  std::vector<float> region_f;    // float path: a = I - 128 over window + margins
  std::vector<int32_t> pairs;     // AVX2 path: (I[x]-128, I[x+1]-128) int16 pairs
  std::vector<float> sums_f;      // [k][Wpad] sums of one window row
  std::vector<int32_t> sums_i;
  cv::Mat isum, isqsum;           // integral images of the region (CV_64F)
  std::vector<float> combined;    // window maps
  std::vector<std::vector<float>> per_size;
};

void run_job(const cv::Mat& image, const NccAtlasEntry& t, const PairTexture& pt,
             const NccJob& job, Scratch& s, const NccRunOptions& opt, NccResult* res,
             cv::Mat* map, std::vector<cv::Mat>* size_maps) {
  *res = NccResult{};
  const int side = t.side, h = side / 2, K = static_cast<int>(t.sizes.size());
  const cv::Rect w = clip_ncc_window(job.window, image.size(), h);
  res->window = w;
  res->n_sizes = K;
  if (w.area() <= 0) return;
  res->valid = true;
  const int W = w.width, H = w.height;
  const int Wpad = (W + 7) / 8 * 8;

  // The image region the job reads, with zero padding on the right so that strips of 8
  // centres may run past the window (those lanes are discarded).
  const cv::Rect region(w.x - h, w.y - h, W + 2 * h, H + 2 * h);
  const int RW = Wpad + 2 * h;
  cv::integral(image(region), s.isum, s.isqsum, CV_64F, CV_64F);
#if defined(__AVX2__)
  s.pairs.assign(static_cast<size_t>(region.height) * RW, 0);
  for (int y = 0; y < region.height; ++y) {
    const uint8_t* src = image.ptr<uint8_t>(region.y + y) + region.x;
    int32_t* dst = s.pairs.data() + static_cast<size_t>(y) * RW;
    for (int x = 0; x < region.width; ++x) {
      const uint16_t a = static_cast<uint16_t>(src[x] - 128);
      const uint16_t b = x + 1 < region.width ? static_cast<uint16_t>(src[x + 1] - 128) : 0;
      dst[x] = static_cast<int32_t>(a | (uint32_t(b) << 16));
    }
  }
  s.sums_i.resize(static_cast<size_t>(K) * Wpad);
#else
  s.region_f.assign(static_cast<size_t>(region.height) * RW, 0.f);
  for (int y = 0; y < region.height; ++y) {
    const uint8_t* src = image.ptr<uint8_t>(region.y + y) + region.x;
    float* dst = s.region_f.data() + static_cast<size_t>(y) * RW;
    for (int x = 0; x < region.width; ++x) dst[x] = src[x] - 128.f;
  }
  s.sums_f.resize(static_cast<size_t>(K) * Wpad);
#endif

  s.combined.assign(static_cast<size_t>(W) * H, 0.f);
  s.per_size.resize(K);
  for (int k = 0; k < K; ++k) s.per_size[k].resize(static_cast<size_t>(W) * H);

  for (int y = 0; y < H; ++y) {
    const size_t centre_row = static_cast<size_t>(y + h) * RW + h;
    int x = 0;
#if defined(__AVX2__)
    // Strips of up to 6 vectors (48 centres): 6 accumulators + operands fit 16 registers.
    const int32_t* c = s.pairs.data() + centre_row;
    for (; x + 48 <= Wpad; x += 48) strip_sums_int<6>(c + x, RW, pt, s.sums_i.data() + x, Wpad);
    switch ((Wpad - x) / 8) {
      case 5: strip_sums_int<5>(c + x, RW, pt, s.sums_i.data() + x, Wpad); break;
      case 4: strip_sums_int<4>(c + x, RW, pt, s.sums_i.data() + x, Wpad); break;
      case 3: strip_sums_int<3>(c + x, RW, pt, s.sums_i.data() + x, Wpad); break;
      case 2: strip_sums_int<2>(c + x, RW, pt, s.sums_i.data() + x, Wpad); break;
      case 1: strip_sums_int<1>(c + x, RW, pt, s.sums_i.data() + x, Wpad); break;
      default: break;
    }
#else
    const float* c = s.region_f.data() + centre_row;
    for (; x + 32 <= Wpad; x += 32) strip_sums<4>(c + x, RW, t, s.sums_f.data() + x, Wpad);
    for (; x < Wpad; x += 8) strip_sums<1>(c + x, RW, t, s.sums_f.data() + x, Wpad);
#endif
    for (int k = 0; k < K; ++k) {
      const int hk = t.sizes[k] / 2;
      const double n = double(t.sizes[k]) * t.sizes[k];
      const double* sum_top = s.isum.ptr<double>(y + h - hk);
      const double* sum_bot = s.isum.ptr<double>(y + h + hk + 1);
      const double* sq_top = s.isqsum.ptr<double>(y + h - hk);
      const double* sq_bot = s.isqsum.ptr<double>(y + h + hk + 1);
      float* out = s.per_size[k].data() + static_cast<size_t>(y) * W;
      for (int xx = 0; xx < W; ++xx) {
        const int x0 = xx + h - hk, x1 = xx + h + hk + 1;
        const double si = sum_bot[x1] - sum_bot[x0] - sum_top[x1] + sum_top[x0];
        const double sii = sq_bot[x1] - sq_bot[x0] - sq_top[x1] + sq_top[x0];
        const double var_i = (n * sii - si * si) / n;  // exact for 8-bit data
        double r = 0;
        if (var_i > 0.5 / n && t.var_sum[k] > 0.5 / n) {
#if defined(__AVX2__)
          // sum I (T - mean_k) = sum (I-128) T + (128 - mean_I) sum T, all exact integers
          const double st = t.mean[k] * n;
          const double num = s.sums_i[k * Wpad + xx] + st * (128.0 - si / n);
#else
          // sum I (T - mean_k) = sum (I-128) b + 128 sum b + (c - mean_k) sum I
          const double num = s.sums_f[k * Wpad + xx] + 128.0 * t.b_sum[k] +
                             (t.centre_mean - t.mean[k]) * si;
#endif
          r = std::clamp(num / std::sqrt(t.var_sum[k] * var_i), -1.0, 1.0);
        }
        out[xx] = static_cast<float>(r);
      }
    }
  }
  for (int k = 0; k < K; ++k)
    for (size_t i = 0; i < s.combined.size(); ++i) s.combined[i] += s.per_size[k][i];

  const float* ptrs[kMaxNccSizes];
  for (int k = 0; k < K; ++k) ptrs[k] = s.per_size[k].data();
  analyse_ncc_peak(s.combined.data(), std::span<const float* const>(ptrs, K), w, res);

  if (opt.want_maps && map) cv::Mat(H, W, CV_32F, s.combined.data()).copyTo(*map);
  if (opt.want_size_maps && size_maps) {
    size_maps->resize(K);
    for (int k = 0; k < K; ++k) cv::Mat(H, W, CV_32F, s.per_size[k].data()).copyTo((*size_maps)[k]);
  }
}

class NccKernelCpu final : public NccKernel {
 public:
  const char* name() const override { return "cpu"; }
  Status add_texture(const NccTexture& t, int* id) override {
    Status s = atlas_.add(t, id);
    if (s.ok()) cache(*id);
    return s;
  }
  Status update_texture(int id, const cv::Mat& p) override {
    Status s = atlas_.update(id, p);
    if (s.ok()) cache(id);
    return s;
  }
  Status remove_texture(int id) override { return atlas_.remove(id); }

  Status run(std::span<const cv::Mat> images, std::span<const NccJob> jobs,
             std::span<NccResult> results, const NccRunOptions& opt, NccMaps* maps) override {
    if (results.size() < jobs.size())
      return Status::Error("NCC run: " + std::to_string(results.size()) + " results for " +
                           std::to_string(jobs.size()) + " jobs");
    for (size_t i = 0; i < images.size(); ++i)
      if (images[i].type() != CV_8UC1)
        return Status::Error("NCC run: image " + std::to_string(i) + " is not 8-bit grey");
    for (size_t i = 0; i < jobs.size(); ++i) {
      const NccJob& j = jobs[i];
      if (j.image < 0 || j.image >= static_cast<int>(images.size()))
        return Status::Error("NCC job " + std::to_string(i) + ": no image " + std::to_string(j.image));
      const NccAtlasEntry* t = atlas_.find(j.texture);
      if (!t)
        return Status::Error("NCC job " + std::to_string(i) + ": no texture " + std::to_string(j.texture));
      if (t->side > images[j.image].cols || t->side > images[j.image].rows)
        return Status::Error("NCC job " + std::to_string(i) + ": texture " +
                             std::to_string(t->side) + " px is larger than its image");
    }
    if (maps) {
      maps->combined.assign(jobs.size(), cv::Mat());
      maps->per_size.assign(jobs.size(), {});
    }
    tbb::parallel_for(tbb::blocked_range<size_t>(0, jobs.size()), [&](const auto& range) {
      thread_local Scratch scratch;
      for (size_t i = range.begin(); i != range.end(); ++i) {
        const NccJob& j = jobs[i];
        run_job(images[j.image], *atlas_.find(j.texture), pairs_[j.texture], j, scratch, opt,
                &results[i], maps ? &maps->combined[i] : nullptr,
                maps ? &maps->per_size[i] : nullptr);
      }
    });
    return Status::Ok();
  }

 private:
  void cache(int id) {
    if (static_cast<int>(pairs_.size()) <= id) pairs_.resize(id + 1);
    pairs_[id] = make_pair_texture(*atlas_.find(id));
  }
  NccAtlas atlas_;
  std::vector<PairTexture> pairs_;  // per atlas id: the template as the SIMD loop reads it
};

}  // namespace

std::unique_ptr<NccKernel> make_ncc_kernel_cpu() { return std::make_unique<NccKernelCpu>(); }

}  // namespace gazeflow
