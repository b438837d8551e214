#pragma once
// Illuminants: the built-in CIE set by name (case-insensitive: "d65", "FL11",
// "HP2", "LED-B1", "cornell_box_light", ...) or a spectra CSV path (its
// first column is the SPD). Relative SPDs, zero outside their sampled range.
#include <string>
#include <vector>

#include "uplift/spectrum.h"

namespace prism {

struct Illuminant {
  std::string name;  // canonical CIE name, or the file path
  SampledSpectrum spd;
  GridSpectrum grid;  // spd on the 1 nm grid
};

// Throws prism::Error for an unknown name or a bad file. A string that names
// a built-in illuminant wins over a file of the same name in the current
// folder; anything containing '/' or ending in ".csv" is a path.
Illuminant illuminant(const std::string& name_or_path);

// Canonical names of every built-in illuminant, in a stable order.
std::vector<std::string> builtin_illuminant_names();

// The 24 non-LED CIE illuminants of the paper's Table 1:
// A, B, C, D50, D55, D65, D75, FL1..FL12, HP1..HP5.
std::vector<std::string> table1_illuminant_names();

// Splits "A,D65,FL11" (also accepting "table1" as the Table 1 list).
std::vector<std::string> split_illuminant_list(const std::string& list);

}  // namespace prism
