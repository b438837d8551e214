#pragma once
// The constrained moment cube (paper Sec. 3): a res³ lattice, refined by an
// octree inside top voxels that hold several constraints (the adaptive
// structure, uplift/cell_tree.h), whose points hold one or more moment
// representations, each with the id of the constraint that seeded it (or
// kNoConstraint), its trigonometric moments and the cached Lagrange
// multipliers (the shading-ready form). Hanging points of the octree hold
// no value of their own (only seeded families): they take the coarse face's.
//
// Lookup (Sec. 3.5, with the seed blend of uplift/MOMENT_CUBE.md): RGB is
// clamped to [0, 1] per component. A cell is a top voxel or an octree leaf.
// Unseeded cells average each corner's representations in equal parts and
// interpolate the 8 corner spectra (never the moments) trilinearly. In the
// cell seeded by constraint c, at local position q, a blend weight
// β = Π_axis tent(t; q) (1 at q, 0 on every face) mixes the family of c
// into the corners that carry several families, and adds β·R_c, where R_c is
// what the corner blend misses of c's own representation at q. So the
// constraint's RGB returns exactly its stored representation, and lookups
// are continuous across every face.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "uplift/cell_tree.h"
#include "uplift/cube_file.h"
#include "uplift/learned_basis.h"
#include "uplift/uplifter.h"

namespace prism {

constexpr int32_t kNoConstraint = -1;

// Metamer: the constraint's RGB equals that of an earlier kept constraint
// within the fit's metamer tolerance; no structure can separate the two.
enum class ConstraintStatus : uint8_t { Seeded = 0, Collision = 1, OutsideCube = 2, Metamer = 3 };

enum class CubeStructure : uint8_t { Uniform = 0, Adaptive = 1 };

// Tabulated spectra (the lookup's rows) sample every kRowStep nm; the seed
// residuals R_c, which make a constraint come back exactly, every 1 nm.
constexpr int kRowStep = 5;
constexpr int kRowCount = (kGridCount - 1) / kRowStep + 1;

// A seeded constraint: its RGB, its own representation (the coefficient-count
// rule's result) and, derived on load, its cell, its position q in the cell
// and the cell's tables: R_c (1 nm) and the 8 corners' family spectra (rows;
// a corner whose only representation is this family shares the point's row).
struct SeedRep {
  float rgb[3] = {0, 0, 0};
  uint8_t count = 0;
  uint32_t offset = 0;  // into moments_ / lagrange_
  float q[3] = {0, 0, 0};
  bool shared = false;  // some corner's average differs from the family
  uint32_t residual = 0;  // row of seed_rows_: R_c
  uint32_t family[8] = {};  // rows of tables_
  uint32_t cell = 0;
};

// count 0: a learned-basis representation (uplift/learned_basis.h): 8
// binary16 coefficients at codes_[offset * 8], no moments.
struct MomentRep {
  int32_t id = kNoConstraint;
  uint8_t count = 0;
  uint32_t offset = 0;  // into moments_ / lagrange_, or (basis) the code's index
  bool basis() const { return count == 0; }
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
  CubeStructure structure() const { return structure_; }
  int max_depth() const { return max_depth_; }
  uint32_t file_version() const { return version_; }
  const CellTree& tree() const { return tree_; }
  const std::vector<std::string>& constraint_names() const { return names_; }
  const std::vector<ConstraintStatus>& constraint_status() const { return status_; }
  // For a Metamer: the constraint kept in its place; -1 otherwise.
  int32_t metamer_of(size_t c) const { return metamer_of_[c]; }
  size_t memory_bytes() const;
  size_t representation_count() const { return reps_.size(); }
  size_t point_count() const { return first_.size() - 1; }

