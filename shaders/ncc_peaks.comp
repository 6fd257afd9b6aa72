// Peak analysis of the multisize ZNCC maps on the device (eq. 4.8), so that a run reads
// back a few hundred bytes per job instead of its (1 + K) maps: one workgroup per job finds,
// for the sum over the j + 1 smallest sizes (j < K), the argmax (ties to the first candidate
// in row-major order, as the host's analysis), every size's own argmax within
// kNccSizePeakRadius of it, and the best other local maximum of the full sum. It returns
// the map values around each argmax; the sub-pixel parabola — a division, which Vulkan does
// not round exactly — is fitted on the host by the CPU backend's code (kernels/ncc_peak.h).
#version 450

layout(constant_id = 0) const uint kGroup = 64;
layout(constant_id = 1) const int kRadius = 3;  // kNccSizePeakRadius
layout(local_size_x_id = 0, local_size_y = 1, local_size_z = 1) in;

struct Job {  // as in ncc_multisize.comp
  uvec4 image;
  uvec4 shape;   // S, K, first float of the job's maps, unused
  ivec4 window;  // x, y, width, height
  uvec4 sizes;
  uvec4 sum_t;
  vec4 var_t;
};

// Per argmax: its index in the window and the map at it, left, right, above and below
// (0 off the window; the host's fit does not read those).
struct Fit {
  uint index;
  float v[5];
};
// Per prefix j: the sum's argmax, r_k there for every size, and every size's own argmax.
struct Prefix {
  Fit sum;
  float size_scores[4];
  Fit size_peaks[4];
};
struct Record {
  Prefix prefix[4];
  float second;  // best local maximum of r > 1 px (Chebyshev) from its argmax; -inf if none
  uint pad[3];
};

layout(std430, binding = 0) readonly buffer Jobs { Job jobs[]; };
layout(std430, binding = 1) readonly buffer Maps { float maps[]; };
layout(std430, binding = 2) writeonly buffer Records { Record records[]; };

layout(push_constant) uniform Push { uint n_jobs; } pc;

shared float s_value[4][kGroup];
shared uint s_index[4][kGroup];
shared uint s_best[4];

uint base, plane, K;
int W, H;

// The sum over sizes 0..j at candidate i, added in size order like the host's partial sums;
// the full sum is the combined map itself.
float prefix_at(uint j, uint i) {
  if (j + 1u == K) return maps[base + i];
  precise float p = maps[base + plane + i];
  for (uint k = 1u; k <= j; ++k) p += maps[base + (k + 1u) * plane + i];
  return p;
}

float size_at(uint k, uint i) { return maps[base + (k + 1u) * plane + i]; }

// Reduction helper: (v, i) beats (bv, bi) when larger, or equal and earlier.
bool beats(float v, uint i, float bv, uint bi) { return v > bv || (v == bv && i < bi); }

