#pragma once
// The glTF BSDF as the specification composes it (glTF 2.0 Appendix B and
// the KHR_materials_* texts), per wavelength. The nodes, outermost first:
//
//   coated   = fresnel_coat(clearcoat):  base_scale · sheened + c · F_c · clearcoat_brdf
//   sheened  = sheen albedo scaling:     sheen · sheen_brdf + (1 − max(sheen_rgb) E(·)) · material
//   material = mix(dielectric, metal, m)
//   metal    = F_m · specular_brdf                         F_m: Schlick to the base colour,
//                                                          exact η,k (prism:conductor), thin film
//   dielectric = mix(opaque, transmissive, t)              (= fresnel_mix over mix(diffuse, btdf, t))
//   opaque   = F_d · specular_brdf + (1 − F̄_d(wo)) · mix(diffuse_brdf, diffuse_btdf, dt)
//   transmissive = DielectricLobe (reflection + refraction with one exact Fresnel, bsdf/dielectric.h)
//
// with F_d = s · Schlick(min(F0(ior) · specular_colour, 1), 1), optionally
// mixed with the thin film's exact Airy reflectance (iridescence), and the
// GGX specular_brdf = D G2 / (4 |n·wo| |n·wi|) (α = roughness², anisotropic
// with KHR_materials_anisotropy along the frame's s axis). Lobes, one file
// each under renderer/bsdf/: Lambert (here: trivial), microfacet.h (GGX,
// VNDF), dielectric.*, sheen.*, thin_film.*, fresnel.h.
//
// Two deliberate changes from the spec's formulas: (1) the diffuse (and
// diffuse transmission) lobe is weighted by 1 − F̄_d(wo), the Fresnel averaged
// over the visible normals seen from wo (a table), instead of the spec's
// per-direction 1 − F_d(v·h), which reflects up to ~15% more energy than
// arrives at grazing angles; the clearcoat's base scale likewise uses
// 1 − c · F̄_c(wo). (2) The transmissive lobe uses the exact dielectric
// Fresnel of the relative IOR at the interface (so glass conserves energy
// exactly and shows total internal reflection), the opaque one the spec's
// Schlick with F0 from the IOR (the default image is unchanged).
//
// Sampling: one lobe is chosen by its estimated albedo at wo (the same
// choice for all 4 wavelengths: averages over them), then the lobe samples
// its direction; pdf() is the mixture's. The opaque pair (diffuse vs
// specular) keeps its own split, so a material without extensions samples
// exactly as before. Directions are in the shading frame (z = normal, on
// the side of wo); wi.z < 0 is transmission.
#include <cmath>
#include <utility>
#include <optional>

#include "renderer/bsdf/dielectric.h"
#include "renderer/bsdf/fresnel.h"
#include "renderer/bsdf/microfacet.h"
#include "renderer/bsdf/sample.h"
#include "renderer/bsdf/sheen.h"
#include "renderer/base/math.h"
#include "renderer/base/spectral.h"

