#pragma once
// The learned basis of a learned-fill cube (issue 35, third round;
// uplift/MOMENT_CUBE.md, "The learned basis"): a cube-wide linear model of
// reflectance learned once from the constraints and stored once in the
// cube file, so that a filled lattice point keeps 8 coefficients of it in
// its 16-byte record (8 × IEEE binary16) instead of 3 or 4 moments.
//
//   s(λ) = clamp(Σ_k h_k T_k(λ), 0, 1),   k = 0..7
//
// T_0 is the flat spectrum (scaled so that every lattice grey i/(res − 1)
// is an integer, hence exact, in binary16); T_1..T_7 are the leading
// principal directions of the constraint spectra with their flat part
// removed (the linear models of Maloney 1986; uncentred, so the mean shape
// is the first), each scaled to a largest |value| of 1; a set that spans
// fewer than 7 directions is completed with low-order cosines cos(jφ)
// orthogonalised against them (the smooth prior where the set says
// nothing). Linear in h: the trilinear blend of 8 corners is the spectrum
// of the blended coefficients, and a lookup evaluates one 8-term dot
// product per wavelength, no atan.
//
// Fitting a point (`fit`): the coefficients closest to an aim spectrum
// (least squares on the 1 nm grid) whose clamped spectrum has exactly the
// target RGB; samples the clamp would cut are held at their bound
// (an active set, a few rounds). Quantisation is part of the fit: the
// coefficients are rounded to binary16 one at a time, largest first, and
// the ones not yet rounded are solved again so that the colour stays
// exact (sequential rounding); the result is scored as the lookup reads
// it (the float table, the rounded coefficients, the clamp).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "uplift/rgb_space.h"
#include "uplift/spectrum.h"

namespace prism {

constexpr int kBasisSize = 8;
// binary16 bit patterns of h_0..h_7 (as the record stores them).
using BasisCode = std::array<uint16_t, kBasisSize>;

// IEEE binary16 <-> float. float_to_half rounds to nearest even and
// saturates at ±65504 (never produces inf or NaN).
float half_to_float(uint16_t h);
uint16_t float_to_half(double v);

class LearnedBasis {
 public:
  LearnedBasis() = default;
  // From the constraint spectra (1 nm grid, in [0, 1]) for a res³ lattice.
  static LearnedBasis learn(const std::vector<GridSpectrum>& spectra, int res);
  // From a cube file's table (kGridCount × kBasisSize, row-major); throws
  // prism::Error naming `source` for a wrong size or non-finite value.
  static LearnedBasis from_table(std::vector<float> table, const std::string& source);

  bool empty() const { return table_.empty(); }
  // T_k(λ_j) at [j * kBasisSize + k].
  const std::vector<float>& table() const { return table_; }
  // How many of T_1..T_7 are principal directions (the rest are cosines).
  int learned_directions() const { return learned_; }

  // The clamped spectrum of a code on the 1 nm grid, as the lookup reads it.
  GridSpectrum spectrum(const BasisCode& code) const;

  struct Result {
    BasisCode code{};
    double delta_e = 1e9;  // ΔE00 of spectrum(code) to the target under to_rgb's illuminant
    bool ok = false;
  };
  // The code closest to `aim` with the target RGB t. sequential_rounding
  // false rounds all 8 coefficients at once after the fit (no re-solve):
  // only for the test that shows what the re-solve is for.
  Result fit(const SpectrumToRgb& to_rgb, const Vec3& t, const GridSpectrum& aim, bool sequential_rounding = true) const;
  // The flat spectrum v (greys): h_0 = v / T_0, the rest 0.
  BasisCode flat(double v) const;

 private:
  std::vector<float> table_;
  int learned_ = 0;
};

}  // namespace prism
