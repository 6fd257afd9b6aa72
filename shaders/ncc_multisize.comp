// Multisize ZNCC (thesis §4.1.2, eq. 4.7): each invocation scores a strip of kStrip adjacent
// candidate centres of one job at every concentric size, in one pass over the largest patch.
//
// The sizes' rings (the s_k square minus the s_{k-1} square) are summed one after the
// other; a ring cuts each of its rows into one or two column segments whose bounds are the
// same for every invocation, so no per-pixel branch remains. Along a segment the strip keeps
// the kStrip image pixels under the current template column in registers and slides them
// one column at a time: each template pixel (the same for the whole workgroup) is loaded
// once and multiplied into kStrip candidates, and each image pixel is loaded once. Only
// sum I*T runs per pixel; sum I and sum I^2 come from running prefix sums, read at the
// segment's ends.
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

// Per candidate j, over the ring being summed: sum I*T, sum I, sum I^2 (exact: 255^2 * 255^2
// < 2^32). One ring at a time, so that these are all the per-lane state of the hot loop:
// llvmpipe keeps each in a vector register, and 4 rings of them spilled (docs/backends.md).
uint it[kStrip], si[kStrip], sii[kStrip];
uint w[kStrip];        // pixels of the current row under column c, for candidates 0..kStrip-1
uint run_i, run_ii;    // sum I and sum I^2 of the segment's pixels left of the window
uint row, trow;        // first byte of the current image row and template row
uint word;             // the image word holding the next pixel to enter the window

// The template pixel of column c times the strip's pixels.
#define GF_MAC(c)                                             \
  {                                                           \
    const uint T = GF_BYTE(atlas, trow + (c));                \
    for (uint j = 0u; j < kStrip; ++j) it[j] += w[j] * T;     \
  }

// Slides the window one column right, past column c. The entering pixel comes from `word`,
// reloaded whenever it crosses into the next word.
#define GF_ADVANCE(c)                                          \
  {                                                            \
    run_i += w[0];                                             \
    run_ii += w[0] * w[0];                                     \
    for (uint j = 0u; j + 1u < kStrip; ++j) w[j] = w[j + 1u];  \
    const uint at = row + (c) + kStrip;                        \
    if ((at & 3u) == 0u) word = images[at >> 2u];              \
    w[kStrip - 1u] = (word >> ((at & 3u) * 8u)) & 0xFFu;       \
  }

// Columns [c0, c1] of the current row, all in the ring being summed: candidate j's sums of
// I and I^2 over them are the difference of the segment's prefix sums at c1 + j + 1 and j.
void segment(uint c0, uint c1) {
  for (uint j = 0u; j < kStrip; ++j) w[j] = GF_BYTE(images, row + c0 + j);
  word = images[(row + c0 + kStrip) >> 2u];
  run_i = 0u;
  run_ii = 0u;
  uint p = 0u, p2 = 0u;
  for (uint j = 0u; j < kStrip; ++j) {
    si[j] -= p;
    sii[j] -= p2;
    p += w[j];
    p2 += w[j] * w[j];
  }
  for (uint c = c0; c < c1; ++c) {
    GF_MAC(c)
    GF_ADVANCE(c)
  }
  GF_MAC(c1)
  p = run_i;
  p2 = run_ii;
  for (uint j = 0u; j < kStrip; ++j) {
    p += w[j];
    p2 += w[j] * w[j];
    si[j] += p;
    sii[j] += p2;
  }
}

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
  const uint pitch = job.image.y;
  // Top-left pixel of the largest patch of the strip's first candidate.
  const uint origin = job.image.x + uint(job.window.y + cy - hs) * pitch +
                      uint(job.window.x + cx0 - hs);
  const uint plane = uint(job.window.z * job.window.w);
  const uint at0 = job.shape.z + uint(cy * job.window.z + cx0);

  // Square sums so far (rings 0..k) and the combined score, per candidate.
  uint qit[kStrip], qi[kStrip], qii[kStrip];
  float combined[kStrip];
  for (uint j = 0u; j < kStrip; ++j) {
    qit[j] = 0u; qi[j] = 0u; qii[j] = 0u;
    combined[j] = 0.0;
  }
  int inner = -1;  // half side of the previous square (-1: none)
  for (uint k = 0u; k < K; ++k) {
    const int hk = int(job.sizes[k] / 2u);
    for (uint j = 0u; j < kStrip; ++j) {
      it[j] = 0u; si[j] = 0u; sii[j] = 0u;
    }
    // Ring k: the rows of the s_k square; on those crossing the s_{k-1} square only its
    // left and right parts.
    for (int r = hs - hk; r <= hs + hk; ++r) {
      row = origin + uint(r) * pitch;
      trow = job.image.w + uint(r) * S;
      if (abs(r - hs) <= inner) {
        segment(uint(hs - hk), uint(hs - inner - 1));
        segment(uint(hs + inner + 1), uint(hs + hk));
      } else {
        segment(uint(hs - hk), uint(hs + hk));
      }
    }
    inner = hk;
    // Ring -> square, then the zero-mean template form (eq. 4.7 per size):
    // r_k = (n sum IT - sum I sum T) / sqrt((n sum I^2 - (sum I)^2) (n sum T^2 - (sum T)^2)).
    const uint n = job.sizes[k] * job.sizes[k];
    const float var_t = job.var_t[k];
    for (uint j = 0u; j < kStrip; ++j) {
      qit[j] += it[j];
      qi[j] += si[j];
      qii[j] += sii[j];
      if (cx0 + int(j) >= job.window.z) continue;
      const float num = gf_diff64(gf_mul64(n, qit[j]), gf_mul64(qi[j], job.sum_t[k]));
      const float var_i = gf_diff64(gf_mul64(n, qii[j]), gf_mul64(qi[j], qi[j]));
      // A flat patch or image square (sum of squared deviations < 1e-3) scores 0.
      float score = 0.0;
      if (var_i >= 1e-3 * float(n) && var_t >= 1e-3 * float(n))
        score = clamp(num / (sqrt(var_i) * sqrt(var_t)), -1.0, 1.0);
      maps[at0 + j + (k + 1u) * plane] = score;
      combined[j] += score;
    }
  }
  for (uint j = 0u; j < kStrip; ++j)
    if (cx0 + int(j) < job.window.z) maps[at0 + j] = combined[j];
}
