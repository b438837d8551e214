// Moment cube files: format v3 round trips, v2 files still load, hostile v3
// octrees are refused with one line before anything is allocated.
#include <doctest/doctest.h>

#include <random>

#include "uplift/builtin_data.h"
#include "common/error.h"
#include "uplift/moment_fit.h"

using namespace prism;

namespace {

SpectraTable first_patches(size_t n) {
  SpectraTable t = parse_spectra_csv(*builtin::find_file("reflectances/colorchecker_n_ohta.csv"), "cc.csv",
                                     SpectrumKind::Reflectance);
  t.names.resize(n);
  t.columns.resize(n);
  return t;
}

const MomentCube& small_cube(CubeStructure s) {
  auto make = [](CubeStructure st) {
    MomentFitOptions o;
    o.res = 2;  // one voxel: every patch shares it
    o.structure = st;
    o.constraints = first_patches(6);
    return fit_moment_cube(o);
  };
  static const MomentCube adaptive = make(CubeStructure::Adaptive), uniform = make(CubeStructure::Uniform);
  return s == CubeStructure::Adaptive ? adaptive : uniform;
}

// The same cube in format v2 (no metamers, no octrees), written from its
// public accessors.
std::string as_v2(const MomentCube& c) {
  ByteWriter w;
  w.u32(uint32_t(c.constraint_names().size()));
  auto coefficients = [&](uint8_t n, const float* m, const float* a) {
    w.u8(n);
    for (int i = 0; i < n; ++i) w.f32(m[i]);
    for (int i = 0; i < n; ++i) w.f32(a[i]);
  };
  for (size_t i = 0; i < c.constraint_names().size(); ++i) {
    w.u32(uint32_t(c.constraint_names()[i].size()));
    w.bytes(c.constraint_names()[i]);
    w.u8(uint8_t(c.constraint_status()[i]));
    if (const SeedRep* s = c.seed(i)) {
      for (float v : s->rgb) w.f32(v);
      coefficients(s->count, c.seed_moments(*s), c.seed_lagrange(*s));
    }
  }
  w.u64(c.representation_count());
  for (size_t p = 0; p < c.point_count(); ++p) w.u32(uint32_t(c.reps_end(p) - c.reps_begin(p)));
  for (size_t p = 0; p < c.point_count(); ++p)
    for (const MomentRep* r = c.reps_begin(p); r != c.reps_end(p); ++r) {
      w.i32(r->id);
      coefficients(r->count, c.moments(*r), c.lagrange(*r));
    }
  return encode_cube(c.header(), w.str(), 2);
}

double largest_difference(const Uplifter& a, const Uplifter& b) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const float lambda[4] = {401.5f, 488.2f, 577.7f, 690.1f};
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const float rgb[3] = {u(rng), u(rng), u(rng)};
    float x[4], y[4];
    a.reflectance(rgb, lambda, x);
    b.reflectance(rgb, lambda, y);
    for (int k = 0; k < 4; ++k) worst = std::max(worst, double(std::abs(x[k] - y[k])));
  }
  return worst;
}

// A v3 moment payload of a res-2 cube with no constraints: the given
// structure, depth limit and octree section, then an empty rest.
std::string v3_file(const std::string& tree, int depth = 20, int structure = 1) {
  CubeHeader h;
  h.model = CubeModel::Moment;
  h.res = 2;
  h.max_delta_e = 0.1;
  h.illuminant = "D65";
  ByteWriter w;
  w.u32(0);
  w.u8(uint8_t(structure));
  w.u8(uint8_t(depth));
  w.bytes(tree);
  w.u64(0);
  return encode_cube(h, w.str());
}

std::string octree(uint32_t voxel, const std::vector<std::array<int32_t, 8>>& nodes) {
  ByteWriter w;
  w.u32(1);
  w.u32(voxel);
  w.u32(uint32_t(nodes.size()));
  for (const auto& n : nodes)
    for (int32_t c : n) w.i32(c);
  return w.str();
}

