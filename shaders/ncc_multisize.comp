// Multisize ZNCC (thesis §4.1.2, eq. 4.7): each invocation scores a strip of kStrip adjacent
// candidate centres of one job at every concentric size, in one pass over the largest patch.
//
// Per patch row the strip keeps the kStrip image pixels under the current template column
// in registers and slides them one column at a time: each template pixel (the same for the
// whole workgroup) is loaded once and multiplied into kStrip candidates, and each image pixel
// is loaded once per row instead of once per candidate. Only sum I*T runs per pixel; sum I
// and sum I^2 come from running prefix sums, read at the ends of each ring segment. The rings
// of the sizes (the s_k square minus the s_{k-1} square) cut a row into at most 2K-1 column
// segments whose bounds are the same for every invocation, so no per-pixel branch remains.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(constant_id = 0) const uint kGroup = 64;  // invocations per workgroup
layout(constant_id = 1) const uint kStrip = 8;   // adjacent candidates per invocation
layout(local_size_x_id = 0, local_size_y = 1, local_size_z = 1) in;

struct Job {
  uvec4 image;   // first byte, row pitch (a multiple of 4), height, first byte of the texture
  uvec4 shape;   // patch side S, number of sizes K, first float of the output, unused
  ivec4 window;  // clipped candidate centres: x, y, width, height
  uvec4 sizes;   // s_k, odd and ascending; s_{K-1} = S
  uvec4 sum_t;   // sum of T over the s_k square
  vec4 var_t;    // n*sum(T^2) - (sum T)^2 over the s_k square (an exact integer)
};

layout(std430, binding = 0) readonly buffer Images { uint images[]; };
layout(std430, binding = 1) readonly buffer Atlas { uint atlas[]; };
layout(std430, binding = 2) readonly buffer Jobs { Job jobs[]; };
// A tile: job, first candidate x and row of the tile (window coordinates), strips per row.
layout(std430, binding = 3) readonly buffer Tiles { uvec4 tiles[]; };
// Per job: the combined map r (eq. 4.7), then the map r_k of every size.
layout(std430, binding = 4) writeonly buffer Maps { float maps[]; };

layout(push_constant) uniform Push { uint n_tiles; } pc;

// Per ring k and candidate j: sum I*T, sum I, sum I^2 (exact: 255^2 * 255^2 < 2^32).
uint it0[kStrip], it1[kStrip], it2[kStrip], it3[kStrip];
uint si0[kStrip], si1[kStrip], si2[kStrip], si3[kStrip];
uint sii0[kStrip], sii1[kStrip], sii2[kStrip], sii3[kStrip];
uint w[kStrip];        // pixels of the current row under column c, for candidates 0..kStrip-1
uint run_i, run_ii;    // sum I and sum I^2 of the row's pixels left of the window
uint row, trow;        // first byte of the current image row and template row
uint word;             // the image word holding the next pixel to enter the window

// The template pixel of column c times the strip's pixels.
#define GF_MAC(k, c)                                   \
  {                                                    \
    const uint T = GF_BYTE(atlas, trow + (c));         \
    for (uint j = 0u; j < kStrip; ++j) it##k[j] += w[j] * T; \
  }

// Slides the window one column right, past column c. The entering pixel comes from `word`,
// reloaded every fourth column: rows are word-aligned and strips start 8 pixels apart, so the
// reload falls on the same columns for the whole workgroup.
#define GF_ADVANCE(c)                                          \
  {                                                            \
    run_i += w[0];                                             \
    run_ii += w[0] * w[0];                                     \
    for (uint j = 0u; j + 1u < kStrip; ++j) w[j] = w[j + 1u];  \
    const uint at = row + (c) + kStrip;                        \
    if ((at & 3u) == 0u) word = images[at >> 2u];              \
    w[kStrip - 1u] = (word >> ((at & 3u) * 8u)) & 0xFFu;       \
  }

// Columns [c0, c1] of the row, all in ring k: candidate j's sum over them is the difference
// of the row's prefix sums at c1 + j + 1 and c0 + j.
#define GF_SEGMENT(k, c0, c1)                             \
  {                                                       \
    uint p = run_i, p2 = run_ii;                          \
    for (uint j = 0u; j < kStrip; ++j) {                  \
      si##k[j] -= p;                                      \
      sii##k[j] -= p2;                                    \
      p += w[j];                                          \
      p2 += w[j] * w[j];                                  \
    }                                                     \
    for (uint c = (c0); c < (c1); ++c) {                  \
      GF_MAC(k, c)                                        \
      GF_ADVANCE(c)                                       \
    }                                                     \
    GF_MAC(k, (c1))                                       \
    p = run_i;                                            \
    p2 = run_ii;                                          \
    for (uint j = 0u; j < kStrip; ++j) {                  \
      p += w[j];                                          \
      p2 += w[j] * w[j];                                  \
      si##k[j] += p;                                      \
      sii##k[j] += p2;                                    \
    }                                                     \
    GF_ADVANCE((c1))                                      \
  }

