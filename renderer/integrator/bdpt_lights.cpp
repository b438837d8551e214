#include "renderer/integrator/bdpt_lights.h"

#include <algorithm>
#include <cmath>

#include "renderer/bsdf/microfacet.h"
#include "renderer/lights/environment_map.h"
#include "renderer/scene/spectral_inputs.h"

namespace prism::render {

namespace {

Vec3f uniform_sphere(float u1, float u2) {
  const float z = 1.0f - 2.0f * u1, r = std::sqrt(std::max(0.0f, 1.0f - z * z)), phi = 2.0f * kPi * u2;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// A uniform point of the unit disk (polar; the density is all that matters).
void uniform_disk(float u1, float u2, float& x, float& y) {
  const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
  x = r * std::cos(phi), y = r * std::sin(phi);
}

// The colour record of a lamp's point (Point::rgb, bdpt_lanes.h).
void colour_of(const PunctualLight& L, BdptLights::Point& out) {
  for (int c = 0; c < 3; ++c) out.rgb[c] = L.color[c];
  out.scale = L.intensity;
  out.spectrum = L.emission_spectrum;
}

// Whether a point's colour emits at all (emitted_spectrum's zero test):
// the same for every uplift channel and illuminant.
bool emits(const BdptLights::Point& pt) {
  const float m = std::max({pt.rgb[0], pt.rgb[1], pt.rgb[2]});
  return m > 0 && pt.scale > 0;
}

float spot_falloff(const PunctualLight& L, const Vec3f& w) {
  if (L.type != LightType::Spot) return 1.0f;
  // KHR_lights_punctual's smooth falloff, as LightSet::sample_punctual.
  const float cd = dot(normalize(L.direction), w);
  const float scale = 1.0f / std::max(1e-3f, L.cos_inner - L.cos_outer);
  const float a = std::clamp((cd - L.cos_outer) * scale, 0.0f, 1.0f);
  return a * a;
}

}  // namespace

BdptLights::BdptLights(const Scene& scene, const LightSet& lights, const SpectralContext& ctx,
                       const EnvironmentMap* env_map)
    : scene_(scene), lights_(lights), ctx_(ctx), env_map_(env_map) {
  std::vector<double> power;
  punctual_slot_.assign(scene.lights.size(), -1);
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    const PunctualLight& L = scene.lights[i];
    if (L.type == LightType::Directional) {
      directional_.push_back(int(i));
      continue;
    }
    const float m = std::max({L.color[0], L.color[1], L.color[2]});
    punctual_slot_[i] = int(punctual_.size());
    punctual_.push_back(int(i));
    power.push_back(4.0 * kPi * std::max(0.0f, L.intensity) * std::max(0.0f, m));
  }
  tri_base_.resize(scene.instances.size());
  for (size_t ii = 0; ii < scene.instances.size(); ++ii) {
    const Mesh& mesh = scene.meshes[size_t(scene.instances[ii].mesh)];
    tri_base_[ii].assign(mesh.primitives.size(), -1);
    for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const MeshPrimitive& prim = mesh.primitives[pi];
      const Material& mat = scene.material(prim.material);
      if (!mat.is_emissive()) continue;
      tri_base_[ii][pi] = int(tris_.size());
      for (uint32_t t = 0; t < prim.triangle_count(); ++t) {
        // LightSet's power estimate: area × mean luminance of 4 points × π (× 2).
        double lum = 0;
        float area = 0;
        const float corners[4][2] = {{0, 0}, {1, 0}, {0, 1}, {1.0f / 3, 1.0f / 3}};
        for (const auto& c : corners) {
          const SurfacePoint sp = surface_point(scene, int(ii), int(pi), t, c[0], c[1], false);
          float e[3];
          emissive_rgb(scene, sp, e);
          lum += 0.25 * double(rgb_luminance(e));
          area = sp.area;
        }
        const double w = std::isfinite(area) ? double(area) * std::max(0.0, lum) * kPi * (mat.double_sided ? 2 : 1) : 0.0;
        tris_.push_back({int(ii), int(pi), t, mat.double_sided});
        power.push_back(w);
      }
    }
  }
  double total = 0;
  for (double p : power) cdf_.push_back(total += (p > 0 && std::isfinite(p) ? p : 0.0));
  pmf_.resize(power.size());
  for (size_t i = 0; i < power.size(); ++i) pmf_[i] = total > 0 ? float((cdf_[i] - (i ? cdf_[i - 1] : 0.0)) / total) : 0;
  infinite_ = int(lights.has_environment()) + int(directional_.size());
  const int shares = infinite_ + int(total > 0);
  if (shares) {
    const float share = 1.0f / float(shares);
    p_env_ = lights.has_environment() ? share : 0;
    p_directional_ = directional_.empty() ? 0 : share;
    p_bvh_ = total > 0 ? share : 0;
  }
  const Bounds3f& b = scene.bounds;
  if (!b.empty()) {
    center_ = b.center();
    radius_ = std::max(1e-3f, 0.5f * length(b.diagonal()));
  }
  build_aim(scene);
}

