#include "renderer/integrator/bdpt_lanes.h"

#include <algorithm>
#include <stdexcept>

#include "renderer/lights/light_set.h"
#include "renderer/scene/spectral_inputs.h"
#include "renderer/shading/material.h"
#include "renderer/shading/shading_inputs.h"
#include "uplift/illuminant.h"

namespace prism::render {

BdptLanes::BdptLanes(const Scene& scene, std::vector<Channel> channels, std::vector<const EmissionSpectrum*> illuminants,
                     bool proxy)
    : scene_(scene), channels_(std::move(channels)), illuminants_(std::move(illuminants)),
      proxy_(proxy || channels_.size() > 1), c_(int(channels_.size())), k_(int(illuminants_.size())) {
  if (channels_.empty() || int(channels_.size()) > kMaxBdptChannels || illuminants_.empty() ||
      int(illuminants_.size()) > kMaxBdptIlluminants)
    throw std::invalid_argument("BdptLanes: 1..8 channels and 1..8 illuminants");
}

void BdptLanes::illuminants_at(const Wavelengths& wl, Spectral* E) const {
  // As unit_emission (shading/material.h) for each illuminant.
  for (int k = 0; k < illuminants(); ++k)
    for (int j = 0; j < kSpectralSamples; ++j) E[k][j] = illuminants_[size_t(k)]->at(wl.lambda[j]);
}

LaneSpectra BdptLanes::light(const BdptLights::Point& pt, float factor, const Spectral& lane0, const Wavelengths& wl,
                             const Spectral* E) const {
  LaneSpectra out = lanes_of(lane0);
  const int K = illuminants();
  for (int c = 0; c < channels(); ++c)
    for (int k = 0; k < K; ++k) {
      if (c == 0 && k == 0) continue;
      out[c * K + k] = emitted_spectrum(ctx(c), pt.rgb, pt.scale, wl,
                                        emitter_emission(scene_.spectral.get(), pt.spectrum, wl, E[k])) *
                       factor;
    }
  return out;
}

LaneSpectra BdptLanes::environment(const Vec3f& d, const Spectral& lane0, const Wavelengths& wl,
                                   const Spectral* E) const {
  LaneSpectra out = lanes_of(lane0);
  const int K = illuminants();
  for (int c = 0; c < channels(); ++c)
    for (int k = 0; k < K; ++k)
      if (c != 0 || k != 0) out[c * K + k] = lights(c).environment(d, wl, E[k]);
  return out;
}

LaneSpectra BdptLanes::surface(const ShadingPoint& sh, const Material& m, const Wavelengths& wl,
                               const Spectral* E) const {
  // The path tracer's add_emission (path_integrator.cpp).
  LaneSpectra out = lanes_of(sh.emitted);
  const int K = illuminants();
  for (int c = 0; c < channels(); ++c)
    for (int k = 0; k < K; ++k)
      if (c != 0 || k != 0)
        out[c * K + k] = emitted_spectrum(ctx(c), sh.emissive, 1.0f, wl,
                                          emitter_emission(scene_.spectral.get(), m.emission_spectrum, wl, E[k]));
  return out;
}

void BdptLanes::build(const ShadingPoint& sh, const Wavelengths& wl, Bsdfs& out) const {
  // The path tracer's proxy and channel BSDFs (path_integrator.cpp): the
  // proxy's base colour is the RGB's luminance; channel c uplifts the same
  // inputs (textures and frame shared) its own way.
  if (sh.inputs) {
    out.proxy.emplace(make_bsdf(*sh.inputs, nullptr, sh.material, wl));
  } else {
    const float y = std::clamp(rgb_luminance(sh.rgb), 0.0f, 1.0f);
    out.proxy.emplace(Spectral(y), sh.metallic, sh.roughness, sh.specular);
  }
  for (int c = 1; c < channels(); ++c) {
    if (sh.inputs)
      out.own[c].emplace(make_bsdf(*sh.inputs, &ctx(c), sh.material, wl));
    else
      out.own[c].emplace(base_reflectance(ctx(c), sh.material, sh.rgb, wl), sh.metallic, sh.roughness, sh.specular);
  }
}

bool BdptLanes::absorption(const Material& m, const Wavelengths& wl, ChannelSpectra& sigma) const {
  sigma = channels_of(Spectral(0));
  bool any = false;
  for (int c = 0; c < channels(); ++c) {
    Spectral s;
    if (medium_absorption(m, ctx(c), wl, s)) sigma[c] = s, any = true;
  }
  return any;
}

}  // namespace prism::render
