#pragma once
// What the renderer tests that light a scene by a D65 environment or lamps
// share (test_bdpt, test_volume_scatter, test_transmission): the spectral
// context over the smooth test uplifter, and a furnace's reference, the
// emitter's Y through the very wavelength samples the film drew.
#include <cstdint>

#include "renderer/base/sampler.h"
#include "renderer/film/film.h"
#include "renderer/integrator/render_loop.h"
#include "renderer/shading/spectral_context.h"
#include "test_support.h"
#include "uplift/illuminant.h"

namespace prism::test {

// D65 emission uplifted by SmoothUplifter. A rig derives from it; the
// members keep this order because ctx points at up and emission.
struct D65Spectra {
  SmoothUplifter up;
  Illuminant il = illuminant("D65");
  EmissionSpectrum emission{il};
  render::SpectralContext ctx{&up, &emission};
};

// Adds to `ref` the Y of `emission` through the wavelengths of each of
// pixel (x, y)'s s.spp samples, divided by s.spp: the value a perfect
// furnace gives that pixel. It replays the render loop's sampler (the
// same seed, pixel index and sample; dimensions 0 and 1 are the film
// position, 2 the hero wavelength), so the reference has the film's
// spectral noise and the ratio film / reference none.
inline void add_furnace_reference_y(double& ref, const EmissionSpectrum& emission, const render::RenderSettings& s,
                                    int x, int y) {
  for (int k = 0; k < s.spp; ++k) {
    render::PixelSampler sampler(s.seed, uint64_t(y) * uint64_t(s.width) + uint64_t(x), uint32_t(k));
    sampler.start_dimension(0);
    sampler.next(), sampler.next();
    const render::Wavelengths wl = render::Wavelengths::sample(sampler.next());
    render::Spectral E;
    for (int j = 0; j < render::kSpectralSamples; ++j) E[j] = emission.at(wl.lambda[j]);
    ref += render::xyz_of_sample(E, wl)[1] / s.spp;
  }
}

}  // namespace prism::test
