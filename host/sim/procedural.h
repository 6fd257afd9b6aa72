// Seeded-free procedural textures (value noise and its fractal sum) for skin, hair, cloth and
// the cabin: deterministic functions of position, so every render sees the same texture.
#pragma once

namespace gazeflow {

// Smooth value noise in [-1, 1] on an integer lattice.
double value_noise3(double x, double y, double z);
// Fractal sum of `octaves` value noises, each twice the frequency and half the amplitude.
double fbm3(double x, double y, double z, int octaves);
// Hermite smoothstep of x between edges e0 < e1.
double smoothstep(double e0, double e1, double x);

}  // namespace gazeflow
