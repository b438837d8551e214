#include "renderer/integrator/scene_wavelengths.h"

#include <algorithm>

#include "renderer/lights/environment_map.h"
#include "renderer/scene/spectral_inputs.h"

namespace prism::render {

std::vector<const EmissionSpectrum*> scene_emission_spectra(const Scene& scene,
                                                            const std::vector<const EmissionSpectrum*>& illuminants,
                                                            const LightSet* lights) {
  if (illuminants.size() != 1) return illuminants;
  const EnvironmentMap* map = lights ? lights->environment_map() : nullptr;
  const bool spectral_env = map && map->spectral();
  std::vector<bool> used(scene.spectral ? scene.spectral->spectra.size() : 0, false);
  // The illuminant lights whatever has no spectrum of its own: the uniform
  // or RGB environment, lights and emissive or unlit materials without one.
  bool illuminant = !lights || (lights->has_environment() && !spectral_env);
  for (const PunctualLight& L : scene.lights) {
    if (!L.visible) continue;
    if (L.emission_spectrum >= 0) used[size_t(L.emission_spectrum)] = true;
    else illuminant = true;
  }
  for (const Material& m : scene.materials) {
    if (!m.unlit && !m.is_emissive()) continue;
    if (m.emission_spectrum >= 0) used[size_t(m.emission_spectrum)] = true;
    else illuminant = true;
  }
  std::vector<const EmissionSpectrum*> out;
  if (illuminant) out.push_back(illuminants[0]);
  for (size_t i = 0; i < used.size(); ++i)
    if (used[i]) out.push_back(&scene.spectral->spectra[i]);
  if (spectral_env && map->mean_spectrum()) out.push_back(map->mean_spectrum());
  if (out.empty()) out.push_back(illuminants[0]);  // nothing emits: as before
  return out;
}

WavelengthDistribution scene_wavelengths(const Scene& scene, const std::vector<const EmissionSpectrum*>& illuminants,
                                         const LightSet* lights) {
  const std::vector<const EmissionSpectrum*> s = scene_emission_spectra(scene, illuminants, lights);
  if (illuminants.size() != 1) return WavelengthDistribution(illuminants);
  return WavelengthDistribution(s, WavelengthDistribution::kVisualShare, true);
}

}  // namespace prism::render