namespace prism::render {

namespace detail {
using prism::render::schlick_weight;
}  // namespace detail

// E_{h ~ VNDF(wo)}[(1 − wo·h)^5] for GGX of roughness α (a table).
float mean_schlick_weight(float cos_o, float alpha);

// The inputs of one BSDF at the 4 wavelengths (colours already uplifted).
// Defaults are the spec's: an extension left at them is absent.
struct BsdfParams {
  Spectral base{1};
  float metallic = 0, roughness = 1;
  float specular = 1;  // KHR_materials_specular factor
  // KHR_materials_ior (the opaque lobe's Schlick F0 = ((ior − 1)/(ior + 1))²).
  float ior = 1.5f;
  // KHR_materials_specular colour (uplifted), its largest RGB component.
  bool tinted = false;
  Spectral specular_color{1};
  float specular_color_max = 1;
  // KHR_materials_anisotropy: strength (the frame's s axis is its direction).
  float anisotropy = 0;
  // prism:conductor: the metal Fresnel from η + i k per lane.
  bool conductor = false;
  Spectral conductor_eta{1}, conductor_k{0};
  // KHR_materials_iridescence (thickness in nm, already from its texture).
  float iridescence = 0, film_ior = 1.3f, film_thickness = 0;
  Spectral lambda{550};  // the 4 wavelengths (nm)
  // KHR_materials_transmission (+ _volume, _dispersion): eta is the relative
  // IOR across the surface at this hit (η below / η above, per lane).
  float transmission = 0;
  bool thin_walled = true;
  Spectral eta{1.5f};
  // Thin walled on an open volume mesh: the optical depth σ_a(λ) d of the
  // wall at normal incidence (the transmitted lobe carries exp(−depth / cos θ_t)).
  bool thin_absorbs = false;
  Spectral thin_depth{0};
  bool dispersive = false;
  // KHR_materials_diffuse_transmission.
  float diffuse_transmission = 0;
  Spectral diffuse_transmission_color{1};
  // KHR_materials_sheen.
  Spectral sheen{0};
  float sheen_max = 0, sheen_roughness = 0;
  // KHR_materials_clearcoat (normal in the shading frame).
  float clearcoat = 0, clearcoat_roughness = 0;
  Vec3f clearcoat_normal{0, 0, 1};
};

class GltfBsdf {
 public:
  explicit GltfBsdf(const BsdfParams& p);
  // The core metallic-roughness material (no extensions).
  GltfBsdf(const Spectral& base_color, float metallic, float roughness, float specular = 1.0f);

  Spectral eval(Vec3f wo, Vec3f wi) const;
  float pdf(Vec3f wo, Vec3f wi) const;
  // eval() and pdf() together (they share the half vector and D): the same
  // values as the two calls.
  Spectral eval_pdf(Vec3f wo, Vec3f wi, float& pdf) const;
  // u: three uniform numbers (lobe choice, two for the direction).
  std::optional<BsdfSample> sample(Vec3f wo, float u0, float u1, float u2) const;
  // This BSDF's value for a sample another BSDF of the same material took
  // (other uplift channels): eval() for a non-delta sample, the delta
  // event's weight / |cos| for a delta one.
  Spectral value_of(Vec3f wo, const BsdfSample& s) const;

  // Some lobe scatters below the surface.
  bool has_transmission() const { return transmits_; }
  // The refraction direction depends on λ: next-event estimation leaves
  // those directions to BSDF sampling (see renderer/integrator/path_integrator.cpp).
  bool dispersive_transmission() const { return dispersive_; }

  // The GGX pieces of the base specular lobe, public for tests.
  float D(Vec3f h) const { return ggx_.D(h); }
  float lambda(Vec3f w) const { return ggx_.lambda(w); }
  float G1(Vec3f w) const { return ggx_.G1(w); }
  Vec3f sample_visible_normal(Vec3f wo, float u1, float u2) const { return ggx_.sample_visible_normal(wo, u1, u2); }
  const GgxDistribution& distribution() const { return ggx_; }

