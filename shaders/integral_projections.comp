// Integral projections (thesis §6.1.3, eq. 6.1-6.2): one workgroup per rectangle writes
// the mean of every row, then the mean of every column.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(constant_id = 0) const uint kGroup = 64;
layout(local_size_x_id = 0) in;

struct Job {
  ivec4 rect;  // clipped to the image, never empty
  uvec4 info;  // first byte of the image, its row pitch (bytes), first float of the output, unused
};

layout(std430, binding = 0) readonly buffer Images { uint images[]; };
layout(std430, binding = 1) readonly buffer Jobs { Job jobs[]; };
// Per job: rect.height row means, then rect.width column means.
layout(std430, binding = 2) writeonly buffer Out { float means[]; };

layout(push_constant) uniform Push { uint n_jobs; } pc;

void main() {
  const uint j = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  if (j >= pc.n_jobs) return;
  const Job job = jobs[j];
  const int x0 = job.rect.x, y0 = job.rect.y, w = job.rect.z, h = job.rect.w;
  const uint stride = job.info.y;
  // Integer sums are exact (a row of 2^24 pixels cannot overflow), so each mean is one
  // correctly rounded division.
  for (int r = int(gl_LocalInvocationID.x); r < h; r += int(kGroup)) {
    uint sum = 0u;
    const uint row = job.info.x + uint(y0 + r) * stride + uint(x0);
    for (int c = 0; c < w; ++c) sum += GF_BYTE(images, row + uint(c));
    means[job.info.z + uint(r)] = float(sum) / float(w);  // eq. 6.1
  }
  for (int c = int(gl_LocalInvocationID.x); c < w; c += int(kGroup)) {
    uint sum = 0u;
    const uint col = job.info.x + uint(y0) * stride + uint(x0 + c);
    for (int r = 0; r < h; ++r) sum += GF_BYTE(images, col + uint(r) * stride);
    means[job.info.z + uint(h + c)] = float(sum) / float(h);  // eq. 6.2
  }
}
