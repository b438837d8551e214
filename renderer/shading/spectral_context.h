#pragma once
// A channel of the image: the uplifter that turns RGB into reflectance, the
// illuminant its emitters radiate and, for the truth channel of `prism
// compare`, the measured spectra of materials; and the reflectance a
// channel gives an RGB at the path's 4 wavelengths.
#include "renderer/base/spectral.h"

namespace prism {
class Uplifter;
class EmissionSpectrum;
}  // namespace prism

namespace prism::render {

struct MeasuredMaterials;

struct SpectralContext {
  const Uplifter* uplifter = nullptr;
  const EmissionSpectrum* emission = nullptr;  // unit-luminance illuminant SPD
  // The truth channel of `prism compare`: materials with a measured
  // spectrum use it instead of uplifting their base colour.
  const MeasuredMaterials* measured = nullptr;
};

// The uplifter's reflectance of rgb at the 4 wavelengths.
Spectral uplift_reflectance(const Uplifter& up, const float rgb[3], const Wavelengths& wl);

// The base-colour reflectance of channel `ctx` at a shading point: the
// measured spectrum of its material in a truth channel, else the uplift.
Spectral base_reflectance(const SpectralContext& ctx, int material, const float rgb[3], const Wavelengths& wl);

}  // namespace prism::render
