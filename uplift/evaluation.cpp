#include "uplift/evaluation.h"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "uplift/colorimetry.h"

namespace prism {

GridSpectrum uplift_on_grid(const Uplifter& u, const Vec3& rgb) {
  const float f[3] = {float(rgb[0]), float(rgb[1]), float(rgb[2])};
  GridSpectrum g;
  for (int i = 0; i < kGridCount; i += 4) {
    float l[4], o[4];
    for (int j = 0; j < 4; ++j) l[j] = static_cast<float>(grid_lambda(std::min(i + j, kGridCount - 1)));
    u.reflectance(f, l, o);
    for (int j = 0; j < 4 && i + j < kGridCount; ++j) g[i + j] = o[j];
  }
  return g;
}

void uplift_at(const Uplifter& u, const float rgb[3], const float* lambdas, size_t count, float* out) {
  for (size_t i = 0; i < count; i += 4) {
    float l4[4], o4[4];
    for (size_t j = 0; j < 4; ++j) l4[j] = lambdas[std::min(i + j, count - 1)];
    u.reflectance(rgb, l4, o4);
    for (size_t j = 0; j < 4 && i + j < count; ++j) out[i + j] = o4[j];
  }
}

std::vector<RoundTrip> round_trips(const Uplifter& cube, const CubeHeader& header,
                                   const SpectraTable& constraints, const std::vector<bool>& seeded,
                                   const std::vector<std::string>& illuminant_names, const Observer& observer) {
  const RgbSpace& space = rgb_space(header.space);
  const SpectrumToRgb fit(space, illuminant(header.illuminant));
  std::vector<Colorimeter> cms;
  for (const std::string& n : illuminant_names) cms.emplace_back(illuminant(n), observer);
  const size_t k = constraints.names.size(), m = illuminant_names.size();
  std::vector<RoundTrip> out(k * m);
  tbb::parallel_for(size_t(0), k, [&](size_t c) {
    GridSpectrum s = constraints.spectrum(c).on_grid();
    for (double& v : s) v = std::clamp(v, 0.0, 1.0);
    const GridSpectrum up = uplift_on_grid(cube, fit.rgb(s));
    for (size_t i = 0; i < m; ++i) {
      const Colorimeter& cm = cms[i];
      out[c * m + i] = {constraints.names[c], illuminant_names[i], seeded[c],
                        ciede2000(xyz_to_lab(cm.xyz(s), cm.white()), xyz_to_lab(cm.xyz(up), cm.white()))};
    }
  });
  return out;
}

}  // namespace prism
