#pragma once
// Measured spectral optics, named from a material's extras (beyond the glTF
// spec): "prism:ior" names a dielectric whose IOR per wavelength comes from
// a published dispersion formula, "prism:conductor" a metal whose complex
// IOR η(λ) + i k(λ) comes from a published table. Sources are cited in
// optics_catalogue.cpp; names match case-insensitively (aliases listed
// there). Wavelengths in nm; outside a table's range the end value holds.
#include <string>
#include <string_view>

namespace prism::render {

// Index of the named catalogue entry, or -1.
int find_dielectric(std::string_view name);
int find_conductor(std::string_view name);
// "N-BK7, F2, fused-silica, water": the canonical names, for error messages.
std::string dielectric_names();
std::string conductor_names();

int dielectric_count();
int conductor_count();
std::string_view dielectric_name(int index);
std::string_view conductor_name(int index);

// Refractive index of catalogue dielectric `index` at λ (nm).
float dielectric_ior(int index, float lambda_nm);
// Complex IOR η + i k of catalogue conductor `index` at λ (nm), linear
// interpolation in the published table.
void conductor_ior(int index, float lambda_nm, float& eta, float& k);

// KHR_materials_dispersion: IOR at λ from the IOR at the d line (587.56 nm)
// and dispersion = 20 / V_d (V_d the Abbe number). The extension's linear
// model in 1/λ² (a Cauchy fit through the F and C lines):
//   n(λ) = n_d + (n_d − 1) / V_d · (523655 nm² / λ² − 1.5168)
// (523655 = 1 / (1/486.13² − 1/656.27²), 1.5168 = 523655 / 587.56²).
inline float abbe_ior(float ior, float dispersion, float lambda_nm) {
  if (!(dispersion > 0)) return ior;
  const float inv_v = dispersion / 20.0f;
  const float n = ior + (ior - 1.0f) * inv_v * (523655.0f / (lambda_nm * lambda_nm) - 1.5168f);
  return n > 1.0f ? n : 1.0f;
}

}  // namespace prism::render