std::string error_of(const std::string& bytes) {
  try {
    MomentCube::decode(bytes, "h.cube");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("moment cube format v3 round-trips, adaptive and uniform") {
  for (CubeStructure s : {CubeStructure::Adaptive, CubeStructure::Uniform}) {
    const MomentCube& cube = small_cube(s);
    const std::string bytes = cube.encode();
    const MomentCube back = MomentCube::decode(bytes, "m.cube");
    CHECK(back.encode() == bytes);
    CHECK(back.file_version() == kCubeFormatVersion);  // written as the current format (4: v3 + the learned basis)
    CHECK(back.structure() == s);
    CHECK(back.tree().refined().size() == cube.tree().refined().size());
    CHECK(largest_difference(cube, back) == 0.0);
  }
  CHECK(small_cube(CubeStructure::Adaptive).tree().refined().size() == 1);
}

TEST_CASE("moment cube format v2 files still load, and the same as v3") {
  const MomentCube& cube = small_cube(CubeStructure::Uniform);
  const std::string v2 = as_v2(cube);
  const MomentCube old = MomentCube::decode(v2, "old.cube");
  CHECK(old.file_version() == 2);
  CHECK(old.structure() == CubeStructure::Uniform);
  CHECK(old.constraint_status() == cube.constraint_status());
  CHECK(largest_difference(cube, old) == 0.0);
  // Re-encoded, the v2 cube becomes the v3 file of the same cube.
  CHECK(old.encode() == cube.encode());
}

TEST_CASE("hostile v3 octrees are refused with one line") {
  const std::array<int32_t, 8> leaves = {0, 0, 0, 0, 0, 0, 0, 0};
  CHECK(error_of(v3_file(octree(0, {{7, 0, 0, 0, 0, 0, 0, 0}, leaves}))) ==
        "h.cube: octree node 0 of voxel 0 has child index 7 (must be a later node, 1..1, or 0 for a leaf)");
  // A cycle needs a child that is not later than its parent.
  CHECK(error_of(v3_file(octree(0, {{1, 0, 0, 0, 0, 0, 0, 0}, {0, 0, 1, 0, 0, 0, 0, 0}}))).find(
            "h.cube: octree node 1 of voxel 0 has child index 1") == 0);
  CHECK(error_of(v3_file(octree(0, {{1, 0, 0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 0, 0, -1}}))).find(
            "has child index -1") != std::string::npos);
  CHECK(error_of(v3_file(octree(0, {{1, 1, 0, 0, 0, 0, 0, 0}, leaves}))) ==
        "h.cube: octree node 1 of voxel 0 has two parents");
  CHECK(error_of(v3_file(octree(0, {{0, 0, 0, 0, 0, 0, 0, 0}, leaves}))) ==
        "h.cube: octree node 1 of voxel 0 is not reachable");
  // Depth bombs: a chain deeper than the file's limit, a limit above 20.
  std::vector<std::array<int32_t, 8>> chain;
  for (int j = 0; j < 30; ++j) chain.push_back({j + 1, 0, 0, 0, 0, 0, 0, 0});
  chain.push_back(leaves);
  CHECK(error_of(v3_file(octree(0, chain), 12)) == "h.cube: octree of voxel 0 deeper than its limit of 12");
  CHECK(error_of(v3_file(octree(0, {leaves}), 21)) == "h.cube: octree depth limit 21 (at most 20)");
  // Counts that the file cannot hold, checked before allocating.
  ByteWriter huge;
  huge.u32(1);
  huge.u32(0);
  huge.u32(900000);
  huge.bytes(std::string(64, '\0'));
  CHECK(error_of(v3_file(huge.str())) == "h.cube: voxel 0 declares 900000 octree nodes, more than the file holds");
  ByteWriter many;
  many.u32(1);
  many.u32(0);
  many.u32(0x7fffffff);
  many.bytes(std::string(64, '\0'));
  CHECK(error_of(v3_file(many.str())) == "h.cube: more than 1048576 octree nodes");
  ByteWriter voxels;
  voxels.u32(1000);
  CHECK(error_of(v3_file(voxels.str())) == "h.cube: declares 1000 refined voxels, the lattice has 1");
  CHECK(error_of(v3_file(octree(3, {leaves}))) == "h.cube: refined voxel index 3 outside the lattice");
  CHECK(error_of(v3_file(octree(0, {leaves}), 20, 0)) == "h.cube: a uniform cube with refined voxels");
  CHECK(error_of(v3_file(octree(0, {leaves}), 20, 2)) == "h.cube: unknown structure 2");
}
