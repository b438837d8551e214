#include "renderer/shading/spectral_context.h"

#include "common/hot_text.h"
#include "renderer/scene/measured_materials.h"
#include "uplift/uplifter.h"

namespace prism::render {

PRISM_HOT Spectral uplift_reflectance(const Uplifter& up, const float rgb[3], const Wavelengths& wl) {
  Spectral out;
  up.reflectance(rgb, wl.lambda, out.v.data());
  return out;
}

PRISM_HOT Spectral base_reflectance(const SpectralContext& ctx, int material, const float rgb[3],
                                    const Wavelengths& wl) {
  Spectral base(0);
  if (ctx.measured && ctx.measured->reflectance(material, wl, base)) return base;
  return uplift_reflectance(*ctx.uplifter, rgb, wl);
}

}  // namespace prism::render
