#include "renderer/bsdf.h"

namespace prism::render {

namespace {
inline float schlick_weight(float cos_theta) {
  const float m = std::clamp(1.0f - cos_theta, 0.0f, 1.0f);
  const float m2 = m * m;
  return m2 * m2 * m;
}
// E_{h ~ VNDF(wo)}[(1 - wo·h)^5] on a (cos θo, α) grid: the Schlick weight
// averaged over the visible normals. Built once (a few ms) by quadrature
// over the VNDF sampling domain.
class SchlickAverageTable {
 public:
  static constexpr int kCos = 32, kAlpha = 32;
  SchlickAverageTable() {
    constexpr int kU = 24;
    for (int a = 0; a < kAlpha; ++a)
      for (int c = 0; c < kCos; ++c) {
        const float alpha = std::max(1e-3f, float(a) / float(kAlpha - 1));
        const float cos_o = std::max(1e-3f, float(c) / float(kCos - 1));
        const MetalRoughBsdf probe(Spectral(1), 0, std::sqrt(alpha));
        const Vec3f wo{std::sqrt(1 - cos_o * cos_o), 0, cos_o};
        double sum = 0;
        for (int i = 0; i < kU; ++i)
          for (int j = 0; j < kU; ++j) {
            const Vec3f h = probe.sample_visible_normal(wo, (float(i) + 0.5f) / kU, (float(j) + 0.5f) / kU);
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

}  // namespace

const MetalRoughBsdf::OutgoingTerms& MetalRoughBsdf::outgoing(Vec3f wo) const {
  if (wo.x != cache_.wo.x || wo.y != cache_.wo.y || wo.z != cache_.wo.z) {
    cache_.wo = wo;
    cache_.fd_mean = specular_ > 0 ? mean_dielectric_fresnel(wo) : 0.0f;
    cache_.ps = specular_probability(wo);
    cache_.lambda = lambda(wo);
    cache_.g1 = 1.0f / (1.0f + cache_.lambda);  // G1(wo)
  }
  return cache_;
}

float MetalRoughBsdf::mean_dielectric_fresnel(Vec3f wo) const {
  // The table is a smooth function; add a tiny margin for its interpolation error.
  return std::min(1.0f, specular_ * (0.04f + 0.96f * schlick_average().lookup(wo.z, alpha_)) * 1.002f);
}

MetalRoughBsdf::MetalRoughBsdf(const Spectral& base_color, float metallic, float roughness, float specular)
    : base_(base_color),
      metallic_(std::clamp(metallic, 0.0f, 1.0f)),
      // α below ~1e-3 makes D a near-delta that float precision cannot
      // represent; clamp (a mirror is then very slightly rough).
      alpha_(std::max(roughness * roughness, 1e-3f)),
      specular_(std::clamp(specular, 0.0f, 1.0f)) {
  for (int i = 0; i < kSpectralSamples; ++i) base_[i] = std::clamp(base_[i], 0.0f, 1.0f);
}

// f for unit h = normalize(wo + wi) and d = D(h) (wo.z, wi.z > 0).
Spectral MetalRoughBsdf::eval_terms(const OutgoingTerms& o, Vec3f wo, Vec3f wi, Vec3f h, float d) const {
  const float voh = std::max(0.0f, dot(wo, h));
  const float fw = schlick_weight(voh);
  const float fd = specular_ * (0.04f + 0.96f * fw);
  const float fd_mean = o.fd_mean;
  const float spec = d / (1.0f + o.lambda + lambda(wi)) / (4.0f * wo.z * wi.z);
  Spectral f;
  for (int i = 0; i < kSpectralSamples; ++i) {
    const float c = base_[i];
    const float fm = c + (1.0f - c) * fw;
    f[i] = (1.0f - metallic_) * ((1.0f - fd_mean) * c * kInvPi + fd * spec) + metallic_ * fm * spec;
  }
  return f;
}

Spectral MetalRoughBsdf::eval(Vec3f wo, Vec3f wi) const {
  if (wo.z <= 0 || wi.z <= 0) return Spectral(0);
  Vec3f h = wo + wi;
  const float hl = length(h);
  if (!(hl > 0)) return Spectral(0);
  h = h / hl;
  return eval_terms(outgoing(wo), wo, wi, h, D(h));
}

Spectral MetalRoughBsdf::eval_pdf(Vec3f wo, Vec3f wi, float& pdf) const {
  pdf = 0;
  if (wo.z <= 0 || wi.z <= 0) return Spectral(0);
  const OutgoingTerms& o = outgoing(wo);
  float p = (1.0f - o.ps) * wi.z * kInvPi;
  Vec3f h = wo + wi;
  const float hl = length(h);
  if (!(hl > 0)) {
    pdf = p;
    return Spectral(0);
  }
  h = h / hl;
  const float d = D(h);
  if (o.ps > 0) p += o.ps * o.g1 * d / (4.0f * wo.z);
  pdf = p;
  return eval_terms(o, wo, wi, h, d);
}

// Lobe selection from the Fresnel-weighted albedos at normal-ish incidence;
// the same for all 4 wavelengths (it uses their average), so the path pdf
// does not depend on λ and the hero weights stay equal.
float MetalRoughBsdf::specular_probability(Vec3f wo) const {
  const float fw = schlick_weight(wo.z);
  const float c = base_.average();
  const float fd = cache_.fd_mean;  // set by outgoing() just before
  const float spec = (1.0f - metallic_) * fd + metallic_ * (c + (1.0f - c) * fw);
  const float diff = (1.0f - metallic_) * (1.0f - fd) * c;
  if (spec <= 0) return 0;
  if (diff <= 0) return 1;
  return std::clamp(spec / (spec + diff), 0.05f, 0.95f);
}

Vec3f MetalRoughBsdf::sample_visible_normal(Vec3f wo, float u1, float u2) const {
  const Vec3f vh = normalize({alpha_ * wo.x, alpha_ * wo.y, wo.z});
  const float lensq = vh.x * vh.x + vh.y * vh.y;
  const Vec3f t1 = lensq > 0 ? Vec3f{-vh.y, vh.x, 0} / std::sqrt(lensq) : Vec3f{1, 0, 0};
  const Vec3f t2 = cross(vh, t1);
  const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
  const float p1 = r * std::cos(phi);
  float p2 = r * std::sin(phi);
  const float s = 0.5f * (1.0f + vh.z);
  p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * p2;
  const Vec3f nh = t1 * p1 + t2 * p2 + vh * std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2));
  return normalize({alpha_ * nh.x, alpha_ * nh.y, std::max(1e-7f, nh.z)});
}

float MetalRoughBsdf::pdf(Vec3f wo, Vec3f wi) const {
  if (wo.z <= 0 || wi.z <= 0) return 0;
  const OutgoingTerms& o = outgoing(wo);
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

std::optional<BsdfSample> MetalRoughBsdf::sample(Vec3f wo, float u0, float u1, float u2) const {
  if (wo.z <= 0) return std::nullopt;
  const float ps = outgoing(wo).ps;
  BsdfSample s;
  if (u0 < ps) {
    const Vec3f h = sample_visible_normal(wo, u1, u2);
    s.wi = h * (2.0f * dot(wo, h)) - wo;
  } else {
    // Cosine-weighted hemisphere (Malley's method, concentric-free polar form).
    const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
    s.wi = {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1.0f - u1))};
  }
  if (s.wi.z <= 0) return std::nullopt;
  s.f = eval_pdf(wo, s.wi, s.pdf);
  if (!(s.pdf > 0)) return std::nullopt;
  return s;
}

}  // namespace prism::render
