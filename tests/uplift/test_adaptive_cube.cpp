// The adaptive moment cube (issue 15, uplift/MOMENT_CUBE.md): every
// distinct-RGB constraint seeded and returned exactly, no cracks across
// coarse/fine faces, unconstrained colours unharmed, files v2 and v3.
#include <doctest/doctest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "sanitized.h"
#include "uplift/builtin_data.h"
#include "uplift/colorimetry.h"
#include "common/error.h"
#include "uplift/evaluation.h"
#include "uplift/illuminant.h"
#include "uplift/moment_fit.h"
#include "uplift/rgb_space.h"

using namespace prism;

namespace {

SpectraTable builtin_table(const char* path) {
  return parse_spectra_csv(*builtin::find_file(path), path, SpectrumKind::Reflectance);
}

// A dense synthetic atlas: mixtures of pairs of CES-99 spectra, scaled into
// a narrow band so that many share the voxels of a coarse lattice.
SpectraTable crowded_atlas(int n) {
  const SpectraTable ces = builtin_table("reflectances/cie_ces99.csv");
  SpectraTable atlas;
  atlas.wavelengths = ces.wavelengths;
  std::mt19937 rng(15);
  std::uniform_int_distribution<size_t> pick(0, ces.names.size() - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < n; ++k) {
    const auto& a = ces.columns[pick(rng)];
    const auto& b = ces.columns[pick(rng)];
    const double t = u(rng), scale = 0.3 + 0.3 * u(rng);
    std::vector<double> s(a.size());
    for (size_t i = 0; i < s.size(); ++i) s[i] = scale * (t * a[i] + (1 - t) * b[i]);
    atlas.columns.push_back(std::move(s));
    atlas.names.push_back("mix" + std::to_string(k));
  }
  return atlas;
}

// Test cubes: small lattices (the seeding cost, 8 corner fits per
// constraint, does not depend on the resolution).
MomentFitOptions options(const SpectraTable& t, int res) {
  MomentFitOptions o;
  o.res = res;
  o.constraints = t;
  return o;
}

MomentCube fit(const SpectraTable& t, int res, CubeStructure s = CubeStructure::Adaptive,
               MomentFitReport* rep = nullptr) {
  MomentFitOptions o = options(t, res);
  o.structure = s;
  return fit_moment_cube(o, rep);
}

const MomentCube& ces_cube() {
  static const MomentCube c = fit(builtin_table("reflectances/cie_ces99.csv"), 10);
  return c;
}
const MomentCube& atlas_cube() {
  static const MomentCube c = fit(crowded_atlas(40), 6);
  return c;
}
const MomentCube& cc_cube() {
  static const MomentCube c = fit(builtin_table("reflectances/colorchecker_n_ohta.csv"), 4);
  return c;
}

// The CES-99 cube, the largest fit of this file, is left out under
// AddressSanitizer (tools/setup.sh's second stage, where it was about half
// of this entry's time); the atlas and ColorChecker cubes there run the
// same code (seeds, refined voxels, octree descents), and the release
// stage checks all three.
constexpr bool kSanitized = test::kSanitized;  // tests/uplift/sanitized.h (clang has no __SANITIZE_ADDRESS__)
std::vector<const MomentCube*> with_ces(std::vector<const MomentCube*> cubes) {
  if (!kSanitized) cubes.insert(cubes.begin(), &ces_cube());
  return cubes;
}

// Worst difference between the lookup at each seeded constraint's RGB and its
// stored representation, on the 1 nm grid; counts the seeded ones.
double worst_seed_error(const MomentCube& cube, size_t& seeded) {
  double worst = 0;
  seeded = 0;
  for (size_t c = 0; c < cube.constraint_names().size(); ++c) {
    const SeedRep* s = cube.seed(c);
    if (!s) continue;
    ++seeded;
    for (int i = 0; i < kGridCount; i += 4) {
      float lambda[4], cosp[4], got[4], own[4];
      for (int j = 0; j < 4; ++j) lambda[j] = float(grid_lambda(std::min(i + j, kGridCount - 1)));
      cube.reflectance(s->rgb, lambda, got);
      cos_phase4(lambda, cosp);
      evaluate_lagrange4_cos(cube.seed_lagrange(*s), s->count, cosp, own);
      for (int j = 0; j < 4; ++j)
        worst = std::max(worst, double(std::abs(got[j] - std::clamp(own[j], 0.0f, 1.0f))));
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("adaptive: every distinct-RGB constraint inside the cube is seeded and comes back exactly") {
  for (const MomentCube* cube : with_ces({&cc_cube(), &atlas_cube()})) {
    size_t seeded = 0, outside = 0, other = 0;
    for (ConstraintStatus s : cube->constraint_status()) {
      outside += s == ConstraintStatus::OutsideCube;
      other += s == ConstraintStatus::Collision || s == ConstraintStatus::Metamer;
    }
    const double worst = worst_seed_error(*cube, seeded);
    MESSAGE(cube->describe() << ": " << seeded << " seeded, " << outside << " outside the cube, "
                             << cube->tree().refined().size() << " refined voxels; worst difference to the stored "
                                                                 "representation on the 1 nm grid "
                             << worst);
    CHECK(other == 0);
    CHECK(seeded + outside == cube->constraint_names().size());
    CHECK(worst < 1e-6);
  }
  // The uniform lattice of the same resolution drops constraints.
  MomentFitReport rep;
  fit(crowded_atlas(40), 6, CubeStructure::Uniform, &rep);
  MESSAGE("uniform 6^3: " << rep.collisions.size() << " of 40 atlas constraints not seeded (collisions)");
  CHECK(rep.collisions.size() >= 8);
  CHECK(atlas_cube().tree().refined().size() > 0);
}

TEST_CASE("adaptive: lookups are continuous across every face, coarse/fine faces included") {
  // Every face of every octree leaf and of the top voxels, probed on a 4x4
  // grid of points just either side, and the top lattice's faces on a grid.
  const float lambda[4] = {433.3f, 512.7f, 587.1f, 655.9f};
  for (const MomentCube* cube : {&ces_cube(), &atlas_cube()}) {
    const int res = cube->header().res;
    double worst = 0;
    size_t probes = 0;
    float worst_at[3] = {0, 0, 0};
    int worst_axis = 0;
    // A crack is a jump that stays as the probe closes in; the seed blend is
    // continuous but steep next to a constraint that lies very close to a
    // face (0.06 / 0.01 / 0.001 / 0.0001 at ±1e-4 / 1e-5 / 1e-6 / 1e-7 in
    // the worst place of the CES-99 6^3 cube), so probe a few float steps
    // either side of the face.
    const float kEps = 2.5e-7f;
    auto probe = [&](float a[3], int axis, float x, float eps) {
      float b[3];
      std::memcpy(b, a, sizeof b);
      a[axis] = x - eps;
      b[axis] = x + eps;
      float oa[4], ob[4];
      cube->reflectance(a, lambda, oa);
      cube->reflectance(b, lambda, ob);
      ++probes;
      for (int i = 0; i < 4; ++i) {
        const double j = std::abs(oa[i] - ob[i]);
        if (j > worst) {
          worst = j;
          std::copy(a, a + 3, worst_at);
          worst_axis = axis;
        }
      }
    };
    const double top = 1.0 / (res - 1);
    for (const TreeLeaf& l : cube->tree().leaves()) {
      const uint32_t vr = uint32_t(res - 1);
      const uint32_t vc[3] = {l.voxel % vr, (l.voxel / vr) % vr, l.voxel / (vr * vr)};
      double lo[3], size = top * l.size / kKeyUnit;
      for (int a = 0; a < 3; ++a) lo[a] = top * (vc[a] + double(l.lo[a]) / kKeyUnit);
      const float eps = kEps;
      for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side) {
          const float x = float(lo[axis] + side * size);
          if (x <= eps || x >= 1 - eps) continue;
          for (int u = 0; u < 4; ++u)
            for (int v = 0; v < 4; ++v) {
              float p[3];
              const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
              p[a1] = float(lo[a1] + size * (u + 0.5) / 4);
              p[a2] = float(lo[a2] + size * (v + 0.5) / 4);
              probe(p, axis, x, eps);
            }
        }
    }
    for (int face = 1; face < res - 1; ++face)
      for (float u = 0.013f; u < 1.0f; u += 0.037f)
        for (float v = 0.021f; v < 1.0f; v += 0.041f)
          for (int axis = 0; axis < 3; ++axis) {
            float p[3] = {u, v, 0.5f * (u + v)};
            probe(p, axis, float(face * top), kEps);
          }
    MESSAGE(cube->describe() << ": worst jump across a face " << worst << " over " << probes << " probe pairs, at RGB " << worst_at[0]
                             << " " << worst_at[1] << " " << worst_at[2] << " across axis " << worst_axis);
    CHECK(worst < 1e-3);
  }
}

TEST_CASE("adaptive: unconstrained colours round-trip under D65") {
  const SpectrumToRgb to_rgb(rgb_space(RgbSpaceId::SRGB), illuminant("D65"));
  const Vec3& white = to_rgb.colorimeter().white();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const MomentCube* cube : with_ces({&atlas_cube()})) {
    double sum = 0, worst = 0;
    const int n = 3000;
    for (int i = 0; i < n; ++i) {
      const Vec3 rgb = {u(rng), u(rng), u(rng)};
      const GridSpectrum s = uplift_on_grid(*cube, rgb);
      const double de =
          ciede2000(xyz_to_lab(to_rgb.rgb_to_xyz(rgb), white), xyz_to_lab(to_rgb.colorimeter().xyz(s), white));
      sum += de;
      worst = std::max(worst, de);
    }
    MESSAGE(cube->describe() << ": random sRGB round trip under D65, mean ΔE00 " << sum / n << ", max " << worst);
    CHECK(sum / n <= 0.01);
    CHECK(worst <= 0.5);
  }
}

TEST_CASE("adaptive: metamers are reported by name and the kept one is the user's choice") {
  SpectraTable t = builtin_table("reflectances/colorchecker_n_ohta.csv");
  t.names.resize(6);
  t.columns.resize(6);
  // A twin of column 2: the same RGB, another name.
  t.names.push_back("twin");
  t.columns.push_back(t.columns[2]);
  MomentFitOptions o = options(t, 3);
  MomentFitReport rep;
  MomentCube first = fit_moment_cube(o, &rep);
  REQUIRE(rep.metamers.size() == 1);
  CHECK(rep.metamers[0].find("twin (metamer of " + t.names[2]) == 0);
  CHECK(first.constraint_status()[6] == ConstraintStatus::Metamer);
  CHECK(first.metamer_of(6) == 2);
  o.keep = {"twin"};
  MomentCube chosen = fit_moment_cube(o, &rep);
  CHECK(chosen.constraint_status()[2] == ConstraintStatus::Metamer);
  CHECK(chosen.constraint_status()[6] == ConstraintStatus::Seeded);
  o.keep = {"nobody"};
  CHECK_THROWS_AS(fit_moment_cube(o), Error);
}

TEST_CASE("adaptive: the same bytes from 1 and 2 threads") {
  MomentFitOptions o = options(crowded_atlas(12), 3);
  std::string one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = fit_moment_cube(o).encode();
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = fit_moment_cube(o).encode();
  }
  CHECK(one == two);
  CHECK(MomentCube::decode(one, "a.cube").tree().refined().size() > 0);
}