void main() {
  const uint job_index = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  if (job_index >= pc.n_jobs) return;  // uniform per workgroup: no barrier is skipped
  const Job job = jobs[job_index];
  const uint lid = gl_LocalInvocationID.x;
  K = job.shape.y;
  base = job.shape.z;
  W = job.window.z;
  H = job.window.w;
  plane = uint(W * H);

  // 1. Every prefix's argmax: a strided scan, then a tree reduction in shared memory.
  float bv[4] = float[4](-1e30, -1e30, -1e30, -1e30);
  uint bi[4] = uint[4](0xFFFFFFFFu, 0xFFFFFFFFu, 0xFFFFFFFFu, 0xFFFFFFFFu);
  for (uint i = lid; i < plane; i += kGroup) {
    for (uint j = 0u; j < K; ++j) {
      const float v = prefix_at(j, i);
      if (beats(v, i, bv[j], bi[j])) {
        bv[j] = v;
        bi[j] = i;
      }
    }
  }
  for (uint j = 0u; j < 4u; ++j) {
    s_value[j][lid] = bv[j];
    s_index[j][lid] = bi[j];
  }
  barrier();
  for (uint step = kGroup / 2u; step > 0u; step >>= 1u) {
    if (lid < step)
      for (uint j = 0u; j < 4u; ++j)
        if (beats(s_value[j][lid + step], s_index[j][lid + step], s_value[j][lid], s_index[j][lid])) {
          s_value[j][lid] = s_value[j][lid + step];
          s_index[j][lid] = s_index[j][lid + step];
        }
    barrier();
  }
  if (lid < 4u) s_best[lid] = s_index[lid][0];
  barrier();

  // 2. The second local maximum of the full sum, > 1 px from its argmax.
  const uint best = s_best[K - 1u];
  const int px = int(best) % W, py = int(best) / W;
  float second = -1.0 / 0.0;
  for (uint i = lid; i < plane; i += kGroup) {
    const int x = int(i) % W, y = int(i) / W;
    if (max(abs(x - px), abs(y - py)) <= 1) continue;
    const float v = maps[base + i];
    if (v <= second) continue;
    bool is_max = true;
    for (int yy = max(0, y - 1); yy <= min(H - 1, y + 1); ++yy)
      for (int xx = max(0, x - 1); xx <= min(W - 1, x + 1); ++xx)
        if (maps[base + uint(yy * W + xx)] > v) is_max = false;
    if (is_max) second = v;
  }
  barrier();  // s_value[0] is reused
  s_value[0][lid] = second;
  barrier();
  for (uint step = kGroup / 2u; step > 0u; step >>= 1u) {
    if (lid < step) s_value[0][lid] = max(s_value[0][lid], s_value[0][lid + step]);
    barrier();
  }

  // 3. Per prefix j (invocation j): the values for the fits, and every size's own argmax
  // near the sum's, scanned in row-major order like the host.
  if (lid < K) {
    const uint j = lid;
    const uint b = s_best[j];
    const int bx = int(b) % W, by = int(b) / W;
    records[job_index].prefix[j].sum.index = b;
    records[job_index].prefix[j].sum.v[0] = prefix_at(j, b);
    records[job_index].prefix[j].sum.v[1] = bx > 0 ? prefix_at(j, b - 1u) : 0.0;
    records[job_index].prefix[j].sum.v[2] = bx < W - 1 ? prefix_at(j, b + 1u) : 0.0;
    records[job_index].prefix[j].sum.v[3] = by > 0 ? prefix_at(j, b - uint(W)) : 0.0;
    records[job_index].prefix[j].sum.v[4] = by < H - 1 ? prefix_at(j, b + uint(W)) : 0.0;
    for (uint k = 0u; k < 4u; ++k) {
      if (k >= K) {
        records[job_index].prefix[j].size_scores[k] = 0.0;
        records[job_index].prefix[j].size_peaks[k].index = 0xFFFFFFFFu;
        continue;
      }
      records[job_index].prefix[j].size_scores[k] = size_at(k, b);
      const int x0 = max(0, bx - kRadius), x1 = min(W - 1, bx + kRadius);
      const int y0 = max(0, by - kRadius), y1 = min(H - 1, by + kRadius);
      uint q = uint(y0 * W + x0);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x)
          if (size_at(k, uint(y * W + x)) > size_at(k, q)) q = uint(y * W + x);
      const int qx = int(q) % W, qy = int(q) / W;
      records[job_index].prefix[j].size_peaks[k].index = q;
      records[job_index].prefix[j].size_peaks[k].v[0] = size_at(k, q);
      records[job_index].prefix[j].size_peaks[k].v[1] = qx > 0 ? size_at(k, q - 1u) : 0.0;
      records[job_index].prefix[j].size_peaks[k].v[2] = qx < W - 1 ? size_at(k, q + 1u) : 0.0;
      records[job_index].prefix[j].size_peaks[k].v[3] = qy > 0 ? size_at(k, q - uint(W)) : 0.0;
      records[job_index].prefix[j].size_peaks[k].v[4] = qy < H - 1 ? size_at(k, q + uint(W)) : 0.0;
    }
  }
  if (lid == 0u) records[job_index].second = s_value[0][0];
}