 private:
  // The wo-dependent terms, computed once per direction: a path vertex
  // evaluates, samples and takes pdfs for the same wo several times. (So a
  // BSDF object is not for sharing between threads; each shading point
  // makes its own.)
  struct OutgoingTerms {
    Vec3f wo{NAN, NAN, NAN};
    float fd_mean = 0, ps = 0;
    float lambda = 0, g1 = 0;  // lambda(wo), G1(wo)
    // With extensions: the layer scale of the base (sheen, clearcoat) and
    // the lobe choice (cumulative: base, glass, diffuse transmission, sheen, coat).
    float scale = 1, coat_scale = 1, sheen_e = 0;
    float p_base = 1, c_glass = 1, c_dt = 1, c_sheen = 1;
    float p_glass = 0, p_dt = 0, p_sheen = 0, p_coat = 0;
    float coat_lambda = 0;
  };
  const OutgoingTerms& outgoing(Vec3f wo) const;
  void outgoing_extensions(OutgoingTerms& o, Vec3f wo) const;
  float specular_probability(Vec3f wo) const;  // needs cache_.fd_mean for wo
  float mean_dielectric_fresnel(Vec3f wo) const;
  // The opaque pair (diffuse + GGX reflection) for wo.z, wi.z > 0.
  Spectral eval_terms(const OutgoingTerms& o, Vec3f wo, Vec3f wi, Vec3f h, float d) const;
  void fresnel_special(float voh, float fw, Spectral& fd, Spectral& fm) const;
  Spectral eval_pdf_base(const OutgoingTerms& o, Vec3f wo, Vec3f wi, float* pdf) const;
  Spectral eval_pdf_extensions(const OutgoingTerms& o, Vec3f wo, Vec3f wi, float* pdf) const;
  std::optional<BsdfSample> sample_extensions(Vec3f wo, float u0, float u1, float u2) const;
  std::optional<BsdfSample> sample_base(Vec3f wo, float u0, float u1, float u2) const;
  Spectral coat_eval(Vec3f wo, Vec3f wi, float* pdf) const;

  Spectral base_, diffuse_;
  float metallic_, alpha_, specular_;
  float f0_ = 0.04f;  // the opaque dielectric's Schlick F0
  float dw_;          // (1 − metallic)(1 − transmission): the opaque dielectric's weight
  GgxDistribution ggx_;
  bool extensions_ = false;      // any lobe beyond the opaque pair, or a layer above it
  bool special_fresnel_ = false;  // specular colour, conductor or thin film
  bool transmits_ = false, dispersive_ = false;
  float dt_ = 0;
  // The extension lobes and inputs, shared between copies (a BSDF without
  // extensions stays small: it is built and copied at every path vertex).
  // Counted without atomics (copies of a BSDF stay on its thread) and
  // released out of line, so that a core material's BSDF costs a null test
  // where it is copied or destroyed: std::shared_ptr's inlined release sat
  // at nine places in the path loop (docs/measurements/performance.md,
  // "session 6, the instruction cache").
  struct Extensions;
  static void retain(Extensions* e);
  static void release(Extensions* e);
  class SharedExtensions {
   public:
    SharedExtensions() = default;
    explicit SharedExtensions(Extensions* e) : p_(e) {}
    SharedExtensions(const SharedExtensions& o) noexcept : p_(o.p_) {
      if (p_) [[unlikely]]
        retain(p_);
    }
    SharedExtensions(SharedExtensions&& o) noexcept : p_(o.p_) { o.p_ = nullptr; }
    SharedExtensions& operator=(SharedExtensions o) noexcept {
      std::swap(p_, o.p_);
      return *this;
    }
    ~SharedExtensions() {
      if (p_) [[unlikely]]
        release(p_);
    }
    const Extensions* operator->() const { return p_; }
    explicit operator bool() const { return p_ != nullptr; }

