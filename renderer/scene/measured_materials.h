#pragma once
// Measured-spectrum materials (README "Measured-spectrum materials"): a glTF
// material may name a reflectance spectrum, a column of a CSV file in the
// scene's folder, in its extras:
//   "extras": {"prism:reflectance": {"csv": "spectra.csv", "column": "red"}}
// The file stays valid glTF; other viewers (and prism's uplift channels) use
// baseColorFactor. The `truth` channel of `prism compare` uses the spectrum
// instead of uplifting the RGB (base colour factor and texture are ignored
// for such materials there).
//
// The extras are read from the glTF JSON here rather than in the loader:
// they matter only to the truth channel, and keeping them apart leaves the
// loader's validation path unchanged.
#include <array>
#include <string>
#include <vector>

#include "renderer/base/spectral.h"
#include "uplift/wavelengths.h"

namespace prism::render {

struct MeasuredMaterials {
  std::vector<int> spectrum_of_material;  // per glTF material: index into spectra, or -1
  std::vector<std::array<float, kGridCount>> spectra;  // on the 1 nm grid, clamped to [0, 1]

  // The measured reflectance of material `m` at the 4 wavelengths; false
  // when the material has none.
  bool reflectance(int m, const Wavelengths& wl, Spectral& out) const;
};

// Throws prism::Error "<scene>: material N ('name'): <reason>" for a bad
// entry, a CSV outside the scene's folder (unless allowed), a missing file
// or column.
MeasuredMaterials load_measured_materials(const std::string& gltf_path, bool allow_outside_uris);

}  // namespace prism::render
