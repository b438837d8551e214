#include "renderer/bsdf/gltf_bsdf.h"

#include <memory>

#include "renderer/bsdf/thin_film.h"
#include "common/hot_text.h"

namespace prism::render {

namespace {
// E_{h ~ VNDF(wo)}[(1 - wo·h)^5] on a (cos θo, α) grid: the Schlick weight
// averaged over the visible normals. Built once per process by quadrature
// over the VNDF sampling domain: kU² disk points, whose √u and sin/cos
// are the same for every cell (taken once, not 1024 times: the build was
// 20-40 ms of every render), and the view frame once per cell; the values
// are those of sample_visible_normal(wo, u1, u2) (the same operations).
class SchlickAverageTable {
 public:
  static constexpr int kCos = 32, kAlpha = 32;
  SchlickAverageTable() {
    constexpr int kU = 24;
    float r[kU], c_phi[kU], s_phi[kU];
    for (int i = 0; i < kU; ++i) {
      r[i] = std::sqrt((float(i) + 0.5f) / kU);
      const float phi = 2.0f * kPi * ((float(i) + 0.5f) / kU);
      c_phi[i] = std::cos(phi), s_phi[i] = std::sin(phi);
    }
    for (int a = 0; a < kAlpha; ++a)
      for (int c = 0; c < kCos; ++c) {
        const float alpha = std::max(1e-3f, float(a) / float(kAlpha - 1));
        const float cos_o = std::max(1e-3f, float(c) / float(kCos - 1));
        const GltfBsdf probe(Spectral(1), 0, std::sqrt(alpha));
        const GgxDistribution& ggx = probe.distribution();
        const Vec3f wo{std::sqrt(1 - cos_o * cos_o), 0, cos_o};
        const GgxDistribution::VisibleFrame frame = ggx.visible_frame(wo);
        double sum = 0;
        for (int i = 0; i < kU; ++i)
          for (int j = 0; j < kU; ++j) {
            const Vec3f h = ggx.sample_visible_normal(frame, r[i] * c_phi[j], r[i] * s_phi[j]);
            sum += schlick_weight(std::max(0.0f, dot(wo, h)));
          }
        table_[a][c] = float(sum / (kU * kU));
      }
  }
  float lookup(float cos_o, float alpha) const {
    const float x = std::clamp(cos_o, 0.0f, 1.0f) * (kCos - 1), y = std::clamp(alpha, 0.0f, 1.0f) * (kAlpha - 1);
    const int x0 = std::min(int(x), kCos - 2), y0 = std::min(int(y), kAlpha - 2);
    const float tx = x - float(x0), ty = y - float(y0);
    const float a = table_[y0][x0] + tx * (table_[y0][x0 + 1] - table_[y0][x0]);
    const float b = table_[y0 + 1][x0] + tx * (table_[y0 + 1][x0 + 1] - table_[y0 + 1][x0]);
    return a + ty * (b - a);
  }

