#include "uplift/gamut.h"

#include <cmath>

namespace prism {

ReflectanceGamut::ReflectanceGamut(const RgbSpace& space, const Illuminant& il, const Observer& obs) {
  const SpectrumToRgb to_rgb(space, il, obs);
  // Generators: RGB response of each 5 nm band of the 1 nm grid.
  std::vector<Vec3> gen;
  for (int start = 0; start < kGridCount; start += 5) {
    Vec3 g{0, 0, 0};
    for (int i = start; i < std::min(start + 5, kGridCount); ++i)
      for (int k = 0; k < 3; ++k) g[k] += to_rgb.weights()[k][i];
    if (std::abs(g[0]) + std::abs(g[1]) + std::abs(g[2]) > 1e-12) gen.push_back(g);
  }
  for (const Vec3& g : gen)
    for (int k = 0; k < 3; ++k) centre_[k] += 0.5 * g[k];
  for (size_t a = 0; a < gen.size(); ++a)
    for (size_t b = a + 1; b < gen.size(); ++b) {
      Vec3 n = {gen[a][1] * gen[b][2] - gen[a][2] * gen[b][1],
                gen[a][2] * gen[b][0] - gen[a][0] * gen[b][2],
                gen[a][0] * gen[b][1] - gen[a][1] * gen[b][0]};
      const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      if (len < 1e-14) continue;
      for (double& v : n) v /= len;
      double h = 0;
      for (const Vec3& g : gen) h += 0.5 * std::abs(n[0] * g[0] + n[1] * g[1] + n[2] * g[2]);
      slabs_.push_back({n, h});
    }
}

bool ReflectanceGamut::contains(const Vec3& rgb) const {
  const Vec3 d = {rgb[0] - centre_[0], rgb[1] - centre_[1], rgb[2] - centre_[2]};
  for (const Slab& s : slabs_) {
    // A small tolerance keeps the black and white vertices (and the sRGB
    // cube's edges, which touch the solid only there) inside.
    if (std::abs(s.n[0] * d[0] + s.n[1] * d[1] + s.n[2] * d[2]) > s.half_width * (1 + 1e-9) + 1e-9)
      return false;
  }
  return true;
}

int ReflectanceGamut::depth_for_resolution(int res) {
  const int diagonal = std::max(1, res - 1);
  return std::max(1, static_cast<int>(std::ceil(std::log2(static_cast<double>(diagonal)))));
}

Vec3 ReflectanceGamut::map_into(const Vec3& rgb, int depth) const {
  if (contains(rgb)) return rgb;
  Vec3 inner = {0.5, 0.5, 0.5}, outer = rgb;
  for (;;) {
    const Vec3 mid = {(inner[0] + outer[0]) / 2, (inner[1] + outer[1]) / 2, (inner[2] + outer[2]) / 2};
    const bool in = contains(mid);
    if (depth > 0) {
      (in ? inner : outer) = mid;
      --depth;
    } else {
      return in ? mid : inner;
    }
  }
}

}  // namespace prism