void BdptLights::build_aim(const Scene& scene) {
  // The targets: smooth transmissive surfaces (header), as points on a
  // barycentric lattice of each triangle (spacing at most a cell) binned
  // into a grid of at most kAimCells cells along the longest side of their
  // bounds; each occupied cell is a sphere of the mixture. Only worth it
  // when some light subpaths can start elsewhere than at them.
  if (!(p_bvh_ > 0)) return;
  struct Tri3 {
    Vec3f a, b, c;
  };
  std::vector<Tri3> tris;
  Bounds3f bounds;
  for (size_t ii = 0; ii < scene.instances.size(); ++ii) {
    const Mesh& mesh = scene.meshes[size_t(scene.instances[ii].mesh)];
    for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const MeshPrimitive& prim = mesh.primitives[pi];
      const Material& mat = scene.material(prim.material);
      if (!(mat.transmission > 0) || mat.roughness > 0.3f || mat.is_emissive()) continue;
      for (uint32_t t = 0; t < prim.triangle_count(); ++t) {
        Tri3 tr{surface_point(scene, int(ii), int(pi), t, 0, 0, false).p,
                surface_point(scene, int(ii), int(pi), t, 1, 0, false).p,
                surface_point(scene, int(ii), int(pi), t, 0, 1, false).p};
        if (!finite(tr.a) || !finite(tr.b) || !finite(tr.c)) continue;
        bounds.extend(tr.a), bounds.extend(tr.b), bounds.extend(tr.c);
        tris.push_back(tr);
      }
    }
  }
  if (bounds.empty()) return;
  const Vec3f ext = bounds.diagonal();
  const float longest = std::max({ext.x, ext.y, ext.z});
  if (!(longest > 0) || !std::isfinite(longest)) return;
  const float cell = longest / float(kAimCells);
  const int nx = std::clamp(int(std::ceil(ext.x / cell)), 1, kAimCells), ny = std::clamp(int(std::ceil(ext.y / cell)), 1, kAimCells),
            nz = std::clamp(int(std::ceil(ext.z / cell)), 1, kAimCells);
  std::vector<char> occupied(size_t(nx * ny * nz), 0);
  auto mark = [&](const Vec3f& q) {
    const Vec3f r = (q - bounds.lo) * (1.0f / cell);
    const int x = std::clamp(int(r.x), 0, nx - 1), y = std::clamp(int(r.y), 0, ny - 1), z = std::clamp(int(r.z), 0, nz - 1);
    occupied[size_t((z * ny + y) * nx + x)] = 1;
  };
  for (const Tri3& tr : tris) {
    const float edge = std::max({length(tr.b - tr.a), length(tr.c - tr.a), length(tr.c - tr.b)});
    const int n = std::clamp(int(std::ceil(edge / (0.5f * cell))), 1, 64);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const float u = float(i) / float(n), v = float(j) / float(n);
        mark(tr.a * (1 - u - v) + tr.b * u + tr.c * v);
      }
  }
  const float radius = 0.5f * std::sqrt(3.0f) * cell;
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x)
        if (occupied[size_t((z * ny + y) * nx + x)])
          aim_cells_.push_back({bounds.lo + Vec3f{float(x) + 0.5f, float(y) + 0.5f, float(z) + 0.5f} * cell, radius});
  if (!aim_cells_.empty()) choose_aim_shares();
}

// The own direction density of a light at p (normal n for a triangle) along
// unit w, without the aimed part: what pdf_direction mixes.
namespace {
float own_triangle(const Vec3f& n, bool double_sided, const Vec3f& w) {
  const float c = dot(n, w);
  return c <= 0 && !double_sided ? 0.0f : std::abs(c) * kInvPi * (double_sided ? 0.5f : 1.0f);
}
float own_punctual(const PunctualLight& L, const Vec3f& w) {
  if (L.type != LightType::Spot) return 1.0f / (4.0f * kPi);
  const float co = std::clamp(L.cos_outer, -1.0f, 1.0f);
  return dot(normalize(L.direction), w) < co ? 0.0f : 1.0f / (2.0f * kPi * std::max(1e-7f, 1.0f - co));
}
}  // namespace

