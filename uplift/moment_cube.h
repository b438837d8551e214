#pragma once
// The constrained moment cube (paper Sec. 3): a res³ lattice whose points
// hold one or more moment representations, each with the id of the
// constraint that seeded it (or kNoConstraint), its trigonometric moments
// and the cached Lagrange multipliers (the shading-ready form).
//
// Lookup (Sec. 3.5): RGB is clamped to [0, 1] per component; if all 8
// corners of the voxel share a constraint id, only that family's
// representations are used (the smallest shared id if several); otherwise
// each corner averages all its representations in equal parts. The 8 corner
// spectra (never the moments) are interpolated trilinearly.
#include <string>
#include <vector>

#include "uplift/cube_file.h"
#include "uplift/uplifter.h"

namespace prism {

constexpr int32_t kNoConstraint = -1;

enum class ConstraintStatus : uint8_t { Seeded = 0, Collision = 1, OutsideCube = 2 };

struct MomentRep {
  int32_t id = kNoConstraint;
  uint8_t count = 0;
  uint32_t offset = 0;  // into moments_ / lagrange_
};

class MomentCube final : public Uplifter {
 public:
  struct Builder;  // used by the fitter

  static MomentCube decode(const std::string& bytes, const std::string& source);
  std::string encode() const;

  void reflectance(const float rgb[3], const float lambda[4], float out[4]) const override;
  RgbSpaceId space() const override { return header_.space; }
  std::string describe() const override;

  const CubeHeader& header() const { return header_; }
  const std::vector<std::string>& constraint_names() const { return names_; }
  const std::vector<ConstraintStatus>& constraint_status() const { return status_; }
  size_t memory_bytes() const;
  size_t representation_count() const { return reps_.size(); }

  // Representations of one lattice point.
  const MomentRep* reps_begin(size_t point) const { return reps_.data() + first_[point]; }
  const MomentRep* reps_end(size_t point) const { return reps_.data() + first_[point + 1]; }
  const float* moments(const MomentRep& r) const { return moments_.data() + r.offset; }
  const float* lagrange(const MomentRep& r) const { return lagrange_.data() + r.offset; }

  // Spectrum of one lattice point at 4 wavelengths: only the representation
  // with `id` when given (and present), else the equal-part average.
  void point_reflectance(size_t point, int32_t id, const float cos_phase[4], float out[4]) const;

  MomentCube() = default;

 private:
  friend struct Builder;
  CubeHeader header_;
  std::vector<std::string> names_;
  std::vector<ConstraintStatus> status_;
  std::vector<uint32_t> first_;  // size = points + 1
  std::vector<MomentRep> reps_;
  std::vector<float> moments_, lagrange_;
};

// Assembles a cube point by point (in lattice order).
struct MomentCube::Builder {
  MomentCube cube;
  Builder(CubeHeader h, std::vector<std::string> names, std::vector<ConstraintStatus> status);
  // Adds a representation to the current point; `lagrange` must be the
  // prepared form of `moments`.
  void add(int32_t id, const std::vector<double>& moments, const std::vector<double>& lagrange);
  void end_point();
  MomentCube finish();
};

}  // namespace prism