   private:
    Extensions* p_ = nullptr;
  };
  SharedExtensions ext_;
  mutable OutgoingTerms cache_;
};


// Inline: per-sample path (called from the integrator for every vertex).
inline GltfBsdf::GltfBsdf(const Spectral& base_color, float metallic, float roughness, float specular)
    : base_(base_color),
      metallic_(std::clamp(metallic, 0.0f, 1.0f)),
      // α below ~1e-3 makes D a near-delta that float precision cannot
      // represent; clamp (a mirror is then very slightly rough).
      alpha_(std::max(roughness * roughness, 1e-3f)),
      specular_(std::clamp(specular, 0.0f, 1.0f)),
      dw_(1.0f - metallic_),
      ggx_(GgxDistribution::isotropic(alpha_)) {
  for (int i = 0; i < kSpectralSamples; ++i) base_[i] = std::clamp(base_[i], 0.0f, 1.0f);
  diffuse_ = base_;
}

inline const GltfBsdf::OutgoingTerms& GltfBsdf::outgoing(Vec3f wo) const {
  if (wo.x != cache_.wo.x || wo.y != cache_.wo.y || wo.z != cache_.wo.z) {
    cache_.wo = wo;
    cache_.fd_mean = specular_ > 0 ? mean_dielectric_fresnel(wo) : 0.0f;
    cache_.ps = specular_probability(wo);
    cache_.lambda = lambda(wo);
    cache_.g1 = 1.0f / (1.0f + cache_.lambda);  // G1(wo)
    if (extensions_) outgoing_extensions(cache_, wo);
  }
  return cache_;
}

// f for unit h = normalize(wo + wi) and d = D(h) (wo.z, wi.z > 0).
inline Spectral GltfBsdf::eval_terms(const OutgoingTerms& o, Vec3f wo, Vec3f wi, Vec3f h, float d) const {
  const float voh = std::max(0.0f, dot(wo, h));
  const float fw = schlick_weight(voh);
  const float fd_mean = o.fd_mean;
  const float spec = d / (1.0f + o.lambda + lambda(wi)) / (4.0f * wo.z * wi.z);
  Spectral f;
  if (special_fresnel_) {
    Spectral fd, fm;
    fresnel_special(voh, fw, fd, fm);
    for (int i = 0; i < kSpectralSamples; ++i)
      f[i] = dw_ * ((1.0f - fd_mean) * diffuse_[i] * kInvPi + fd[i] * spec) + metallic_ * fm[i] * spec;
    return f;
  }
  const float fd = specular_ * (f0_ + (1.0f - f0_) * fw);
  for (int i = 0; i < kSpectralSamples; ++i) {
    const float c = base_[i];
    const float fm = c + (1.0f - c) * fw;
    f[i] = dw_ * ((1.0f - fd_mean) * diffuse_[i] * kInvPi + fd * spec) + metallic_ * fm * spec;
  }
  return f;
}

inline Spectral GltfBsdf::eval_pdf_base(const OutgoingTerms& o, Vec3f wo, Vec3f wi, float* pdf) const {
  float p = (1.0f - o.ps) * wi.z * kInvPi;
  Vec3f h = wo + wi;
  const float hl = length(h);
  if (!(hl > 0)) {
    if (pdf) *pdf = p;
    return Spectral(0);
  }
  h = h / hl;
  const float d = D(h);
  if (o.ps > 0) p += o.ps * o.g1 * d / (4.0f * wo.z);
  if (pdf) *pdf = p;
  return eval_terms(o, wo, wi, h, d);
}

inline Spectral GltfBsdf::eval_pdf(Vec3f wo, Vec3f wi, float& pdf) const {
  pdf = 0;
  if (wo.z <= 0) return Spectral(0);
  const OutgoingTerms& o = outgoing(wo);
  if (extensions_) return eval_pdf_extensions(o, wo, wi, &pdf);
  if (wi.z <= 0) return Spectral(0);
  return eval_pdf_base(o, wo, wi, &pdf);
}

// Lobe selection from the Fresnel-weighted albedos at normal-ish incidence;
// the same for all 4 wavelengths (it uses their average), so the path pdf
// does not depend on λ and the hero weights stay equal.
inline float GltfBsdf::specular_probability(Vec3f wo) const {
  const float fw = schlick_weight(wo.z);
  const float c = base_.average();
  const float fd = cache_.fd_mean;  // set by outgoing() just before
  const float spec = dw_ * fd + metallic_ * (c + (1.0f - c) * fw);
  const float diff = dw_ * (1.0f - fd) * (dt_ > 0 ? diffuse_.average() : c);
  if (spec <= 0) return 0;
  if (diff <= 0) return 1;
  return std::clamp(spec / (spec + diff), 0.05f, 0.95f);
}

}  // namespace prism::render
