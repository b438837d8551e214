// Moment cube payloads, format v2 (uniform lattice), v3 (adds metamers
// and the octrees of refined voxels) and v4 (adds the learned basis and
// basis representations); README "Cube files".
#include <cmath>

#include "common/error.h"
#include "uplift/lattice.h"
#include "uplift/moment_cube.h"
#include "uplift/moments.h"

namespace prism {
namespace {
// More octree nodes than any fit makes (one per split, a few per constraint)
// by far; a file claiming more is refused before anything is allocated.
constexpr uint64_t kMaxOctreeNodes = uint64_t(1) << 20;
}  // namespace

std::string MomentCube::encode() const {
  ByteWriter w;
  w.u32(static_cast<uint32_t>(names_.size()));
  for (size_t i = 0; i < names_.size(); ++i) {
    w.u32(static_cast<uint32_t>(names_[i].size()));
    w.bytes(names_[i]);
    w.u8(static_cast<uint8_t>(status_[i]));
    if (status_[i] == ConstraintStatus::Metamer) w.u32(static_cast<uint32_t>(metamer_of_[i]));
    if (status_[i] != ConstraintStatus::Seeded) continue;
    const SeedRep& sd = seeds_[seed_of_[i]];
    for (float v : sd.rgb) w.f32(v);
    write_coefficients(w, sd.count, sd.offset);
  }
  w.u8(static_cast<uint8_t>(structure_));
  w.u8(static_cast<uint8_t>(max_depth_));
  w.u32(static_cast<uint32_t>(refined_.size()));
  for (const RefinedVoxel& v : refined_) {
    w.u32(v.voxel);
    w.u32(static_cast<uint32_t>(v.nodes.size()));
    for (const OctreeNode& n : v.nodes)
      for (int32_t c : n.child) w.i32(c);
  }
  // v4: u8 1 and the learned basis (kGridCount × kBasisSize f32, row-major),
  // or u8 0.
  w.u8(basis_.empty() ? 0 : 1);
  for (float v : basis_.table()) w.f32(v);
  w.u64(reps_.size());
  for (size_t p = 0; p + 1 < first_.size(); ++p) w.u32(first_[p + 1] - first_[p]);
  for (const MomentRep& r : reps_) {
    w.i32(r.id);
    if (r.basis()) {
      // u8 0, then the code's kBasisSize binary16 patterns (u16).
      w.u8(0);
      for (int k = 0; k < kBasisSize; ++k) {
        const uint16_t h = codes_[size_t(r.offset) * kBasisSize + k];
        w.u8(uint8_t(h & 0xFF));
        w.u8(uint8_t(h >> 8));
      }
      continue;
    }
    write_coefficients(w, r.count, r.offset);
  }
  return encode_cube(header_, w.str());
}

// u8 count, then count f32 moments and count f32 Lagrange multipliers,
// appended to moments_ / lagrange_; returns their offset.
uint32_t MomentCube::read_coefficients(ByteReader& r, const std::string& who, const char* what, uint8_t& count) {
  count = r.u8();
  if (count < 1 || count > kMaxCoefficients)
    r.fail(who + " with " + std::to_string(count) + " coefficients (1.." + std::to_string(kMaxCoefficients) + ")");
  r.require(size_t(count) * 8, what);
  const uint32_t offset = static_cast<uint32_t>(moments_.size());
  for (int i = 0; i < count; ++i) moments_.push_back(r.f32());
  for (int i = 0; i < count; ++i) lagrange_.push_back(r.f32());
  for (int i = 0; i < count; ++i)
    if (!std::isfinite(moments_[offset + i]) || !std::isfinite(lagrange_[offset + i])) r.fail("non-finite coefficient");
  return offset;
}

void MomentCube::write_coefficients(ByteWriter& w, uint8_t count, uint32_t offset) const {
  w.u8(count);
  for (int i = 0; i < count; ++i) w.f32(moments_[offset + i]);
  for (int i = 0; i < count; ++i) w.f32(lagrange_[offset + i]);
}

MomentCube MomentCube::decode(const std::string& bytes, const std::string& source) {
  DecodedCube d = decode_cube(bytes, source);
  if (d.header.model != CubeModel::Moment)
    throw Error(source + ": is a " + std::string(model_name(d.header.model)) + " cube, expected a moment cube");
  ByteReader r(d.payload, source);
  MomentCube c;
  c.header_ = d.header;
  c.version_ = d.version;
  const bool v3 = d.version >= 3;
  const uint32_t k = r.u32();
  r.require(size_t(k) * 5, "the constraint table");
  c.names_.reserve(k);
  for (uint32_t i = 0; i < k; ++i) {
    const uint32_t len = r.u32();
    if (len > 4096) r.fail("constraint name of " + std::to_string(len) + " bytes (limit 4096)");
    c.names_.push_back(r.bytes(len));
    const uint8_t s = r.u8();
    if (s > (v3 ? 3 : 2)) r.fail("bad constraint status " + std::to_string(s));
    c.status_.push_back(static_cast<ConstraintStatus>(s));
    c.seed_of_.push_back(-1);
    c.metamer_of_.push_back(-1);
    if (c.status_.back() == ConstraintStatus::Metamer) {
      const uint32_t kept = r.u32();
      if (kept >= i) r.fail("constraint '" + c.names_.back() + "': metamer of constraint " + std::to_string(kept) + ", not an earlier one");
      c.metamer_of_.back() = static_cast<int32_t>(kept);
    }
    if (c.status_.back() != ConstraintStatus::Seeded) continue;
    SeedRep sd;
    for (float& v : sd.rgb) {
      v = r.f32();
      if (!(v >= 0.0f && v <= 1.0f)) r.fail("constraint '" + c.names_.back() + "': RGB outside [0, 1]");
    }
    sd.offset = c.read_coefficients(r, "constraint '" + c.names_.back() + "'", "a constraint's coefficients", sd.count);
    c.seed_of_.back() = static_cast<int32_t>(c.seeds_.size());
    c.seeds_.push_back(sd);
  }
  for (uint32_t i = 0; i < k; ++i)
    if (c.metamer_of_[i] >= 0 && c.status_[c.metamer_of_[i]] != ConstraintStatus::Seeded)
      r.fail("constraint '" + c.names_[i] + "': metamer of a constraint that is not seeded");
  const int res = d.header.res;
  if (v3) {
    const uint8_t structure = r.u8(), depth = r.u8();
    if (structure > 1) r.fail("unknown structure " + std::to_string(structure));
    if (depth > kMaxTreeDepth) r.fail("octree depth limit " + std::to_string(depth) + " (at most " + std::to_string(kMaxTreeDepth) + ")");
    c.structure_ = static_cast<CubeStructure>(structure);
    c.max_depth_ = depth;
    const uint32_t refined = r.u32();
    const uint64_t voxels = uint64_t(res - 1) * (res - 1) * (res - 1);
    if (refined > voxels) r.fail("declares " + std::to_string(refined) + " refined voxels, the lattice has " + std::to_string(voxels));
    if (refined > 0 && structure == 0) r.fail("a uniform cube with refined voxels");
    r.require(size_t(refined) * 40, "the refined voxels");
    c.refined_.resize(refined);
    uint64_t total_nodes = 0;
    for (uint32_t v = 0; v < refined; ++v) {
      RefinedVoxel& rv = c.refined_[v];
      rv.voxel = r.u32();
      if (rv.voxel >= voxels) r.fail("refined voxel index " + std::to_string(rv.voxel) + " outside the lattice");
      if (v > 0 && rv.voxel <= c.refined_[v - 1].voxel) r.fail("refined voxels not in ascending order");
      const uint32_t n = r.u32();
      total_nodes += n;
      if (total_nodes > kMaxOctreeNodes) r.fail("more than " + std::to_string(kMaxOctreeNodes) + " octree nodes");
      if (n > r.remaining() / 32) r.fail("voxel " + std::to_string(rv.voxel) + " declares " + std::to_string(n) + " octree nodes, more than the file holds");
      rv.nodes.resize(n);
      for (OctreeNode& node : rv.nodes)
        for (int32_t& ch : node.child) ch = r.i32();
      const std::string why = CellTree::validate(rv, c.max_depth_);
      if (!why.empty()) r.fail(why);
    }
  }
  if (d.version >= 4) {
    const uint8_t has_basis = r.u8();
    if (has_basis > 1) r.fail("bad learned-basis flag " + std::to_string(has_basis));
    if (has_basis) {
      const size_t values = size_t(kGridCount) * kBasisSize;
      r.require(values * 4, "the learned basis");
      std::vector<float> table(values);
      for (float& v : table) v = r.f32();
      c.basis_ = LearnedBasis::from_table(std::move(table), source);
    }
  }
  // The structure's lattice points: the top lattice plus the leaf corners.
  size_t points = Lattice{res}.size();
  if (!c.refined_.empty()) {
    c.tree_ = CellTree(res, c.refined_);
    points = c.tree_.point_count();
  }
  const uint64_t total = r.u64();
  // Every representation takes at least 13 bytes: check before allocating.
  if (total > r.remaining() / 13) r.fail("declares " + std::to_string(total) + " representations, more than the file holds");
  r.require(points * 4, "the per-point representation counts");
  c.first_.resize(points + 1);
  c.first_[0] = 0;
  uint64_t sum = 0;
  for (size_t p = 0; p < points; ++p) {
    const uint32_t n = r.u32();
    if (n == 0 && p < Lattice{res}.size()) r.fail("lattice point " + std::to_string(p) + " has no representation");
    sum += n;
    if (sum > total) r.fail("per-point representation counts exceed the declared total");
    c.first_[p + 1] = static_cast<uint32_t>(sum);
  }
  if (sum != total) r.fail("per-point representation counts do not add up to the declared total");
  c.reps_.resize(total);
  for (MomentRep& rep : c.reps_) {
    rep.id = r.i32();
    if (rep.id != kNoConstraint && (rep.id < 0 || uint32_t(rep.id) >= k))
      r.fail("representation id " + std::to_string(rep.id) + " names no constraint");
    if (d.version >= 4 && r.remaining() > 0 && r.peek_u8() == 0) {
      r.u8();
      if (c.basis_.empty()) r.fail("a basis representation in a cube without a learned basis");
      r.require(2 * kBasisSize, "a basis representation");
      rep.count = 0;
      rep.offset = static_cast<uint32_t>(c.codes_.size() / kBasisSize);
      for (int k = 0; k < kBasisSize; ++k) {
        const uint16_t lo = r.u8(), hi = r.u8();
        const uint16_t h = uint16_t(lo | (hi << 8));
        if ((h & 0x7C00u) == 0x7C00u) r.fail("non-finite basis coefficient");
        c.codes_.push_back(h);
      }
      continue;
    }
    rep.offset = c.read_coefficients(r, "representation", "a representation's coefficients", rep.count);
  }
  if (r.remaining() != 0) r.fail(std::to_string(r.remaining()) + " unexpected bytes after the payload");
  c.finish(source);
  return c;
}

}  // namespace prism