void BdptLights::choose_aim_shares() {
  // f = E_aim[own / aim] (the own emission's share inside the cones) and
  // g = P_aim(own > 0), over a fixed stratified set of aimed directions:
  // each cell K × K, so the shares depend on the scene alone (K = 1 when
  // 3 × 3 would cost more than ~2e8 cone tests: many emissive triangles).
  const double cells = double(aim_cells_.size());
  const int K = double(pmf_.size()) * cells * cells * 9.0 > 2e8 ? 1 : 3;
  aim_share_.assign(pmf_.size(), 0.0f);
  for (size_t j = 0; j < pmf_.size(); ++j) {
    if (!(pmf_[j] > 0)) continue;
    Vec3f p, n;
    bool ds = false;
    const PunctualLight* L = nullptr;
    if (j < punctual_.size()) {
      L = &scene_.lights[size_t(punctual_[j])];
      p = L->position;
    } else {
      const Tri& t = tris_[j - punctual_.size()];
      const SurfacePoint sp = surface_point(scene_, t.instance, t.primitive, t.tri, 1.0f / 3, 1.0f / 3, false);
      p = sp.p, n = sp.ng, ds = t.double_sided;
    }
    double f = 0, g = 0;
    int count = 0;
    for (size_t ci = 0; ci < aim_cells_.size(); ++ci)
      for (int a = 0; a < K; ++a)
        for (int b = 0; b < K; ++b) {
          ++count;
          const float u0 = (float(ci) + 0.5f) / float(aim_cells_.size());
          Vec3f w;
          if (!aim_sample(p, u0, (float(a) + 0.5f) / K, (float(b) + 0.5f) / K, w)) continue;
          const float own = L ? own_punctual(*L, w) : own_triangle(n, ds, w), aim = aim_pdf(p, w);
          if (!(aim > 0) || !(own > 0)) continue;
          f += double(own) / double(aim);
          g += 1;
        }
    if (count == 0) continue;
    f /= count, g /= count;
    float share = kAimMax * float(g) * std::max(0.0f, 1.0f - float(f) / kAimFull);
    if (!(share >= kAimMin)) share = 0;
    aim_share_[j] = share;
    aims_ = aims_ || share > 0;
  }
}

float BdptLights::aim_share(const Ref& r) const {
  if (aim_share_.empty()) return 0;
  if (r.kind == kPunctual) {
    const int s = r.index >= 0 && size_t(r.index) < punctual_slot_.size() ? punctual_slot_[size_t(r.index)] : -1;
    return s < 0 ? 0.0f : aim_share_[size_t(s)];
  }
  if (r.kind == kTriangle) return aim_share_[punctual_.size() + size_t(r.index)];
  return 0;
}

float BdptLights::aim_share_triangle(int instance, int primitive, uint32_t tri) const {
  if (aim_share_.empty() || instance < 0 || size_t(instance) >= tri_base_.size()) return 0;
  const int base = tri_base_[size_t(instance)][size_t(primitive)];
  if (base < 0) return 0;
  return aim_share_[punctual_.size() + size_t(base) + tri];
}

namespace {

// The uniform density over the cone a sphere (c, r) subtends from p, at
// unit w (the whole sphere of directions from inside).
float cone_pdf(const Vec3f& c, float r, const Vec3f& p, const Vec3f& w) {
  const Vec3f d = c - p;
  const float d2 = dot(d, d), r2 = r * r;
  if (d2 <= r2) return 1.0f / (4.0f * kPi);
  const float cos_max = std::sqrt(std::max(0.0f, 1.0f - r2 / d2));
  if (dot(w, d) < cos_max * std::sqrt(d2)) return 0;
  return 1.0f / (2.0f * kPi * std::max(1e-7f, 1.0f - cos_max));
}

}  // namespace

float BdptLights::aim_pdf(const Vec3f& p, const Vec3f& w) const {
  float sum = 0;
  for (const AimCell& c : aim_cells_) sum += cone_pdf(c.c, c.r, p, w);
  return sum / float(aim_cells_.size());
}

bool BdptLights::aim_sample(const Vec3f& p, float u0, float u1, float u2, Vec3f& w) const {
  const AimCell& cell = aim_cells_[std::min(aim_cells_.size() - 1, size_t(u0 * float(aim_cells_.size())))];
  const Vec3f d = cell.c - p;
  const float d2 = dot(d, d), r2 = cell.r * cell.r;
  if (d2 <= r2) {
    w = uniform_sphere(u1, u2);
    return true;
  }
  const float cos_max = std::sqrt(std::max(0.0f, 1.0f - r2 / d2));
  const float z = 1.0f - u1 * (1.0f - cos_max), s = std::sqrt(std::max(0.0f, 1.0f - z * z)), phi = 2.0f * kPi * u2;
  w = normalize(Frame::from_normal(d / std::sqrt(d2)).to_world({s * std::cos(phi), s * std::sin(phi), z}));
  return finite(w);
}

