#include "uplift/moment_cube.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#ifdef __F16C__
#include <immintrin.h>
#endif

#include "common/error.h"
#include "common/hot_text.h"
#include "uplift/illuminant.h"
#include "uplift/lattice.h"
#include "uplift/moments.h"

namespace prism {

MomentCube::Builder::Builder(CubeHeader h, std::vector<std::string> names, std::vector<ConstraintStatus> status,
                             std::vector<int32_t> metamer_of, CubeStructure structure, int max_depth,
                             std::vector<RefinedVoxel> refined) {
  cube.header_ = std::move(h);
  cube.names_ = std::move(names);
  cube.status_ = std::move(status);
  cube.metamer_of_ = std::move(metamer_of);
  cube.metamer_of_.resize(cube.names_.size(), -1);
  cube.structure_ = structure;
  cube.max_depth_ = max_depth;
  cube.refined_ = std::move(refined);
  cube.first_.push_back(0);
}

void MomentCube::Builder::add(int32_t id, const std::vector<double>& m, const std::vector<double>& a) {
  MomentRep r;
  r.id = id;
  r.count = static_cast<uint8_t>(m.size());
  r.offset = static_cast<uint32_t>(cube.moments_.size());
  for (size_t i = 0; i < m.size(); ++i) {
    cube.moments_.push_back(static_cast<float>(m[i]));
    cube.lagrange_.push_back(static_cast<float>(a[i]));
  }
  cube.reps_.push_back(r);
}

void MomentCube::Builder::add_basis(int32_t id, const BasisCode& code) {
  MomentRep r;
  r.id = id;
  r.count = 0;
  r.offset = static_cast<uint32_t>(cube.codes_.size() / kBasisSize);
  cube.codes_.insert(cube.codes_.end(), code.begin(), code.end());
  cube.reps_.push_back(r);
}

void MomentCube::Builder::end_point() { cube.first_.push_back(static_cast<uint32_t>(cube.reps_.size())); }

void MomentCube::Builder::add_seed(size_t c, const float rgb[3], const std::vector<double>& m,
                                   const std::vector<double>& a) {
  if (cube.seed_of_.size() < cube.names_.size()) cube.seed_of_.resize(cube.names_.size(), -1);
  SeedRep s;
  std::copy(rgb, rgb + 3, s.rgb);
  s.count = static_cast<uint8_t>(m.size());
  s.offset = static_cast<uint32_t>(cube.moments_.size());
  for (size_t i = 0; i < m.size(); ++i) {
    cube.moments_.push_back(static_cast<float>(m[i]));
    cube.lagrange_.push_back(static_cast<float>(a[i]));
  }
  cube.seed_of_[c] = static_cast<int32_t>(cube.seeds_.size());
  cube.seeds_.push_back(s);
}

MomentCube MomentCube::Builder::finish() {
  cube.seed_of_.resize(cube.names_.size(), -1);
  cube.finish("the fitted cube");
  return std::move(cube);
}

size_t MomentCube::memory_bytes() const {
  size_t names = 0;
  for (const auto& n : names_) names += n.size() + sizeof(std::string);
  size_t tree = 0;
  for (const RefinedVoxel& v : refined_) tree += sizeof(v) + v.nodes.size() * sizeof(OctreeNode);
  return first_.size() * sizeof(uint32_t) + reps_.size() * sizeof(MomentRep) +
         (moments_.size() + lagrange_.size() + tables_.size() + seed_rows_.size() + basis_.table().size()) * sizeof(float) +
         codes_.size() * sizeof(uint16_t) + names +
         status_.size() + metamer_of_.size() * sizeof(int32_t) + seeds_.size() * sizeof(SeedRep) +
         seed_of_.size() * sizeof(int32_t) + records_.size() * sizeof(DensePoint) +
         voxel_ref_.size() * sizeof(int32_t) + nodes_.size() * sizeof(Node) + cells_.size() * sizeof(Cell) + tree;
}

std::string MomentCube::describe() const {
  return std::string("moment ") + rgb_space(header_.space).name + " " + std::to_string(header_.res) + "^3" +
         (refined_.empty() ? "" : " (+" + std::to_string(cells_.size()) + " cells)") + " under " +
         header_.illuminant + ", " + std::to_string(names_.size()) + " constraints";
}

void MomentCube::average_reflectance(size_t point, const float lambda[4], const float cos_phase[4], float out[4]) const {
  const MomentRep* b = reps_begin(point);
  const MomentRep* e = reps_end(point);
  float acc[4] = {0, 0, 0, 0};
  for (const MomentRep* r = b; r != e; ++r) {
    float s[4];
    if (r->basis()) {
      BasisCode c = code(*r);
      evaluate_basis4(c.data(), lambda, s);
    } else {
      evaluate_lagrange4_cos(lagrange(*r), r->count, cos_phase, s);
    }
    for (int i = 0; i < 4; ++i) acc[i] += s[i];
  }
  const float inv = b == e ? 0.0f : 1.0f / static_cast<float>(e - b);
  for (int i = 0; i < 4; ++i) out[i] = acc[i] * inv;
}

namespace {
// 1 at q, falling linearly to 0 at t = 0 and t = 1.
inline float tent(float t, float q) { return t <= q ? t / q : (1 - t) / (1 - q); }

inline void trilinear_weights(const float t[3], float w[8]) {
  const float tx = t[0], ty = t[1], tz = t[2];
  w[0] = (1 - tx) * (1 - ty) * (1 - tz);
  w[1] = tx * (1 - ty) * (1 - tz);
  w[2] = (1 - tx) * ty * (1 - tz);
  w[3] = tx * ty * (1 - tz);
  w[4] = (1 - tx) * (1 - ty) * tz;
  w[5] = tx * (1 - ty) * tz;
  w[6] = (1 - tx) * ty * tz;
  w[7] = tx * ty * tz;
}

// Linear interpolation at 4 wavelengths in a row sampled every `step` nm.
template <int Step, int Count>
struct RowLerp {
  int j[4];
  float f[4];
  explicit RowLerp(const float lambda[4]) {
    for (int i = 0; i < 4; ++i) {
      float x = (lambda[i] - float(kLambdaMin)) * (1.0f / Step);
      x = x > 0.0f ? (x < float(Count - 1) ? x : float(Count - 1)) : 0.0f;
      int k = static_cast<int>(x);
      j[i] = k > Count - 2 ? Count - 2 : k;
      f[i] = x - float(j[i]);
    }
  }
  float at(const float* row, int i) const { return row[j[i]] + f[i] * (row[j[i] + 1] - row[j[i]]); }
};
using GridLerp = RowLerp<1, kGridCount>;
using TableLerp = RowLerp<kRowStep, kRowCount>;

// The 8 binary16 coefficients of a record as two float quads (exact).
inline void decode_halves(const void* record, fast::f4& lo, fast::f4& hi) {
#ifdef __F16C__
  __m128i v;
  std::memcpy(&v, record, sizeof v);
  const __m128 l = _mm_cvtph_ps(v), h = _mm_cvtph_ps(_mm_unpackhi_epi64(v, v));
  std::memcpy(&lo, &l, sizeof lo);
  std::memcpy(&hi, &h, sizeof hi);
#else
  typedef uint32_t u4 __attribute__((vector_size(16)));
  uint16_t h[8];
  std::memcpy(h, record, sizeof h);
  auto quad = [](const uint16_t* p) {
    const u4 x = {p[0], p[1], p[2], p[3]};
    // The magnitude bits in a float's place are off by 2^112 in the exponent.
    const fast::f4 m = (fast::f4)((x & 0x7FFFu) << 13) * 0x1p112f;
    return (fast::f4)((u4)m | ((x & 0x8000u) << 16));
  };
  lo = quad(h);
  hi = quad(h + 4);
#endif
}

// The learned basis T(λ) at 4 wavelengths, linearly interpolated on the
// 1 nm grid: per basis function one quad (its values at the 4 wavelengths).
struct BasisAt {
  fast::f4 t[kBasisSize];
  BasisAt(const float* table, const float lambda[4]) {
    const GridLerp g(lambda);
    for (int i = 0; i < 4; ++i) {
      const float* r0 = table + size_t(g.j[i]) * kBasisSize;
      for (int k = 0; k < kBasisSize; ++k) t[k][i] = r0[k] + g.f[i] * (r0[k + kBasisSize] - r0[k]);
    }
  }
  // A record's spectrum at the 4 wavelengths, clamped to [0, 1] (each
  // corner is its own spectrum; a blend of clamped corners has the blended
  // colour, as for moment records).
  fast::f4 eval(const void* record) const {
    fast::f4 lo, hi;
    decode_halves(record, lo, hi);
    fast::f4 v = lo[0] * t[0] + lo[1] * t[1] + lo[2] * t[2] + lo[3] * t[3] + hi[0] * t[4] + hi[1] * t[5] +
                 hi[2] * t[6] + hi[3] * t[7];
    v = v < 0.0f ? fast::splat(0.0f) : v;
    v = v > 1.0f ? fast::splat(1.0f) : v;
    return v;
  }
};
}  // namespace

void MomentCube::evaluate_basis4(const void* code, const float lambda[4], float out[4]) const {
  const fast::f4 v = BasisAt(basis_.table().data(), lambda).eval(code);
  std::memcpy(out, &v, sizeof v);
}

// Trilinear blend of 8 corner values: 3-moment records evaluated directly,
// tabulated ones from their rows.
PRISM_HOT void MomentCube::corner_blend(const DensePoint* const d[8], const float w[8], const float lambda[4],
                                        float v[4]) const {
  const TableLerp g(lambda);
  float cosp[4];
  cos_phase4(lambda, cosp);
  for (int i = 0; i < 4; ++i) v[i] = 0;
  if (!basis_.empty()) {
    // A learned-basis cube: codes, marked 3-moment records and rows.
    const BasisAt at(basis_.table().data(), lambda);
    fast::f4 acc = fast::splat(0.0f);
    for (int k = 0; k < 8; ++k) {
      fast::f4 s;
      if (d[k]->tabulated()) {
        for (int i = 0; i < 4; ++i) s[i] = g.at(row(d[k]->row()), i);
      } else if (d[k]->moment3()) {
        float m[4];
        evaluate_lagrange4_cos(d[k]->a, 3, cosp, m);
        std::memcpy(&s, m, sizeof s);
      } else {
        s = at.eval(d[k]->a);
      }
      acc += w[k] * s;
    }
    std::memcpy(v, &acc, sizeof acc);
    return;
  }
  for (int k = 0; k < 8; ++k) {
    float s[4];
    if (d[k]->tabulated()) {
      for (int i = 0; i < 4; ++i) s[i] = g.at(row(d[k]->row()), i);
    } else {
      evaluate_lagrange4_cos(d[k]->a, 4, cosp, s);
    }
    for (int i = 0; i < 4; ++i) v[i] += w[k] * s[i];
  }
}

void MomentCube::cell_reflectance(const Cell& cell, const float w[8], const float t[3], const float lambda[4],
                                  float v[4]) const {
  const DensePoint* d[8];
  for (int k = 0; k < 8; ++k) d[k] = &records_[cell.corner[k]];
  if (cell.seed < 0) {
    corner_blend(d, w, lambda, v);
    return;
  }
  const SeedRep& sd = seeds_[cell.seed];
  const float beta = tent(t[0], sd.q[0]) * tent(t[1], sd.q[1]) * tent(t[2], sd.q[2]);
  const TableLerp g(lambda);
  const GridLerp fine(lambda);
  float family[4] = {0, 0, 0, 0};
  for (int k = 0; k < 8; ++k)
    for (int i = 0; i < 4; ++i) family[i] += w[k] * g.at(row(sd.family[k]), i);
  float average[4] = {family[0], family[1], family[2], family[3]};
  if (sd.shared) corner_blend(d, w, lambda, average);
  for (int i = 0; i < 4; ++i)
    v[i] = beta * (family[i] + fine.at(seed_row(sd.residual), i)) + (1 - beta) * average[i];
}

PRISM_HOT void MomentCube::reflectance(const float rgb[3], const float lambda[4], float out[4]) const {
  using fast::f4;
  const int res = header_.res;
  const VoxelPosition p = locate(res, rgb);
  const size_t base = (size_t(p.i[2]) * res + p.i[1]) * res + p.i[0];
  const size_t dy = size_t(res), dz = size_t(res) * res;
  const size_t corner[8] = {base, base + 1, base + dy, base + 1 + dy, base + dz, base + 1 + dz, base + dy + dz,
                            base + 1 + dy + dz};
  float w[8];
  trilinear_weights(p.t, w);
  const DensePoint* d[8];
  bool all_dense = true;
  for (int k = 0; k < 8; ++k) {
    d[k] = &records_[corner[k]];
    all_dense = all_dense && !d[k]->marked();
  }
  if (all_dense && !d[0]->flagged() && !basis_.empty()) {
    // The common case of a learned-basis cube: 8 corners, each an 8-term
    // sum over the basis at the 4 wavelengths, clamped, no atan.
    const BasisAt at(basis_.table().data(), lambda);
    fast::f4 acc = fast::splat(0.0f);
    for (int k = 0; k < 8; ++k) acc += w[k] * at.eval(d[k]->a);
    // The weights sum to 1 only to float rounding.
    acc = acc > 1.0f ? fast::splat(1.0f) : acc;
    std::memcpy(out, &acc, sizeof acc);
    return;
  }
  if (all_dense && !d[0]->flagged()) {
    // The common case, straight-line: 8 corners with one 3- or 4-moment
    // representation each, Σ a_l cos(lφ) = a0 + a1 x + a2 (2x² - 1) +
    // a3 (2x (2x² - 1) - x), the 8 atans independent of each other.
    f4 lam;
    std::memcpy(&lam, lambda, sizeof lam);
    const f4 x = fast::cos_phase4(lam);
    const f4 x2 = 2.0f * x * x - 1.0f;
    const f4 x3 = 2.0f * x * x2 - x;
    f4 acc = fast::splat(0.0f);
    for (int k = 0; k < 8; ++k) {
      const f4 series = d[k]->a[0] + d[k]->a[1] * x + d[k]->a[2] * x2 + d[k]->a[3] * x3;
      acc += w[k] * (fast::atan4(series) * 0.318309886183790672f + 0.5f);
    }
    acc = acc < 0.0f ? fast::splat(0.0f) : acc;
    acc = acc > 1.0f ? fast::splat(1.0f) : acc;
    std::memcpy(out, &acc, sizeof acc);
    return;
  }
  float v[4];
  const int32_t ref = voxel_ref_[(size_t(p.i[2]) * (res - 1) + p.i[1]) * (res - 1) + p.i[0]];
  if (ref == kPlainVoxel) {
    corner_blend(d, w, lambda, v);
  } else if (ref < 0) {
    cell_reflectance(cells_[-2 - ref], w, p.t, lambda, v);
  } else {
    // A refined voxel: descend its octree in double precision.
    int vi[3];
    double td[3];
    local_position(res, rgb, vi, td);
    int32_t n = ref;
    for (;;) {
      int c = 0;
      for (int a = 0; a < 3; ++a) {
        const int b = td[a] >= 0.5 ? 1 : 0;
        td[a] = 2 * td[a] - b;
        c |= b << a;
      }
      n = nodes_[n].child[c];
      if (n < 0) break;
    }
    const float t[3] = {float(td[0]), float(td[1]), float(td[2])};
    float wl[8];
    trilinear_weights(t, wl);
    cell_reflectance(cells_[-1 - n], wl, t, lambda, v);
  }
  for (int i = 0; i < 4; ++i) out[i] = v[i] < 0.0f ? 0.0f : (v[i] > 1.0f ? 1.0f : v[i]);
}

uint32_t MomentCube::new_row() {
  if (tables_.size() / kRowCount >= kMaxRows)
    throw Error("moment cube: more than " + std::to_string(kMaxRows) + " tabulated points");
  tables_.resize(tables_.size() + kRowCount);
  return static_cast<uint32_t>(tables_.size() / kRowCount - 1);
}

void MomentCube::finish(const std::string& source) {
  const int res = header_.res;
  if (tree_.res() != res || tree_.refined().size() != refined_.size()) tree_ = CellTree(res, refined_);
  const size_t points = tree_.point_count();
  if (first_.size() != points + 1)
    throw Error(source + ": " + std::to_string(first_.size() - 1) + " lattice points stored, the structure has " +
                std::to_string(points));
  tables_.clear();
  seed_rows_.clear();
  records_.assign(points, DensePoint{{0, 0, 0, 0}});
  // Evaluates f(cos φ of 4 wavelengths, out) at every sample of a row.
  auto fill = [&](float* dst, int count, int step, auto&& f) {
    for (int i = 0; i < count; i += 4) {
      float lambda[4], cosp[4], v[4];
      for (int j = 0; j < 4; ++j) lambda[j] = float(kLambdaMin + step * std::min(i + j, count - 1));
      cos_phase4(lambda, cosp);
      f(lambda, cosp, v);
      for (int j = 0; j < 4 && i + j < count; ++j) dst[i + j] = v[j];
    }
  };
  // Rows read by linear interpolation between kRowStep nm samples change a
  // spectrum's colour slightly. Each row gets the least-norm offset of its
  // samples that restores the colour of the spectrum it tabulates, in the
  // cube's RGB under the space's white (the default fitting illuminant; a
  // cube file never makes the loader read an illuminant file).
  const SpectrumToRgb to_rgb(rgb_space(header_.space), illuminant(rgb_space(header_.space).white_name));
  double knot_w[3][kRowCount] = {};
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < kGridCount; ++i) {
      const int j = std::min(i / kRowStep, kRowCount - 2);
      const double f = double(i - j * kRowStep) / kRowStep;
      knot_w[a][j] += (1 - f) * to_rgb.weights()[a][i];
      knot_w[a][j + 1] += f * to_rgb.weights()[a][i];
    }
  Mat3 gram{};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int j = 0; j < kRowCount; ++j) gram[a][b] += knot_w[a][j] * knot_w[b][j];
  const Mat3 gram_inv = inverse(gram);
  std::vector<float> grid(kGridCount);
  auto fill_row = [&](uint32_t r, auto&& f) {
    fill(grid.data(), kGridCount, 1, f);
    float* dst = tables_.data() + size_t(r) * kRowCount;
    double miss[3];
    for (int a = 0; a < 3; ++a) {
      double want = 0, have = 0;
      for (int i = 0; i < kGridCount; ++i) want += to_rgb.weights()[a][i] * grid[i];
      for (int j = 0; j < kRowCount; ++j) have += knot_w[a][j] * grid[j * kRowStep];
      miss[a] = want - have;
    }
    double coef[3];
    for (int b = 0; b < 3; ++b) coef[b] = gram_inv[b][0] * miss[0] + gram_inv[b][1] * miss[1] + gram_inv[b][2] * miss[2];
    for (int j = 0; j < kRowCount; ++j)
      dst[j] = float(grid[j * kRowStep] + coef[0] * knot_w[0][j] + coef[1] * knot_w[1][j] + coef[2] * knot_w[2][j]);
  };
  // Independent points: a dense record or a row of their average; a row for
  // every point a hanging point interpolates.
  std::vector<char> interpolated(points, 0);
  for (size_t p = tree_.top_points(); p < points; ++p)
    if (tree_.hanging(p))
      for (const auto& term : tree_.stencil(p)) interpolated[term.first] = 1;
  for (size_t p = 0; p < points; ++p) {
    const MomentRep* b = reps_begin(p);
    const MomentRep* e = reps_end(p);
    if (tree_.hanging(p)) {
      for (const MomentRep* r = b; r != e; ++r)
        if (r->id == kNoConstraint)
          throw Error(source + ": hanging lattice point " + std::to_string(p) + " holds an unconstrained representation");
      continue;
    }
    if (b == e) throw Error(source + ": lattice point " + std::to_string(p) + " has no representation");
    if (!basis_.empty()) {
      // A learned-basis cube: its dense records are codes, or marked
      // 3-moment records (fill points the basis could not give their
      // colour); everything else is a row.
      if (e - b == 1 && b->id == kNoConstraint && b->basis() && !interpolated[p]) {
        records_[p].set_code(code(*b));
        continue;
      }
      if (e - b == 1 && b->id == kNoConstraint && b->count == 3 && !interpolated[p]) {
        records_[p].set_moment3(lagrange(*b));
        continue;
      }
    } else if (e - b == 1 && b->id == kNoConstraint && (b->count == 3 || b->count == 4) && !interpolated[p] &&
        (b->count == 3 || std::isfinite(lagrange(*b)[3]))) {
      std::copy(lagrange(*b), lagrange(*b) + 3, records_[p].a);
      records_[p].set_a3(b->count == 4 ? lagrange(*b)[3] : 0.0f);
      continue;
    }
    const uint32_t r = new_row();
    records_[p].set_row(r);
    fill_row(r, [&](const float* lambda, const float* cosp, float* v) { average_reflectance(p, lambda, cosp, v); });
  }
  // Hanging points: the same combination of their stencil points' rows.
  for (size_t p = tree_.top_points(); p < points; ++p) {
    if (!tree_.hanging(p)) continue;
    const uint32_t r = new_row();
    float* dst = tables_.data() + size_t(r) * kRowCount;
    for (const auto& [q, wq] : tree_.stencil(p)) {
      const float* src = row(records_[q].row());
      for (int i = 0; i < kRowCount; ++i) dst[i] += float(wq) * src[i];
    }
    records_[p].set_row(r);
  }
  // Voxel references, octree nodes (global) and cells.
  const size_t voxels = size_t(res - 1) * (res - 1) * (res - 1);
  voxel_ref_.assign(voxels, kPlainVoxel);
  nodes_.clear();
  cells_.clear();
  for (const TreeLeaf& l : tree_.leaves()) {
    Cell c;
    std::copy(l.corner, l.corner + 8, c.corner);
    c.seed = -1;
    cells_.push_back(c);
  }
  for (size_t r = 0; r < refined_.size(); ++r) {
    const int32_t offset = static_cast<int32_t>(nodes_.size());
    voxel_ref_[refined_[r].voxel] = offset;
    for (size_t j = 0; j < refined_[r].nodes.size(); ++j) {
      Node n;
      for (int c = 0; c < 8; ++c) {
        const int32_t k = refined_[r].nodes[j].child[c];
        n.child[c] = k > 0 ? offset + k : -1 - static_cast<int32_t>(tree_.leaf_of(r, j, c));
      }
      nodes_.push_back(n);
    }
  }
  // Seeds: their cell, q, R_c and family rows.
  for (size_t c = 0; c < seed_of_.size(); ++c) {
    if (seed_of_[c] < 0) continue;
    SeedRep& sd = seeds_[seed_of_[c]];
    const VoxelPosition vp = locate(res, sd.rgb);
    const size_t voxel = (size_t(vp.i[2]) * (res - 1) + vp.i[1]) * (res - 1) + vp.i[0];
    int32_t& ref = voxel_ref_[voxel];
    size_t cell;
    if (ref == kPlainVoxel) {
      const size_t base = (size_t(vp.i[2]) * res + vp.i[1]) * res + vp.i[0];
      Cell cl;
      for (int k = 0; k < 8; ++k) cl.corner[k] = uint32_t(base + (k & 1) + (k >> 1 & 1) * res + (k >> 2 & 1) * res * res);
      cl.seed = -1;
      cell = cells_.size();
      cells_.push_back(cl);
      ref = -2 - static_cast<int32_t>(cell);
      std::copy(vp.t, vp.t + 3, sd.q);
    } else if (ref < 0) {
      cell = size_t(-2 - ref);
    } else {
      int vi[3];
      double td[3];
      local_position(res, sd.rgb, vi, td);
      int32_t n = ref;
      for (;;) {
        int ch = 0;
        for (int a = 0; a < 3; ++a) {
          const int b = td[a] >= 0.5 ? 1 : 0;
          td[a] = 2 * td[a] - b;
          ch |= b << a;
        }
        n = nodes_[n].child[ch];
        if (n < 0) break;
      }
      cell = size_t(-1 - n);
      for (int a = 0; a < 3; ++a) sd.q[a] = float(td[a]);
    }
    Cell& cl = cells_[cell];
    if (cl.seed >= 0) {
      size_t other = 0;
      while (seed_of_[other] != cl.seed) ++other;
      throw Error(source + ": constraints '" + names_[other] + "' and '" + names_[c] + "' are both seeded in one cell");
    }
    cl.seed = seed_of_[c];
    sd.cell = static_cast<uint32_t>(cell);
    // The cell must carry c's family at all 8 corners.
    const MomentRep* own[8];
    for (int k = 0; k < 8; ++k) {
      own[k] = nullptr;
      for (const MomentRep* r = reps_begin(cl.corner[k]); r != reps_end(cl.corner[k]); ++r)
        if (r->id == int32_t(c)) own[k] = r;
      if (!own[k]) throw Error(source + ": seeded constraint '" + names_[c] + "' does not own the cell of its RGB");
    }
    // Keep q off the faces so that the tent stays well defined.
    for (float& q : sd.q) q = std::clamp(q, 1e-5f, 1 - 1e-5f);
    sd.shared = false;
    for (int k = 0; k < 8; ++k) {
      const uint32_t p = cl.corner[k];
      const bool alone = !tree_.hanging(p) && reps_end(p) - reps_begin(p) == 1;
      if (alone) {
        sd.family[k] = records_[p].row();
        continue;
      }
      sd.shared = true;
      sd.family[k] = new_row();
      fill_row(sd.family[k], [&](const float*, const float* cosp, float* v) { evaluate_lagrange4_cos(lagrange(*own[k]), own[k]->count, cosp, v); });
    }
    // R_c = own_c - Σ_k w_k(q) family_k, on the 1 nm grid (the families
    // interpolated from their rows exactly as the lookup does).
    sd.residual = static_cast<uint32_t>(seed_rows_.size() / kGridCount);
    seed_rows_.resize(seed_rows_.size() + kGridCount);
    float* rc = seed_rows_.data() + size_t(sd.residual) * kGridCount;
    fill(rc, kGridCount, 1, [&](const float*, const float* cosp, float* v) { evaluate_lagrange4_cos(seed_lagrange(sd), sd.count, cosp, v); });
    float w[8];
    trilinear_weights(sd.q, w);
    for (int i = 0; i < kGridCount; i += 4) {
      float lambda[4];
      for (int j = 0; j < 4; ++j) lambda[j] = float(kLambdaMin + std::min(i + j, kGridCount - 1));
      const TableLerp g(lambda);
      for (int j = 0; j < 4 && i + j < kGridCount; ++j) {
        float family = 0;
        for (int k = 0; k < 8; ++k) family += w[k] * g.at(row(sd.family[k]), j);
        rc[i + j] -= family;
      }
    }
  }
  // Flag the lower corner of every seeded or refined voxel, so that the
  // dense fast path (which tests it) never serves them.
  for (size_t v = 0; v < voxels; ++v) {
    if (voxel_ref_[v] == kPlainVoxel) continue;
    const size_t i = v % (res - 1), j = (v / (res - 1)) % (res - 1), k = v / (size_t(res - 1) * (res - 1));
    DensePoint& d = records_[(k * res + j) * res + i];
    if (!d.tabulated()) d.set_flag();
  }
}

}  // namespace prism
