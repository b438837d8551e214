#pragma once
// Spectra CSV files: a header "wavelength_nm,<name>,<name>,..." then one row
// per wavelength (strictly increasing), '#' starts a comment line. Every
// defect is rejected with "<file>:<line>: <reason>" (prism::Error).
#include <string>
#include <vector>

#include "uplift/spectrum.h"

namespace prism {

enum class SpectrumKind { Reflectance, Emission };

struct SpectraTable {
  std::vector<double> wavelengths;
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  // columns[i][row]

  SampledSpectrum spectrum(size_t column) const;
  // Column by name; throws prism::Error naming `source` when missing.
  size_t column_index(const std::string& name, const std::string& source) const;
};

// Parses CSV text; `source` names the file in error messages. Negative values
// are rejected for both kinds; reflectances above 1 are accepted (fluorescent
// and retro-reflective samples are measured that way).
SpectraTable parse_spectra_csv(const std::string& text, const std::string& source,
                               SpectrumKind kind);
SpectraTable read_spectra_csv(const std::string& path, SpectrumKind kind);

// Writes atomically (temporary file then rename): no half-written output.
void write_spectra_csv(const std::string& path, const SpectraTable& table,
                       const std::string& comment = "");

// Reads a whole file, with "<path>: <reason>" errors; refuses files larger
// than max_bytes before reading them.
std::string read_text_file(const std::string& path, size_t max_bytes = 256u << 20);
// Writes `bytes` to `path` through a temporary file and a rename.
void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace prism
