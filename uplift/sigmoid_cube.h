#pragma once
// A res³ lattice of JH19 sigmoid coefficients over one RGB space's cube.
// Lookup clamps RGB to [0, 1] per component (negative -> 0, > 1 -> 1, NaN
// -> 0); r = g = b returns the exact flat spectrum. Inside a voxel either the
// 8 corners' coefficients are interpolated (JH19/pbrt, fastest; except in
// the outermost voxel layer, where face points' near-infinite coefficients
// make that unusable and spectra are blended) or the 8 corners' spectra
// (the paper, exact at the corners).
#include <vector>

#include "uplift/cube_file.h"
#include "uplift/sigmoid.h"
#include "uplift/uplifter.h"

namespace prism {

class SigmoidCube final : public Uplifter {
 public:
  SigmoidCube(CubeHeader header, std::vector<float> coefficients);

  static SigmoidCube decode(const std::string& bytes, const std::string& source);
  std::string encode() const;

  void set_interpolation(Interpolation i) { interpolation_ = i; }
  Interpolation interpolation() const { return interpolation_; }

  void reflectance(const float rgb[3], const float lambda[4], float out[4]) const override;
  RgbSpaceId space() const override { return header_.space; }
  std::string describe() const override;

  const CubeHeader& header() const { return header_; }
  const float* coefficients(size_t lattice_index) const { return &c_[3 * lattice_index]; }
  size_t memory_bytes() const { return c_.size() * sizeof(float); }

 private:
  CubeHeader header_;
  std::vector<float> c_;  // 3 per lattice point, Lattice::index order
  Interpolation interpolation_ = Interpolation::Coefficients;
};

}  // namespace prism
