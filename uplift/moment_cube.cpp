#include "uplift/moment_cube.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "uplift/error.h"
#include "uplift/lattice.h"
#include "uplift/moments.h"

namespace prism {

MomentCube::Builder::Builder(CubeHeader h, std::vector<std::string> names,
                             std::vector<ConstraintStatus> status) {
  cube.header_ = std::move(h);
  cube.names_ = std::move(names);
  cube.status_ = std::move(status);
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
  cube.finish_seeds("the fitted cube");
  return std::move(cube);
}

size_t MomentCube::memory_bytes() const {
  size_t names = 0;
  for (const auto& n : names_) names += n.size() + sizeof(std::string);
  return first_.size() * sizeof(uint32_t) + reps_.size() * sizeof(MomentRep) +
         (moments_.size() + lagrange_.size() + tables_.size()) * sizeof(float) + names + status_.size() +
         seeds_.size() * sizeof(SeedRep) + seed_of_.size() * sizeof(int32_t) + dense_.size() * sizeof(DensePoint);
}

std::string MomentCube::describe() const {
  return std::string("moment ") + rgb_space(header_.space).name + " " + std::to_string(header_.res) +
         "^3 under " + header_.illuminant + ", " + std::to_string(names_.size()) + " constraints";
}

void MomentCube::average_reflectance(size_t point, const float cos_phase[4], float out[4]) const {
  const MomentRep* b = reps_begin(point);
  const MomentRep* e = reps_end(point);
  float acc[4] = {0, 0, 0, 0};
  for (const MomentRep* r = b; r != e; ++r) {
    float s[4];
    evaluate_lagrange4_cos(lagrange(*r), r->count, cos_phase, s);
    for (int i = 0; i < 4; ++i) acc[i] += s[i];
  }
  const float inv = b == e ? 0.0f : 1.0f / static_cast<float>(e - b);
  for (int i = 0; i < 4; ++i) out[i] = acc[i] * inv;
}

inline void MomentCube::voxel_corners(const float rgb[3], size_t corner[8], float w[8], float t[3]) const {
  const int res = header_.res;
  const VoxelPosition p = locate(res, rgb);
  const size_t base = (size_t(p.i[2]) * res + p.i[1]) * res + p.i[0];
  const size_t dy = size_t(res), dz = size_t(res) * res;
  const size_t c[8] = {base, base + 1, base + dy, base + 1 + dy, base + dz, base + 1 + dz, base + dy + dz,
                       base + 1 + dy + dz};
  std::copy(c, c + 8, corner);
  const float tx = p.t[0], ty = p.t[1], tz = p.t[2];
  const float ww[8] = {(1 - tx) * (1 - ty) * (1 - tz), tx * (1 - ty) * (1 - tz), (1 - tx) * ty * (1 - tz),
                       tx * ty * (1 - tz),             (1 - tx) * (1 - ty) * tz, tx * (1 - ty) * tz,
                       (1 - tx) * ty * tz,             tx * ty * tz};
  std::copy(ww, ww + 8, w);
  std::copy(p.t, p.t + 3, t);
}

// A seeded voxel: some constraint id present at all 8 corners (only the
// voxel a constraint seeded has its id everywhere). Most voxels are unseeded
// and their corners hold one unconstrained representation each, so corner 0
// is tested first.
int32_t MomentCube::shared_id(const size_t corner[8]) const {
  for (const MomentRep* r = reps_begin(corner[0]); r != reps_end(corner[0]); ++r) {
    if (r->id == kNoConstraint) continue;
    bool everywhere = true;
    for (int k = 1; k < 8 && everywhere; ++k) {
      bool found = false;
      for (const MomentRep* q = reps_begin(corner[k]); q != reps_end(corner[k]); ++q)
        if (q->id == r->id) {
          found = true;
          break;
        }
      everywhere = found;
    }
    if (everywhere) return r->id;
  }
  return kNoConstraint;
}

namespace {
// 1 at q, falling linearly to 0 at t = 0 and t = 1.
inline float tent(float t, float q) { return t <= q ? t / q : (1 - t) / (1 - q); }
}  // namespace

namespace {
// Linear interpolation in a 1 nm row at 4 wavelengths.
struct GridLerp {
  int j[4];
  float f[4];
  GridLerp() = default;
  explicit GridLerp(const float lambda[4]) {
    for (int i = 0; i < 4; ++i) {
      float x = lambda[i] - float(kLambdaMin);
      x = x > 0.0f ? (x < float(kGridCount - 1) ? x : float(kGridCount - 1)) : 0.0f;
      int k = static_cast<int>(x);
      j[i] = k > kGridCount - 2 ? kGridCount - 2 : k;
      f[i] = x - float(j[i]);
    }
  }
  float at(const float* row, int i) const { return row[j[i]] + f[i] * (row[j[i] + 1] - row[j[i]]); }
};
}  // namespace

void MomentCube::reflectance(const float rgb[3], const float lambda[4], float out[4]) const {
  using fast::f4;
  size_t corner[8];
  float w[8], t[3];
  voxel_corners(rgb, corner, w, t);
  const DensePoint* d[8];
  bool all_dense = true;
  for (int k = 0; k < 8; ++k) {
    d[k] = &dense_[corner[k]];
    all_dense = all_dense && d[k]->table < 0;
  }
  if (all_dense) {
    // The common case, straight-line: 8 corners with one 3-moment
    // representation each, Σ a_l cos(lφ) = a0 + a1 x + a2 (2x² - 1), the 8
    // atans independent of each other.
    f4 lam;
    std::memcpy(&lam, lambda, sizeof lam);
    const f4 x = fast::cos_phase4(lam);
    const f4 x2 = 2.0f * x * x - 1.0f;
    f4 acc = fast::splat(0.0f);
    for (int k = 0; k < 8; ++k) {
      const f4 series = d[k]->a[0] + d[k]->a[1] * x + d[k]->a[2] * x2;
      acc += w[k] * (fast::atan4(series) * 0.318309886183790672f + 0.5f);
    }
    acc = acc < 0.0f ? fast::splat(0.0f) : acc;
    acc = acc > 1.0f ? fast::splat(1.0f) : acc;
    std::memcpy(out, &acc, sizeof acc);
    return;
  }
  float v[4] = {0, 0, 0, 0};
  // Only a tabulated corner can belong to a seeded voxel.
  const int32_t id = d[0]->table < 0 ? kNoConstraint : shared_id(corner);
  if (id == kNoConstraint) {
    const GridLerp g(lambda);
    float cosp[4];
    cos_phase4(lambda, cosp);
    for (int k = 0; k < 8; ++k) {
      float s[4];
      if (d[k]->table >= 0) {
        for (int i = 0; i < 4; ++i) s[i] = g.at(row(d[k]->table), i);
      } else {
        evaluate_lagrange4_cos(d[k]->a, 3, cosp, s);
      }
      for (int i = 0; i < 4; ++i) v[i] += w[k] * s[i];
    }
  } else {
    const SeedRep& sd = seeds_[seed_of_[id]];
    const float beta = tent(t[0], sd.q[0]) * tent(t[1], sd.q[1]) * tent(t[2], sd.q[2]);
    const GridLerp g(lambda);
    for (int i = 0; i < 4; ++i) {
      float family = 0;
      for (int k = 0; k < 8; ++k) family += w[k] * g.at(row(sd.table + 1 + k), i);
      float average = family;
      if (sd.shared) {
        average = 0;
        for (int k = 0; k < 8; ++k) average += w[k] * g.at(row(dense_[corner[k]].table), i);
      }
      v[i] = beta * (family + g.at(row(sd.table), i)) + (1 - beta) * average;
    }
  }
  for (int i = 0; i < 4; ++i) out[i] = v[i] < 0.0f ? 0.0f : (v[i] > 1.0f ? 1.0f : v[i]);
}

void MomentCube::finish_seeds(const std::string& source) {
  tables_.clear();
  const size_t points = first_.size() - 1;
  dense_.assign(points, DensePoint{{0, 0, 0}, -1});
  auto new_row = [&] {
    tables_.resize(tables_.size() + kGridCount);
    return static_cast<uint32_t>(tables_.size() / kGridCount - 1);
  };
  // Evaluates f(cos φ of 4 grid wavelengths, out) over the whole grid into row r.
  auto fill_row = [&](uint32_t r, auto&& f) {
    for (int i = 0; i < kGridCount; i += 4) {
      float lambda[4], cosp[4], v[4];
      for (int j = 0; j < 4; ++j) lambda[j] = float(grid_lambda(std::min(i + j, kGridCount - 1)));
      cos_phase4(lambda, cosp);
      f(cosp, v);
      for (int j = 0; j < 4 && i + j < kGridCount; ++j) tables_[size_t(r) * kGridCount + i + j] = v[j];
    }
  };
  for (size_t p = 0; p < points; ++p) {
    bool seeded = false;
    for (const MomentRep* r = reps_begin(p); r != reps_end(p); ++r) seeded = seeded || r->id != kNoConstraint;
    if (!seeded && reps_end(p) - reps_begin(p) == 1 && reps_begin(p)->count == 3) {
      std::copy(lagrange(*reps_begin(p)), lagrange(*reps_begin(p)) + 3, dense_[p].a);
      continue;
    }
    const uint32_t r = new_row();
    dense_[p].table = static_cast<int32_t>(r);
    fill_row(r, [&](const float* cosp, float* v) { average_reflectance(p, cosp, v); });
  }
  for (size_t c = 0; c < seed_of_.size(); ++c) {
    if (seed_of_[c] < 0) continue;
    SeedRep& sd = seeds_[seed_of_[c]];
    size_t corner[8];
    float w[8];
    voxel_corners(sd.rgb, corner, w, sd.q);
    if (shared_id(corner) != int32_t(c))
      throw Error(source + ": seeded constraint '" + names_[c] + "' does not own the voxel of its RGB");
    // Keep q off the faces so that the tent stays well defined.
    for (float& q : sd.q) q = std::clamp(q, 1e-4f, 1 - 1e-4f);
    sd.shared = false;
    sd.table = new_row();  // R_c
    for (int k = 0; k < 8; ++k) new_row();
    for (int k = 0; k < 8; ++k) {
      const MomentRep* own = reps_begin(corner[k]);
      while (own->id != int32_t(c)) ++own;
      sd.shared = sd.shared || reps_end(corner[k]) - reps_begin(corner[k]) > 1;
      fill_row(sd.table + 1 + k, [&](const float* cosp, float* v) { evaluate_lagrange4_cos(lagrange(*own), own->count, cosp, v); });
    }
    // R_c = own_c - Σ_k w_k(q) family_k, on the grid.
    fill_row(sd.table, [&](const float* cosp, float* v) { evaluate_lagrange4_cos(seed_lagrange(sd), sd.count, cosp, v); });
    for (int i = 0; i < kGridCount; ++i)
      for (int k = 0; k < 8; ++k) tables_[size_t(sd.table) * kGridCount + i] -= w[k] * row(sd.table + 1 + k)[i];
  }
}

std::string MomentCube::encode() const {
  ByteWriter w;
  w.u32(static_cast<uint32_t>(names_.size()));
  for (size_t i = 0; i < names_.size(); ++i) {
    w.u32(static_cast<uint32_t>(names_[i].size()));
    w.bytes(names_[i]);
    w.u8(static_cast<uint8_t>(status_[i]));
    if (status_[i] != ConstraintStatus::Seeded) continue;
    const SeedRep& sd = seeds_[seed_of_[i]];
    for (float v : sd.rgb) w.f32(v);
    write_coefficients(w, sd.count, sd.offset);
  }
  w.u64(reps_.size());
  for (size_t p = 0; p + 1 < first_.size(); ++p) w.u32(first_[p + 1] - first_[p]);
  for (const MomentRep& r : reps_) {
    w.i32(r.id);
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
  const uint32_t k = r.u32();
  r.require(size_t(k) * 5, "the constraint table");
  c.names_.reserve(k);
  for (uint32_t i = 0; i < k; ++i) {
    const uint32_t len = r.u32();
    if (len > 4096) r.fail("constraint name of " + std::to_string(len) + " bytes (limit 4096)");
    c.names_.push_back(r.bytes(len));
    const uint8_t s = r.u8();
    if (s > 2) r.fail("bad constraint status " + std::to_string(s));
    c.status_.push_back(static_cast<ConstraintStatus>(s));
    c.seed_of_.push_back(-1);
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
  const size_t points = Lattice{d.header.res}.size();
  const uint64_t total = r.u64();
  // Every representation takes at least 13 bytes: check before allocating.
  if (total > r.remaining() / 13) r.fail("declares " + std::to_string(total) + " representations, more than the file holds");
  r.require(points * 4, "the per-point representation counts");
  c.first_.resize(points + 1);
  c.first_[0] = 0;
  uint64_t sum = 0;
  for (size_t p = 0; p < points; ++p) {
    const uint32_t n = r.u32();
    if (n == 0) r.fail("lattice point " + std::to_string(p) + " has no representation");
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
    rep.offset = c.read_coefficients(r, "representation", "a representation's coefficients", rep.count);
  }
  if (r.remaining() != 0) r.fail(std::to_string(r.remaining()) + " unexpected bytes after the payload");
  c.finish_seeds(source);
  return c;
}

}  // namespace prism