  // Representations of one lattice point (top points first, then the
  // refined voxels' fine points, CellTree order).
  const MomentRep* reps_begin(size_t point) const { return reps_.data() + first_[point]; }
  const MomentRep* reps_end(size_t point) const { return reps_.data() + first_[point + 1]; }
  const float* moments(const MomentRep& r) const { return moments_.data() + r.offset; }
  const float* lagrange(const MomentRep& r) const { return lagrange_.data() + r.offset; }
  // A basis representation's code; the cube's learned basis (empty unless
  // the cube was fitted with the learned fill's basis storage).
  BasisCode code(const MomentRep& r) const {
    BasisCode c;
    std::memcpy(c.data(), codes_.data() + size_t(r.offset) * kBasisSize, sizeof c);
    return c;
  }
  const LearnedBasis& basis() const { return basis_; }
  // The stored representation of seeded constraint c (nullptr otherwise).
  const SeedRep* seed(size_t c) const { return c < seed_of_.size() && seed_of_[c] >= 0 ? &seeds_[seed_of_[c]] : nullptr; }
  const float* seed_lagrange(const SeedRep& s) const { return lagrange_.data() + s.offset; }
  const float* seed_moments(const SeedRep& s) const { return moments_.data() + s.offset; }

  MomentCube() = default;

 private:
  friend struct Builder;
  // A cell of the lookup: an unrefined seeded top voxel or an octree leaf.
  struct Cell {
    uint32_t corner[8];  // point indices
    int32_t seed;        // index into seeds_ or -1
  };
  // Per lattice point what the lookup reads, 16 bytes, one of:
  // * the Lagrange multipliers a0..a3 of its one unconstrained 3- or
  //   4-moment representation (a3 = 0 for 3 moments; cubes without a
  //   learned basis);
  // * the 8 binary16 coefficients h0..h7 of its one basis representation
  //   (cubes with a learned basis: every dense record is one);
  // * (cubes with a learned basis) the Lagrange multipliers a0..a2 of a
  //   3-moment fill point the basis could not give its colour, and the
  //   pattern 0x7FC1 in bytes 14-15 (bytes 12-13 zero but for the flag);
  // * a row: the index of its tabulated value in a[0]'s bits, and the bit
  //   pattern 0x7FC0 in bytes 14-15 (a quiet NaN as a[3], a NaN as h7:
  //   neither is ever a fitted value). Rows are the points with seeded or
  //   larger representations, the points that hanging points interpolate,
  //   and hanging points, whose row is the same combination of those rows
  //   (so both sides of a coarse/fine face read rows and agree to rounding).
  // The lowest bit of byte 12 (1 ulp of a3, or of h6, which the basis fit
  // rounds to an even pattern) marks the lower corner of a voxel that is
  // seeded or refined. uplift/MOMENT_CUBE.md, "Storage".
  struct DensePoint {
    float a[4];
    static constexpr uint32_t kRowMark = 0x7FC00000u;
    uint32_t bits() const {
      uint32_t b;
      std::memcpy(&b, &a[3], sizeof b);
      return b;
    }
    static constexpr uint32_t kMoment3Mark = 0x7FC10000u;
    bool tabulated() const { return (bits() >> 16) == (kRowMark >> 16); }
    // A row or a marked 3-moment record: not what the fast path reads
    // (one comparison for both marks, which differ in bit 16 only).
    bool marked() const { return (bits() >> 17) == (kRowMark >> 17); }
    bool moment3() const { return (bits() >> 16) == (kMoment3Mark >> 16); }
    void set_moment3(const float* lagrange) {
      std::memcpy(a, lagrange, 3 * sizeof(float));
      std::memcpy(&a[3], &kMoment3Mark, sizeof kMoment3Mark);
    }
    uint32_t row() const {
      uint32_t r;
      std::memcpy(&r, &a[0], sizeof r);
      return r;
    }
    bool flagged() const { return (bits() & 1u) != 0; }
    void set_row(uint32_t r) {
      std::memcpy(&a[0], &r, sizeof r);
      std::memcpy(&a[3], &kRowMark, sizeof kRowMark);
    }
    // A finite cos 3φ multiplier with its lowest mantissa bit cleared (the
    // flag's bit; 1 ulp).
    void set_a3(float v) {
      uint32_t b;
      std::memcpy(&b, &v, sizeof b);
      b &= ~1u;
      std::memcpy(&a[3], &b, sizeof b);
    }
    void set_code(const BasisCode& c) { std::memcpy(a, c.data(), sizeof a); }
    void set_flag() {
      const uint32_t b = bits() | 1u;
      std::memcpy(&a[3], &b, sizeof b);
    }
  };
  static_assert(sizeof(DensePoint) == 16 && sizeof(BasisCode) == 16, "the 16-byte record");
  // Rows a DensePoint can name (a u32 index; the limit keeps the float
  // offsets of the table well inside size_t on any platform).
  static constexpr uint32_t kMaxRows = 0x00FFFFFFu;
  struct Node {
    int32_t child[8];  // >= 0: node; < 0: cell -1 - child
  };
  static constexpr int32_t kPlainVoxel = -1;

