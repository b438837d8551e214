#pragma once
// The constrained moment cube (paper Sec. 3): a res³ lattice whose points
// hold one or more moment representations, each with the id of the
// constraint that seeded it (or kNoConstraint), its trigonometric moments
// and the cached Lagrange multipliers (the shading-ready form).
//
// Lookup (Sec. 3.5, with the seed blend of uplift/MOMENT_CUBE.md): RGB is
// clamped to [0, 1] per component. Unseeded voxels (no constraint id on all
// 8 corners) average each corner's representations in equal parts and
// interpolate the 8 corner spectra (never the moments) trilinearly. In the
// voxel seeded by constraint c, at local position q, a blend weight
// β = Π_axis tent(t; q) (1 at q, 0 on every face) mixes the family of c
// into the corners that carry several families, and adds β·R_c, where R_c is
// what the corner blend misses of c's own representation at q. So the
// constraint's RGB returns exactly its stored representation, and lookups
// are continuous across every face.
#include <string>
#include <vector>

#include "uplift/cube_file.h"
#include "uplift/uplifter.h"

namespace prism {

constexpr int32_t kNoConstraint = -1;

enum class ConstraintStatus : uint8_t { Seeded = 0, Collision = 1, OutsideCube = 2 };

// A seeded constraint: its RGB, its own representation (the coefficient-count
// rule's result) and, derived on load, its voxel position and the seeded
// voxel's spectra tabulated on the 1 nm grid: R_c and the 8 corners' family
// spectra. (Every lattice point that carries a seeded representation also
// has its equal-part average tabulated: seeded representations have up to
// 64 coefficients, and the voxels around a seed would otherwise evaluate
// them at every lookup.)
struct SeedRep {
  float rgb[3] = {0, 0, 0};
  uint8_t count = 0;
  uint32_t offset = 0;  // into moments_ / lagrange_
  float q[3] = {0, 0, 0};
  bool shared = false;  // some corner also carries another family
  uint32_t table = 0;   // first of 9 rows of tables_: R_c, then the 8 family spectra
};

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
  // The stored representation of seeded constraint c (nullptr otherwise).
  const SeedRep* seed(size_t c) const { return c < seed_of_.size() && seed_of_[c] >= 0 ? &seeds_[seed_of_[c]] : nullptr; }
  const float* seed_lagrange(const SeedRep& s) const { return lagrange_.data() + s.offset; }
  const float* seed_moments(const SeedRep& s) const { return moments_.data() + s.offset; }

  MomentCube() = default;

 private:
  friend struct Builder;
  // Equal-part average of a lattice point's representations at 4 wavelengths.
  void average_reflectance(size_t point, const float cos_phase[4], float out[4]) const;
  // Derives q and the tables; throws Error naming `source` when a seeded
  // constraint has no voxel of its own.
  void finish_seeds(const std::string& source);
  uint32_t read_coefficients(ByteReader& r, const std::string& who, const char* what, uint8_t& count);
  void write_coefficients(ByteWriter& w, uint8_t count, uint32_t offset) const;
  const float* row(uint32_t r) const { return tables_.data() + size_t(r) * kGridCount; }
  void voxel_corners(const float rgb[3], size_t corner[8], float w[8], float t[3]) const;
  int32_t shared_id(const size_t corner[8]) const;
  CubeHeader header_;
  std::vector<std::string> names_;
  std::vector<ConstraintStatus> status_;
  std::vector<uint32_t> first_;  // size = points + 1
  std::vector<MomentRep> reps_;
  std::vector<float> moments_, lagrange_;
  std::vector<SeedRep> seeds_;
  std::vector<int32_t> seed_of_;  // per constraint: index into seeds_ or -1
  std::vector<float> tables_;        // rows of kGridCount floats
  // Per lattice point, in lattice order, what the lookup reads: the
  // Lagrange multipliers of its one 3-moment representation (the common
  // case: one 16-byte load per corner), or table >= 0, the row holding its
  // tabulated equal-part average (points with seeded or larger
  // representations).
  struct DensePoint {
    float a[3];
    int32_t table;
  };
  std::vector<DensePoint> dense_;
};

// Assembles a cube point by point (in lattice order).
struct MomentCube::Builder {
  MomentCube cube;
  Builder(CubeHeader h, std::vector<std::string> names, std::vector<ConstraintStatus> status);
  // Adds a representation to the current point; `lagrange` must be the
  // prepared form of `moments`.
  void add(int32_t id, const std::vector<double>& moments, const std::vector<double>& lagrange);
  void end_point();
  // The stored representation of seeded constraint c and its RGB.
  void add_seed(size_t c, const float rgb[3], const std::vector<double>& moments, const std::vector<double>& lagrange);
  MomentCube finish();
};

}  // namespace prism
