#pragma once
// What a BSDF's sample() returns, shared by every lobe.
#include "renderer/base/math.h"
#include "renderer/base/spectral.h"

namespace prism::render {

struct BsdfSample {
  Vec3f wi;
  // BSDF value (without the cosine). For a specular (delta) event, the
  // event's weight divided by |cos θi|, so f |cos θi| / pdf is the
  // throughput factor either way.
  Spectral f;
  float pdf = 0;  // solid angle; for a delta event the probability of choosing it
  bool delta = false;
  // A transmission whose direction depends on the wavelength (dispersion):
  // wi is refracted for lane 0 (the hero), the other lanes' values are not
  // meaningful and the path must drop them (see
  // renderer/integrator/path_integrator.cpp).
  bool dispersive = false;
};

}  // namespace prism::render
