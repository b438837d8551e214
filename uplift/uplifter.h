#pragma once
// The one interface through which the renderer sees uplifting: linear RGB of
// the uplifter's space + 4 wavelengths -> 4 reflectances in [0, 1].
// Implementations: the sigmoid cube (JH19) and the constrained moment cube.
#include <algorithm>
#include <array>
#include <memory>
#include <string>

#include "uplift/rgb_space.h"

namespace prism {

class Uplifter {
 public:
  virtual ~Uplifter() = default;
  // rgb: linear RGB in space(). Components are clamped to [0, 1] (negative
  // values to 0, values above 1 to 1); r = g = b gives a flat spectrum.
  // lambda: wavelengths in nm (inside [kLambdaMin, kLambdaMax]).
  virtual void reflectance(const float rgb[3], const float lambda[4], float out[4]) const = 0;
  virtual RgbSpaceId space() const = 0;
  // Short description for logs: "sigmoid srgb 64^3 (coefficient interpolation)".
  virtual std::string describe() const = 0;
  // Issue 34: the observer the cube was fitted for (its header's settings
  // field "observer=NAME"; absent, as in every older cube: "cie1931-2").
  const std::string& fitted_observer() const { return fitted_observer_; }
  void set_fitted_observer(std::string name) { fitted_observer_ = std::move(name); }

 private:
  std::string fitted_observer_ = "cie1931-2";
};

// How a sigmoid cube interpolates inside a voxel. Moment cubes always
// interpolate spectra (the paper, Sec. 3.5).
enum class Interpolation { Coefficients, Spectra };

// name_or_path: "builtin-sigmoid-srgb", "builtin-sigmoid-wrgb",
// "builtin-moment-srgb", or a cube file written by `prism fit`.
// Throws prism::Error with a one-line reason.
std::unique_ptr<Uplifter> load_uplifter(const std::string& name_or_path,
                                        Interpolation interpolation = Interpolation::Spectra);
// The same from a cube file's bytes (e.g. a cube fitted in memory); `source`
// names it in error messages.
std::unique_ptr<Uplifter> uplifter_from_bytes(const std::string& bytes, const std::string& source,
                                              Interpolation interpolation = Interpolation::Spectra);

// The spectrum every emitter gets from the chosen illuminant
// (docs/DESIGN.md, "Emission"):
// the SPD normalised to unit luminance (Y = Σ E ȳ = 1). The renderer
// multiplies it by the light's intensity, its max RGB component m, and the
// uplifted tint rgb / m, so white lights (r = g = b) emit the illuminant.
class EmissionSpectrum {
 public:
  explicit EmissionSpectrum(const Illuminant& illuminant);
  // Unit-luminance SPD at a wavelength (linear interpolation on 1 nm grid).
  // Inline: the renderer calls it for every wavelength of every camera sample.
  float at(float lambda) const {
    const float x = std::clamp(lambda - static_cast<float>(kLambdaMin), 0.0f, static_cast<float>(kGridCount - 1));
    const int i = std::min(static_cast<int>(x), kGridCount - 2);
    const float t = x - static_cast<float>(i);
    return grid_[i] + t * (grid_[i + 1] - grid_[i]);
  }

 private:
  std::array<float, kGridCount> grid_{};
};

}  // namespace prism