float BdptLights::pdf_triangle_direction(const Vec3f& p, const Vec3f& n, bool double_sided, const Vec3f& w,
                                          float share) const {
  return mix(own_triangle(n, double_sided, w), p, w, share);
}

bool BdptLights::choose(float u, Ref& ref, float& pmf) const {
  if (u < p_env_) {
    ref = {kEnvironment, 0};
    pmf = p_env_;
    return true;
  }
  u -= p_env_;
  const float p_dir_all = p_directional_ * float(directional_.size());
  if (u < p_dir_all) {
    ref = {kDirectional, directional_[std::min(directional_.size() - 1, size_t(u / p_directional_))]};
    pmf = p_directional_;
    return true;
  }
  if (!(p_bvh_ > 0)) return false;
  const double target = double(std::min((u - p_dir_all) / p_bvh_, 0x1.fffffep-1f)) * cdf_.back();
  size_t j = size_t(std::upper_bound(cdf_.begin(), cdf_.end(), target) - cdf_.begin());
  j = std::min(j, cdf_.size() - 1);
  pmf = p_bvh_ * pmf_[j];
  if (j < punctual_.size())
    ref = {kPunctual, punctual_[j]};
  else
    ref = {kTriangle, int(j - punctual_.size())};
  return pmf > 0;
}

float BdptLights::pmf_triangle(int instance, int primitive, uint32_t tri) const {
  if (instance < 0 || size_t(instance) >= tri_base_.size()) return 0;
  const int base = tri_base_[size_t(instance)][size_t(primitive)];
  if (base < 0) return 0;
  return p_bvh_ * pmf_[punctual_.size() + size_t(base) + tri];
}

float BdptLights::environment_pdf(const Vec3f& d) const {
  return env_map_ ? env_map_->pdf(d) : 1.0f / (4.0f * kPi);
}

Vec3f BdptLights::sample_environment(float u1, float u2, float& pdf) const {
  if (env_map_) return env_map_->sample(u1, u2, pdf);
  pdf = 1.0f / (4.0f * kPi);
  return uniform_sphere(u1, u2);
}

bool BdptLights::sample_point(const Ref& r, float u1, float u2, const Wavelengths& wl, const Spectral& E,
                              Point& out) const {
  out = Point{};
  switch (r.kind) {
    case kTriangle: {
      const Tri& t = tris_[size_t(r.index)];
      const float su = std::sqrt(u1);
      const SurfacePoint sp = surface_point(scene_, t.instance, t.primitive, t.tri, 1.0f - su, u2 * su, false);
      if (!(sp.area > 0)) return false;
      out.p = sp.p;
      out.n = sp.ng;
      out.pdf_pos = 1.0f / sp.area;
      out.double_sided = t.double_sided;
      out.instance = t.instance, out.primitive = t.primitive;
      emissive_rgb(scene_, sp, out.rgb);
      out.scale = 1;
      out.spectrum = sp.material->emission_spectrum;
      out.Le = emitted_spectrum(ctx_, out.rgb, 1.0f, wl,
                                emitter_emission(scene_.spectral.get(), sp.material->emission_spectrum, wl, E));  // both faces
      return emits(out);
    }
    case kPunctual: {
      const PunctualLight& L = scene_.lights[size_t(r.index)];
      out.p = L.position;
      out.pdf_pos = 1;
      out.delta_position = true;
      colour_of(L, out);
      out.Le = emitted_spectrum(ctx_, L.color, L.intensity, wl, emitter_emission(scene_.spectral.get(), L.emission_spectrum, wl, E));
      return emits(out);
    }
    case kDirectional: {
      const PunctualLight& L = scene_.lights[size_t(r.index)];
      out.infinite = out.delta_direction = true;
      out.d = normalize(L.direction);
      out.pdf_pos = 1.0f / (kPi * radius_ * radius_);
      colour_of(L, out);
      out.Le = emitted_spectrum(ctx_, L.color, L.intensity, wl, emitter_emission(scene_.spectral.get(), L.emission_spectrum, wl, E));
      return emits(out);
    }
    case kEnvironment: {
      out.infinite = true;
      out.pdf_pos = 1.0f / (kPi * radius_ * radius_);
      return true;  // the direction is the caller's
    }
    default:
      return false;
  }
}