// The left and right parts of ring k (> the row's innermost ring), and the whole row of it.
#define GF_LEFT(k) \
  if (k0 < (k) && (k) < K) GF_SEGMENT(k, uint(hs - h[k]), uint(hs - h[(k) - 1] - 1))
#define GF_RIGHT(k) \
  if (k0 < (k) && (k) < K) GF_SEGMENT(k, uint(hs + h[(k) - 1] + 1), uint(hs + h[k]))
#define GF_CENTRE(k) \
  if (k0 == (k)) GF_SEGMENT(k, uint(hs - h[k]), uint(hs + h[k]))

void main() {
  const uint tile = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  if (tile >= pc.n_tiles) return;
  const uvec4 t = tiles[tile];
  const Job job = jobs[t.x];
  const uint gx = t.w;
  const uint lid = gl_LocalInvocationID.x;
  const int cx0 = int(t.y + (lid % gx) * kStrip);  // first candidate of the strip
  const int cy = int(t.z + lid / gx);
  // No shared memory and no barrier: invocations past the window simply stop.
  if (lid >= (kGroup / gx) * gx || cx0 >= job.window.z || cy >= job.window.w) return;

  const uint S = job.shape.x;
  const uint K = job.shape.y;
  const int hs = int(S / 2u);
  int h[4];
  for (uint k = 0u; k < 4u; ++k) h[k] = int(job.sizes[k] / 2u);
  const uint pitch = job.image.y;
  // Top-left pixel of the largest patch of the strip's first candidate.
  const uint origin = job.image.x + uint(job.window.y + cy - hs) * pitch +
                      uint(job.window.x + cx0 - hs);

  for (uint j = 0u; j < kStrip; ++j) {
    it0[j] = 0u; it1[j] = 0u; it2[j] = 0u; it3[j] = 0u;
    si0[j] = 0u; si1[j] = 0u; si2[j] = 0u; si3[j] = 0u;
    sii0[j] = 0u; sii1[j] = 0u; sii2[j] = 0u; sii3[j] = 0u;
  }
  for (uint r = 0u; r < S; ++r) {
    row = origin + r * pitch;
    trow = job.image.w + r * S;
    run_i = 0u;
    run_ii = 0u;
    for (uint j = 0u; j < kStrip; ++j) w[j] = GF_BYTE(images, row + j);
    word = images[(row + kStrip) >> 2u];
    // The innermost ring whose square holds this row; left to right, the row crosses the
    // outer rings' left parts, that ring whole, and the outer rings' right parts.
    const int a = abs(int(r) - hs);
    const uint k0 = a <= h[0] ? 0u : a <= h[1] ? 1u : a <= h[2] ? 2u : 3u;
    GF_LEFT(3)
    GF_LEFT(2)
    GF_LEFT(1)
    GF_CENTRE(0)
    GF_CENTRE(1)
    GF_CENTRE(2)
    GF_CENTRE(3)
    GF_RIGHT(1)
    GF_RIGHT(2)
    GF_RIGHT(3)
  }

  // Rings -> squares, then the zero-mean template form (eq. 4.7 per size):
  // r_k = (n sum IT - sum I sum T) / sqrt((n sum I^2 - (sum I)^2) (n sum T^2 - (sum T)^2)).
  const uint plane = uint(job.window.z * job.window.w);
  for (uint j = 0u; j < kStrip; ++j) {
    if (cx0 + int(j) >= job.window.z) break;
    const uint at = job.shape.z + uint(cy * job.window.z + cx0) + j;
    const uint rit[4] = uint[4](it0[j], it1[j], it2[j], it3[j]);
    const uint ri[4] = uint[4](si0[j], si1[j], si2[j], si3[j]);
    const uint rii[4] = uint[4](sii0[j], sii1[j], sii2[j], sii3[j]);
    uint sit = 0u, si = 0u, sii = 0u;
    float combined = 0.0;
    for (uint k = 0u; k < K; ++k) {
      sit += rit[k];
      si += ri[k];
      sii += rii[k];
      const uint n = job.sizes[k] * job.sizes[k];
      const float num = gf_diff64(gf_mul64(n, sit), gf_mul64(si, job.sum_t[k]));
      const float var_i = gf_diff64(gf_mul64(n, sii), gf_mul64(si, si));
      const float var_t = job.var_t[k];
      // A flat patch or image square (sum of squared deviations < 1e-3) scores 0.
      float score = 0.0;
      if (var_i >= 1e-3 * float(n) && var_t >= 1e-3 * float(n))
        score = clamp(num / (sqrt(var_i) * sqrt(var_t)), -1.0, 1.0);
      maps[at + (k + 1u) * plane] = score;
      combined += score;
    }
    maps[at] = combined;
  }
}
