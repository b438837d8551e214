#pragma once
// The hero wavelength's random number, stratified over a pixel's samples
// (issue 30; docs/wavelength-sampling.md, "Stratified over a pixel's
// samples").
//
// A camera sample's 4 wavelengths sit at u + j/4 (wrapped) in the
// wavelength CDF's domain (WavelengthDistribution::sample), so the set of
// wavelengths depends only on 4u mod 1 and the hero lane on floor(4u). With
// u independent per sample, a directly seen white sky keeps ~0.08 relative
// variance per sample of chromatic noise (docs/measurements/adaptive-sampling.md).
// Here 4u mod 1 of pixel p's sample k is the k-th point of an
// Owen-scrambled van der Corput sequence (base 2), scrambled per (seed,
// pixel) with the Laine-Karras hash (Burley 2020, "Practical Hash-based
// Owen Scrambling"): samples 0..2^m − 1 of a pixel (and every aligned block
// of 2^m samples) put exactly one point in each of the 2^m strata, and
// each point alone is uniform on [0, 1) over the random scramble. The
// quadrant floor(4u) (which lane is the hero, the one a dispersive
// refraction keeps) is the sampler's own uniform number r, so u is
// uniform and independent of every other dimension, as before.
//
// A pure function of (seed, pixel, k, r): any thread count, pass size or
// split of the samples gives the same u.
#include <cstdint>

#include "renderer/base/sampler.h"

namespace prism::render {

inline uint32_t reverse_bits32(uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

// Owen-scrambled radical inverse of k in base 2, as 32 bits: the Laine-Karras
// hash permutes the bits of k's reversal, each bit flipped by a function of
// the bits below it in k (the digits above it in the radical inverse): a
// nested uniform scramble.
inline uint32_t owen_scrambled_vdc(uint32_t k, uint32_t scramble) {
  uint32_t x = k;  // reverse_bits32(radical inverse of k) = k
  x += scramble;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return reverse_bits32(x);
}

// The scramble of a pixel's sequence (a function of seed and pixel only).
inline uint32_t wavelength_scramble(uint64_t seed, uint64_t pixel) {
  return uint32_t(mix64(mix64(seed ^ 0x5851f42d4c957f2dULL) + pixel * 0x2545f4914f6cdd1dULL) >> 32);
}

// u in [0, 1) for the hero wavelength of sample k; r: the sample's own
// uniform number (picks the hero lane).
inline float stratified_wavelength_u(uint32_t scramble, uint32_t k, float r) {
  // 22 bits of the scrambled point, 2 of the quadrant: 24 bits, exact in a float, < 1.
  const uint32_t v = owen_scrambled_vdc(k, scramble) >> 10;
  const uint32_t q = uint32_t(r * 4.0f) & 3u;
  return float((q << 22) | v) * 0x1p-24f;
}

}  // namespace prism::render
