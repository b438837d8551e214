#include "renderer/bsdf.h"

namespace prism::render {

namespace {
using detail::schlick_weight;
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

float MetalRoughBsdf::mean_dielectric_fresnel(Vec3f wo) const {
  // The table is a smooth function; add a tiny margin for its interpolation error.
  return std::min(1.0f, specular_ * (0.04f + 0.96f * schlick_average().lookup(wo.z, alpha_)) * 1.002f);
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
