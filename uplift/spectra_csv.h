#pragma once
// Spectra CSV files: a header "wavelength_nm,<name>,<name>,..." then one row
// per wavelength (strictly increasing), '#' starts a comment line. Every
// defect is rejected with "<file>:<line>: <reason>" (prism::Error).
#include <string>
#include <vector>

#include "uplift/spectrum.h"

namespace prism {

enum class SpectrumKind { Reflectance, Emission };

// Units of a spectra CSV (issue 29). By default wavelengths are nm and
// reflectances fractions, and a file that looks otherwise is refused with
// the fix named: wavelengths all below 100 look like µm, a reflectance
// column above 2 looks like percent. Explicit units convert (µm × 1000,
// percent ÷ 100) or, `fraction`, accept reflectances above 2 as they are.
struct SpectraUnits {
  enum class Wavelength { Nanometre, Micrometre } wavelength = Wavelength::Nanometre;
  enum class Value { Auto, Fraction, Percent } value = Value::Auto;
  // "nm", "um" (or "µm"), "fraction", "percent", comma-separated;
  // prism::Error naming `option` otherwise.
  static SpectraUnits parse(const std::string& list, const std::string& option = "--units");
};

// Reflectances between -kNegativeTolerance and 0 (instrument noise around
// black) are clamped to 0 with a warning; below it they are an error. For
// emission the tolerance is that fraction of the column's peak.
constexpr double kNegativeTolerance = 0.01;

struct SpectraTable {
  std::vector<double> wavelengths;
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  // columns[i][row]
  std::vector<std::string> warnings;         // "<file>: ..." (clamped noise), for the caller to print

  SampledSpectrum spectrum(size_t column) const;
  // Column by name; throws prism::Error naming `source` when missing.
  size_t column_index(const std::string& name, const std::string& source) const;
};

// Parses CSV text; `source` names the file in error messages. Negative values
// are rejected for both kinds beyond the noise tolerance above;
// reflectances above 1 are accepted (fluorescent and retro-reflective
// samples are measured that way), above 2 only with explicit units.
SpectraTable parse_spectra_csv(const std::string& text, const std::string& source,
                               SpectrumKind kind, const SpectraUnits& units = {});
// Reads and parses a file; prints the table's warnings to stderr
// ("prism: warning: ...").
SpectraTable read_spectra_csv(const std::string& path, SpectrumKind kind, const SpectraUnits& units = {});

// Writes atomically (temporary file then rename): no half-written output.
void write_spectra_csv(const std::string& path, const SpectraTable& table,
                       const std::string& comment = "");

// Reads a whole file, with "<path>: <reason>" errors; refuses files larger
// than max_bytes before reading them.
std::string read_text_file(const std::string& path, size_t max_bytes = 256u << 20);
// Writes `bytes` to `path` through a temporary file and a rename.
void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace prism
