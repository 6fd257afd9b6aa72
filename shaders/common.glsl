// Helpers shared by the compute shaders: 8-bit pixels packed four per uint word, and
// exact 64-bit integer arithmetic from 32-bit pairs (no shaderInt64 feature required).
#ifndef GAZEFLOW_COMMON_GLSL
#define GAZEFLOW_COMMON_GLSL

// Byte `i` of a buffer of uint words (little-endian packing, as uploaded by the host).
#define GF_BYTE(words, i) (((words)[(i) >> 2u] >> (((i) & 3u) * 8u)) & 0xFFu)

// Unsigned 64-bit value as (low, high) words.
uvec2 gf_mul64(uint a, uint b) {
  uint hi, lo;
  umulExtended(a, b, hi, lo);
  return uvec2(lo, hi);
}

uvec2 gf_sub64(uvec2 a, uvec2 b) {
  uint borrow;
  uint lo = usubBorrow(a.x, b.x, borrow);
  return uvec2(lo, a.y - b.y - borrow);
}

bool gf_ge64(uvec2 a, uvec2 b) { return a.y > b.y || (a.y == b.y && a.x >= b.x); }

float gf_to_float(uvec2 a) { return float(a.y) * 4294967296.0 + float(a.x); }

// a - b as a float, exact up to the final rounding (the cancellation happens in integers).
float gf_diff64(uvec2 a, uvec2 b) {
  return gf_ge64(a, b) ? gf_to_float(gf_sub64(a, b)) : -gf_to_float(gf_sub64(b, a));
}

#endif