  // Equal-part average of a lattice point's representations at 4 wavelengths.
  void average_reflectance(size_t point, const float lambda[4], const float cos_phase[4], float out[4]) const;
  // Derives the tree, the records, the cells, q and the tables; throws Error
  // naming `source` for an inconsistent cube.
  void finish(const std::string& source);
  uint32_t read_coefficients(ByteReader& r, const std::string& who, const char* what, uint8_t& count);
  void write_coefficients(ByteWriter& w, uint8_t count, uint32_t offset) const;
  const float* row(uint32_t r) const { return tables_.data() + size_t(r) * kRowCount; }
  const float* seed_row(uint32_t r) const { return seed_rows_.data() + size_t(r) * kGridCount; }
  uint32_t new_row();
  // A code's spectrum (learned basis) at 4 wavelengths, clamped to [0, 1].
  void evaluate_basis4(const void* code, const float lambda[4], float out[4]) const;
  void corner_blend(const DensePoint* const d[8], const float w[8], const float lambda[4], float v[4]) const;
  void cell_reflectance(const Cell& cell, const float w[8], const float t[3], const float lambda[4], float v[4]) const;
  CubeHeader header_;
  uint32_t version_ = kCubeFormatVersion;
  CubeStructure structure_ = CubeStructure::Uniform;
  int max_depth_ = 0;
  std::vector<RefinedVoxel> refined_;  // as stored; tree_ derives from it
  CellTree tree_;
  std::vector<std::string> names_;
  std::vector<ConstraintStatus> status_;
  std::vector<int32_t> metamer_of_;
  std::vector<uint32_t> first_;  // size = points + 1
  std::vector<MomentRep> reps_;
  std::vector<float> moments_, lagrange_;
  std::vector<uint16_t> codes_;  // kBasisSize per basis representation
  LearnedBasis basis_;
  std::vector<SeedRep> seeds_;
  std::vector<int32_t> seed_of_;  // per constraint: index into seeds_ or -1
  std::vector<float> tables_;     // rows of kRowCount floats
  std::vector<float> seed_rows_;  // rows of kGridCount floats (R_c)
  std::vector<DensePoint> records_;  // per point
  std::vector<int32_t> voxel_ref_;   // per top voxel: kPlainVoxel, node >= 0, or cell -2 - ref
  std::vector<Node> nodes_;
  std::vector<Cell> cells_;
};

// Assembles a cube point by point (top lattice order, then the fine points
// of CellTree(res, refined)).
struct MomentCube::Builder {
  MomentCube cube;
  Builder(CubeHeader h, std::vector<std::string> names, std::vector<ConstraintStatus> status,
          std::vector<int32_t> metamer_of = {}, CubeStructure structure = CubeStructure::Uniform,
          int max_depth = 0, std::vector<RefinedVoxel> refined = {});
  // Adds a representation to the current point; `lagrange` must be the
  // prepared form of `moments`.
  void add(int32_t id, const std::vector<double>& moments, const std::vector<double>& lagrange);
  // A basis representation (the cube's basis set with set_basis first).
  void add_basis(int32_t id, const BasisCode& code);
  void set_basis(LearnedBasis basis) { cube.basis_ = std::move(basis); }
  void end_point();
  // The stored representation of seeded constraint c and its RGB.
  void add_seed(size_t c, const float rgb[3], const std::vector<double>& moments, const std::vector<double>& lagrange);
  MomentCube finish();
};

}  // namespace prism
