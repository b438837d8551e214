#pragma once
// `--wavelengths START:END:STEP` (nm, END included) of `prism query`, also
// the Python module's Cube.query(wavelengths="…"): the same list of floats.
#include <string>
#include <vector>

namespace prism::cli {

// Throws prism::Error("--wavelengths: …") when malformed, outside
// 360..830 nm or longer than 100000.
std::vector<float> parse_wavelength_range(const std::string& spec);

}  // namespace prism::cli
