// Multisize ZNCC (thesis §4.1.2, eq. 4.7): one workgroup scores a tile of candidate centres
// of one job at every concentric size, in one pass over the largest patch.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

// Tile of candidates (one per invocation), patch rows staged per pass, and the largest
// patch side the shared arrays hold: chosen by the host from the device limits.
layout(constant_id = 0) const uint kTileX = 8;
layout(constant_id = 1) const uint kTileY = 8;
layout(constant_id = 2) const uint kChunk = 16;
layout(constant_id = 3) const uint kMaxPatch = 127;
layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z = 1) in;

struct Job {
  uvec4 image;   // first byte, width, height, first byte of the texture in the atlas
  uvec4 shape;   // patch side S, number of sizes K, first float of the output, unused
  ivec4 window;  // clipped candidate centres: x, y, width, height
  uvec4 sizes;   // s_k, odd and ascending
  uvec4 sum_t;   // sum of T over the s_k square
  vec4 var_t;    // n*sum(T^2) - (sum T)^2 over the s_k square (an exact integer)
};

layout(std430, binding = 0) readonly buffer Images { uint images[]; };
layout(std430, binding = 1) readonly buffer Atlas { uint atlas[]; };
layout(std430, binding = 2) readonly buffer Jobs { Job jobs[]; };
layout(std430, binding = 3) readonly buffer Tiles { uvec4 tiles[]; };  // job, x0, y0, -
// Per job: the combined map r (eq. 4.7), then the map r_k of every size.
layout(std430, binding = 4) writeonly buffer Maps { float maps[]; };

layout(push_constant) uniform Push { uint n_tiles; } pc;

const uint kImgCols = kTileX + kMaxPatch - 1;
shared uint s_img[(kTileY + kChunk - 1) * kImgCols];
shared uint s_tex[kChunk * kMaxPatch];

// Accumulates columns [c0, c1] of the current patch row into ring k: sum I*T, sum I, sum I^2.
#define GF_SEGMENT(k, c0, c1)                        \
  for (uint c = (c0); c <= (c1); ++c) {              \
    uint I = s_img[img_row + c];                     \
    uint T = s_tex[tex_row + c];                     \
    acc_it[k] += I * T;                              \
    acc_i[k] += I;                                   \
    acc_ii[k] += I * I;                              \
  }

// Ring k of a row at distance a from the centre: the pixels of the s_k square that are
// outside the s_{k-1} square (integer sums stay exact: 255^2 * 255^2 < 2^32).
#define GF_RING(k)                                                      \
  if ((k) < K) {                                                        \
    int hk = int(job.sizes[k] / 2u);                                    \
    int hp = (k) == 0 ? -1 : int(job.sizes[(k) == 0 ? 0 : (k) - 1] / 2u); \
    if (a <= hk) {                                                      \
      if (a > hp) {                                                     \
        GF_SEGMENT(k, uint(hs - hk), uint(hs + hk))                 \
      } else {                                                          \
        GF_SEGMENT(k, uint(hs - hk), uint(hs - hp - 1))             \
        GF_SEGMENT(k, uint(hs + hp + 1), uint(hs + hk))             \
      }                                                                 \
    }                                                                   \
  }

void main() {
  // Uniform per workgroup, so the early return cannot split a barrier.
  const uint tile = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  if (tile >= pc.n_tiles) return;
  const uvec4 t = tiles[tile];
  const Job job = jobs[t.x];
  const uint S = job.shape.x;
  const uint K = job.shape.y;
  const int hs = int(S / 2u);
  const int W = int(job.image.y), H = int(job.image.z);
  const uint lx = gl_LocalInvocationID.x, ly = gl_LocalInvocationID.y;
  const uint lid = ly * kTileX + lx;
  const int cx = int(t.y + lx), cy = int(t.z + ly);  // candidate within the window
  // Top-left pixel of the largest patch of the tile's first candidate.
  const int ox = job.window.x + int(t.y) - hs;
  const int oy = job.window.y + int(t.z) - hs;
  const uint cols = kTileX + S - 1u;

  uvec4 acc_it = uvec4(0), acc_i = uvec4(0), acc_ii = uvec4(0);
  for (uint r0 = 0u; r0 < S; r0 += kChunk) {
    const uint rows = min(kChunk, S - r0);
    barrier();
    // Stage the image rows this pass touches (clamped: idle invocations may hang off the
    // image; every candidate of the clipped window reads inside it) and the patch rows.
    const uint n_img = (kTileY + rows - 1u) * cols;
    for (uint i = lid; i < n_img; i += kTileX * kTileY) {
      const uint ry = i / cols, rx = i - ry * cols;
      const int y = clamp(oy + int(r0 + ry), 0, H - 1);
      const int x = clamp(ox + int(rx), 0, W - 1);
      s_img[ry * kImgCols + rx] = GF_BYTE(images, job.image.x + uint(y * W + x));
    }
    const uint n_tex = rows * S;
    for (uint i = lid; i < n_tex; i += kTileX * kTileY)
      s_tex[i] = GF_BYTE(atlas, job.image.w + r0 * S + i);
    barrier();

    for (uint i = 0u; i < rows; ++i) {
      const int a = abs(int(r0 + i) - hs);
      const uint img_row = (ly + i) * kImgCols + lx;
      const uint tex_row = i * S;
      GF_RING(0)
      GF_RING(1)
      GF_RING(2)
      GF_RING(3)
    }
  }

  if (cx >= job.window.z || cy >= job.window.w) return;
  const uint plane = uint(job.window.z * job.window.w);
  const uint at = job.shape.z + uint(cy * job.window.z + cx);
  // Rings -> squares, then the zero-mean template form (eq. 4.7 per size):
  // r_k = (n sum IT - sum I sum T) / sqrt((n sum I^2 - (sum I)^2) (n sum T^2 - (sum T)^2)).
  uint sit = 0u, si = 0u, sii = 0u;
  float combined = 0.0;
  for (uint k = 0u; k < K; ++k) {
    sit += acc_it[k];
    si += acc_i[k];
    sii += acc_ii[k];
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