float BdptLights::emission_factor(const Ref& r, const Point& pt, const Vec3f& w, float dist) const {
  if (r.kind == kTriangle) return dot(pt.n, w) <= 0 && !pt.double_sided ? 0.0f : 1.0f;
  if (r.kind == kPunctual) {
    const PunctualLight& L = scene_.lights[size_t(r.index)];
    return spot_falloff(L, w) * light_range_window(dist, L.range);
  }
  return 1;
}

Spectral BdptLights::triangle_Le(const Point& pt, const Vec3f& w, const Wavelengths&, const Spectral&) const {
  if (!(emission_factor({kTriangle, 0}, pt, w, 0) > 0)) return Spectral(0);
  return pt.Le;
}

Spectral BdptLights::punctual_Le(const Ref& r, const Vec3f& w, float dist, const Wavelengths& wl,
                                 const Spectral& E) const {
  const PunctualLight& L = scene_.lights[size_t(r.index)];
  const float f = emission_factor(r, Point{}, w, dist);
  if (!(f > 0)) return Spectral(0);
  return emitted_spectrum(ctx_, L.color, L.intensity, wl, emitter_emission(scene_.spectral.get(), L.emission_spectrum, wl, E)) * f;
}

float BdptLights::pdf_direction(const Ref& r, const Point& pt, const Vec3f& w) const {
  switch (r.kind) {
    case kTriangle:
      return pdf_triangle_direction(pt.p, pt.n, pt.double_sided, w, aim_share(r));
    case kPunctual:
      return mix(own_punctual(scene_.lights[size_t(r.index)], w), pt.p, w, aim_share(r));
    case kDirectional:
      return 1;
    case kEnvironment:
      return environment_pdf(-w);
    default:
      return 0;
  }
}

bool BdptLights::sample_Le(const Ref& r, float u1, float u2, float u3, float u4, float u5, float u6,
                           const Wavelengths& wl, const Spectral& E, Point& pt, Vec3f& dir, float& pdf_dir) const {
  if (!sample_point(r, u1, u2, wl, E, pt)) return false;
  const float share = aim_share(r);
  const bool aimed = share > 0 && u6 < share;
  switch (r.kind) {
    case kTriangle: {
      if (aimed) {
        if (!aim_sample(pt.p, u6 / share, u3, u4, dir)) return false;
        if (dot(pt.n, dir) <= 0 && !pt.double_sided) return false;  // not emitted that way
      } else {
        Vec3f local = sample_cosine_hemisphere(u3, u4);
        Vec3f n = pt.n;
        if (pt.double_sided && u5 < 0.5f) n = -n;
        dir = Frame::from_normal(n).to_world(local);
      }
      pdf_dir = pdf_direction(r, pt, dir);
      return pdf_dir > 0;
    }
    case kPunctual: {
      const PunctualLight& L = scene_.lights[size_t(r.index)];
      if (aimed) {
        if (!aim_sample(pt.p, u6 / share, u3, u4, dir)) return false;
      } else if (L.type == LightType::Spot) {
        const float co = std::clamp(L.cos_outer, -1.0f, 1.0f);
        const float z = 1.0f - u3 * (1.0f - co), s = std::sqrt(std::max(0.0f, 1.0f - z * z)), phi = 2.0f * kPi * u4;
        dir = Frame::from_normal(normalize(L.direction)).to_world({s * std::cos(phi), s * std::sin(phi), z});
      } else {
        dir = uniform_sphere(u3, u4);
      }
      pdf_dir = pdf_direction(r, pt, dir);
      const float falloff = spot_falloff(L, dir);
      pt.Le *= falloff;
      return pdf_dir > 0 && falloff > 0;
    }
    case kDirectional:
    case kEnvironment: {
      if (r.kind == kEnvironment) {
        float pdf = 0;
        const Vec3f to_light = sample_environment(u3, u4, pdf);
        if (!(pdf > 0)) return false;
        pt.d = -to_light;
        pt.Le = environment(to_light, wl, E);  // black: a sample all the same (sample_point)
        pdf_dir = pdf;
      } else {
        pdf_dir = 1;
      }
      // The disk of the bounding sphere facing the light, a radius behind it.
      float x, y;
      uniform_disk(u1, u2, x, y);
      const Frame f = Frame::from_normal(pt.d);
      pt.p = center_ + (f.s * x + f.t * y) * radius_ - pt.d * radius_;
      dir = pt.d;
      return true;
    }
    default:
      return false;
  }
}

}  // namespace prism::render