 private:
  float table_[kAlpha][kCos];
};

const SchlickAverageTable& schlick_average() {
  static const SchlickAverageTable table;
  return table;
}

// A metal's IOR from its normal-incidence reflectance (k = 0), the base
// under a thin film when no measured η, k is given (as the extension does).
float ior_from_f0(float f0) {
  const float r = std::sqrt(std::clamp(f0, 0.0f, 0.9999f));
  return (1.0f + r) / (1.0f - r);
}

// A spread-out floor under the lobe probabilities: every active lobe keeps
// at least 10%/n of the samples, so none is starved by a poor estimate.
void normalise(float* w, int n) {
  float total = 0;
  int active = 0;
  for (int i = 0; i < n; ++i) total += w[i], active += w[i] > 0;
  if (!(total > 0)) {
    for (int i = 0; i < n; ++i) w[i] = i == 0 ? 1.0f : 0.0f;
    return;
  }
  for (int i = 0; i < n; ++i) w[i] = w[i] > 0 ? 0.9f * w[i] / total + 0.1f / float(active) : 0.0f;
}

}  // namespace

float mean_schlick_weight(float cos_o, float alpha) { return schlick_average().lookup(cos_o, alpha); }

struct GltfBsdf::Extensions {
  int refs = 1;  // BSDFs holding this (one thread's copies)
  BsdfParams p;
  bool glass_on = false;
  DielectricLobe glass;
  bool sheen_on = false, coat_on = false;
  SheenLobe sheen;
  GgxDistribution coat_ggx;
  Frame coat_frame;
};

void GltfBsdf::retain(Extensions* e) { ++e->refs; }
void GltfBsdf::release(Extensions* e) {
  if (--e->refs == 0) delete e;
}

PRISM_HOT float GltfBsdf::mean_dielectric_fresnel(Vec3f wo) const {
  // The table is a smooth function; add a tiny margin for its interpolation error.
  const float w = schlick_average().lookup(wo.z, ggx_.alpha());
  if (!special_fresnel_) return std::min(1.0f, specular_ * (f0_ + (1.0f - f0_) * w) * 1.002f);
  // Specular colour: the largest tint (the diffuse weight is per path, not per λ).
  const float f0 = ext_->p.tinted ? std::min(1.0f, f0_ * ext_->p.specular_color_max) : f0_;
  float f = f0 + (1.0f - f0) * w;
  if (ext_->p.iridescence > 0) {
    // The film's reflectance at wo (largest lane) in place of its visible-normal average.
    float film = 0;
    for (int j = 0; j < kSpectralSamples; ++j)
      film = std::max(film, thin_film_reflectance(wo.z, ext_->p.lambda[j], ext_->p.film_ior, ext_->p.film_thickness, ext_->p.ior, 0));
    f += ext_->p.iridescence * (film - f);
  }
  return std::min(1.0f, specular_ * f * 1.002f);
}

void GltfBsdf::fresnel_special(float voh, float fw, Spectral& fd, Spectral& fm) const {
  for (int j = 0; j < kSpectralSamples; ++j) {
    const float f0 = ext_->p.tinted ? std::min(1.0f, f0_ * ext_->p.specular_color[j]) : f0_;
    fd[j] = specular_ * (f0 + (1.0f - f0) * fw);
    const float c = base_[j];
    fm[j] = ext_->p.conductor ? fresnel_conductor(voh, ext_->p.conductor_eta[j], ext_->p.conductor_k[j]) : c + (1.0f - c) * fw;
    if (ext_->p.iridescence > 0) {
      const float l = ext_->p.lambda[j];
      const float film_d = thin_film_reflectance(voh, l, ext_->p.film_ior, ext_->p.film_thickness, ext_->p.ior, 0);
      fd[j] += ext_->p.iridescence * (specular_ * film_d - fd[j]);
      if (metallic_ > 0) {
        const float film_m =
            ext_->p.conductor
                ? thin_film_reflectance(voh, l, ext_->p.film_ior, ext_->p.film_thickness, ext_->p.conductor_eta[j], ext_->p.conductor_k[j])
                : thin_film_reflectance(voh, l, ext_->p.film_ior, ext_->p.film_thickness, ior_from_f0(c), 0);
        fm[j] += ext_->p.iridescence * (film_m - fm[j]);
      }
    }
  }
}

GltfBsdf::GltfBsdf(const BsdfParams& p) : GltfBsdf(p.base, p.metallic, p.roughness, p.specular) {
  std::unique_ptr<Extensions> e(new Extensions);
  e->p = p;
  f0_ = p.ior == 1.5f ? 0.04f : f0_from_ior(std::max(1.0f, p.ior));
  const float t = std::clamp(p.transmission, 0.0f, 1.0f);
  dw_ = (1.0f - metallic_) * (1.0f - t);
  const float alpha_raw = p.roughness * p.roughness;
  if (p.anisotropy > 0) {
    // KHR_materials_anisotropy: α_t = mix(α, 1, strength²) along the direction, α_b = α.
    const float s = std::clamp(p.anisotropy, 0.0f, 1.0f);
    ggx_ = GgxDistribution(alpha_ + (1.0f - alpha_) * s * s, alpha_);
  }
  special_fresnel_ = p.tinted || p.conductor || p.iridescence > 0;
  if (t > 0 && metallic_ < 1) {
    DielectricLobe::Params g;
    g.weight = (1.0f - metallic_) * t;
    g.eta = p.eta;
    g.dispersive = p.dispersive && !p.thin_walled;
    g.thin_walled = p.thin_walled;
    g.thin_absorbs = p.thin_walled && p.thin_absorbs;
    g.thin_depth = p.thin_depth;
    g.specular = specular_;
    g.tint = p.tinted ? p.specular_color : Spectral(1);
    g.tint_max = p.tinted ? p.specular_color_max : 1.0f;
    g.transmit = base_;
    g.iridescence = p.iridescence;
    g.film_ior = p.film_ior;
    g.film_thickness = p.film_thickness;
    g.lambda = p.lambda;
    e->glass = DielectricLobe(g, ggx_, alpha_raw < 1e-3f && p.anisotropy <= 0);
    e->glass_on = true;
    dispersive_ = g.dispersive;
  }
  dt_ = std::clamp(p.diffuse_transmission, 0.0f, 1.0f);
  if (dt_ > 0) diffuse_ = base_ * (1.0f - dt_);
  transmits_ = e->glass_on || dt_ > 0;
  if (p.sheen_max > 0) {
    e->sheen_on = true;
    e->sheen = SheenLobe(p.sheen_roughness);
  }
  if (p.clearcoat > 0) {
    e->coat_on = true;
    e->coat_ggx = GgxDistribution::isotropic(std::max(p.clearcoat_roughness * p.clearcoat_roughness, 1e-3f));
    const Vec3f n = normalize(p.clearcoat_normal);
    e->coat_frame = Frame::from_normal(finite(n) && n.z > 0 ? n : Vec3f{0, 0, 1});
  }
  extensions_ = e->glass_on || dt_ > 0 || e->sheen_on || e->coat_on;
  if (extensions_ || special_fresnel_) ext_ = SharedExtensions(e.release());
  cache_ = OutgoingTerms{};
}

void GltfBsdf::outgoing_extensions(OutgoingTerms& o, Vec3f wo) const {
  float scale = 1, coat_f = 0;
  o.sheen_e = 0;
  if (ext_->sheen_on) {
    o.sheen_e = ext_->sheen.albedo(wo.z);
    scale *= 1.0f - ext_->p.sheen_max * o.sheen_e;
  }
  if (ext_->coat_on) {
    const Vec3f wc = ext_->coat_frame.to_local(wo);
    if (wc.z > 0) {
      coat_f = ext_->p.clearcoat * (0.04f + 0.96f * schlick_average().lookup(wc.z, ext_->coat_ggx.alpha()));
      o.coat_lambda = ext_->coat_ggx.lambda(wc);
    }
    scale *= 1.0f - coat_f;
  }
  o.scale = scale;
  o.coat_scale = 1.0f - coat_f;
  const float c = base_.average(), fw = schlick_weight(wo.z);
  float w[5];
  w[0] = scale * (dw_ * o.fd_mean + metallic_ * (c + (1.0f - c) * fw) + dw_ * (1.0f - o.fd_mean) * diffuse_.average());
  w[1] = ext_->glass_on ? scale * ext_->glass.albedo_estimate() : 0.0f;
  w[2] = dt_ > 0 ? scale * dw_ * (1.0f - o.fd_mean) * dt_ * ext_->p.diffuse_transmission_color.average() : 0.0f;
  w[3] = ext_->sheen_on ? (1.0f - coat_f) * ext_->p.sheen.average() * o.sheen_e : 0.0f;
  w[4] = coat_f;
  normalise(w, 5);
  o.p_base = w[0], o.p_glass = w[1], o.p_dt = w[2], o.p_sheen = w[3], o.p_coat = w[4];
  o.c_glass = w[0] + w[1];
  o.c_dt = o.c_glass + w[2];
  o.c_sheen = o.c_dt + w[3];
}

Spectral GltfBsdf::coat_eval(Vec3f wo, Vec3f wi, float* pdf) const {
  const Vec3f co = ext_->coat_frame.to_local(wo), ci = ext_->coat_frame.to_local(wi);
  if (pdf) *pdf = 0;
  if (co.z <= 0 || ci.z <= 0) return Spectral(0);
  const Vec3f h = normalize(co + ci);
  const float d = ext_->coat_ggx.D(h);
  const float lo = cache_.coat_lambda;
  if (pdf) *pdf = d / (1.0f + lo) / (4.0f * co.z);
  const float f = 0.04f + 0.96f * schlick_weight(std::max(0.0f, dot(co, h)));
  return Spectral(ext_->p.clearcoat * f * d / (1.0f + lo + ext_->coat_ggx.lambda(ci)) / (4.0f * co.z * ci.z));
}

Spectral GltfBsdf::eval_pdf_extensions(const OutgoingTerms& o, Vec3f wo, Vec3f wi, float* pdf) const {
  Spectral f(0);
  float p = 0;
  // The layer scale for light leaving below the surface: wo's only.
  const float scale_t = o.scale;
  if (wi.z > 0) {
    // The spec's sheen scaling takes the smaller of the two directions' values.
    float scale = o.scale;
    if (ext_->sheen_on) {
      const float si = 1.0f - ext_->p.sheen_max * ext_->sheen.albedo(wi.z);
      const float so = 1.0f - ext_->p.sheen_max * o.sheen_e;
      if (si < so && so > 0) scale *= si / so;
    }
    float pb = 0;
    f += eval_pdf_base(o, wo, wi, &pb) * scale;
    p += o.p_base * pb;
    if (ext_->sheen_on) {
      f += ext_->p.sheen * (ext_->sheen.eval(wo, wi) * o.coat_scale);  // the sheen lies under the coat
      p += o.p_sheen * SheenLobe::pdf(wi);
    }
    if (ext_->coat_on) {
      float pc = 0;
      f += coat_eval(wo, wi, &pc);
      p += o.p_coat * pc;
    }
  } else if (dt_ > 0 && wi.z < 0) {
    const float k = scale_t * dw_ * (1.0f - o.fd_mean) * dt_ * kInvPi;
    f += ext_->p.diffuse_transmission_color * k;
    p += o.p_dt * -wi.z * kInvPi;
  }
  if (ext_->glass_on) {
    f += ext_->glass.eval(wo, wi, o.lambda) * scale_t;
    p += o.p_glass * ext_->glass.pdf(wo, wi, o.lambda);
  }
  if (pdf) *pdf = p;
  return f;
}

// eval() and pdf() out of line: the path loop calls them only for a proxy or
// a second uplift channel, and inlined there they were hot-path bloat.
Spectral GltfBsdf::eval(Vec3f wo, Vec3f wi) const {
  if (wo.z <= 0) return Spectral(0);
  if (extensions_) return eval_pdf_extensions(outgoing(wo), wo, wi, nullptr);
  if (wi.z <= 0) return Spectral(0);
  Vec3f h = wo + wi;
  const float hl = length(h);
  if (!(hl > 0)) return Spectral(0);
  h = h / hl;
  return eval_terms(outgoing(wo), wo, wi, h, D(h));
}

float GltfBsdf::pdf(Vec3f wo, Vec3f wi) const {
  if (wo.z <= 0) return 0;
  const OutgoingTerms& o = outgoing(wo);
  if (extensions_) {
    float p = 0;
    eval_pdf_extensions(o, wo, wi, &p);
    return p;
  }
  if (wi.z <= 0) return 0;
  const float ps = o.ps;
  float p = (1.0f - ps) * wi.z * kInvPi;
  if (ps > 0) {
    Vec3f h = wo + wi;
    const float hl = length(h);
    if (hl > 0) {
      h = h / hl;
      // VNDF: D_wo(h) = G1(wo) max(0, wo·h) D(h) / wo.z; Jacobian 1/(4 wo·h).
      p += ps * o.g1 * D(h) / (4.0f * wo.z);
    }
  }
  return p;
}

std::optional<BsdfSample> GltfBsdf::sample_extensions(Vec3f wo, float u0, float u1, float u2) const {
  const OutgoingTerms& o = outgoing(wo);
  BsdfSample s;
  if (u0 < o.p_base) {
    u0 /= o.p_base;
    if (u0 < o.ps) s.wi = reflect(wo, sample_visible_normal(wo, u1, u2));
    else s.wi = sample_cosine_hemisphere(u1, u2);
    if (s.wi.z <= 0) return std::nullopt;
  } else if (u0 < o.c_glass) {
    u0 = std::min(1.0f, (u0 - o.p_base) / o.p_glass);
    if (!ext_->glass.sample(wo, u0, u1, u2, o.lambda, s)) return std::nullopt;
    if (s.delta) {
      s.f = s.f * o.scale;
      s.pdf *= o.p_glass;
      return s;
    }
  } else if (u0 < o.c_dt) {
    s.wi = sample_cosine_hemisphere(u1, u2);
    s.wi.z = -s.wi.z;
  } else if (u0 < o.c_sheen) {
    s.wi = sample_cosine_hemisphere(u1, u2);
  } else {
    const Vec3f co = ext_->coat_frame.to_local(wo);
    if (co.z <= 0) return std::nullopt;
    const Vec3f ci = reflect(co, ext_->coat_ggx.sample_visible_normal(co, u1, u2));
    if (ci.z <= 0) return std::nullopt;
    s.wi = ext_->coat_frame.to_world(ci);
  }
  if (s.wi.z == 0) return std::nullopt;
  s.f = eval_pdf_extensions(o, wo, s.wi, &s.pdf);
  s.delta = false;
  if (!(s.pdf > 0)) return std::nullopt;
  return s;
}

PRISM_HOT std::optional<BsdfSample> GltfBsdf::sample(Vec3f wo, float u0, float u1, float u2) const {
  if (wo.z <= 0) return std::nullopt;
  if (extensions_) return sample_extensions(wo, u0, u1, u2);
  const OutgoingTerms& o = outgoing(wo);
  BsdfSample s;
  // Both lobes map (u1, u2) to the same disk point √u1 (cos 2πu2, sin 2πu2)
  // (sample_cosine_hemisphere, GgxDistribution::sample_visible_normal):
  // computed once, the same floats.
  const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
  const float p1 = r * std::cos(phi), p2 = r * std::sin(phi);
  if (u0 < o.ps) {
    const Vec3f h = ggx_.sample_visible_normal(ggx_.visible_frame(wo), p1, p2);
    s.wi = h * (2.0f * dot(wo, h)) - wo;
  } else {
    s.wi = {p1, p2, std::sqrt(std::max(0.0f, 1.0f - u1))};
  }
  if (s.wi.z <= 0) return std::nullopt;
  s.f = eval_pdf_base(o, wo, s.wi, &s.pdf);  // = eval_pdf(): wo.z, wi.z > 0, no extensions
  if (!(s.pdf > 0)) return std::nullopt;
  return s;
}

Spectral GltfBsdf::value_of(Vec3f wo, const BsdfSample& s) const {
  if (!s.delta) return eval(wo, s.wi);
  if (!ext_ || !ext_->glass_on || wo.z <= 0) return Spectral(0);
  const OutgoingTerms& o = outgoing(wo);
  return ext_->glass.delta_weight(wo, s.wi) * (o.scale / std::max(1e-8f, std::abs(s.wi.z)));
}

}  // namespace prism::render
