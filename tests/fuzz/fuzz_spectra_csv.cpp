// libFuzzer target: the spectra CSV reader (uplift/spectra_csv.h
// parse_spectra_csv), both kinds (the first byte picks reflectance or
// emission), and the table accessors on success. prism::Error is the
// expected outcome for bad input.
#include <cstdint>
#include <string>

#include "common/error.h"
#include "uplift/spectra_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const auto kind = (data[0] & 1) ? prism::SpectrumKind::Emission : prism::SpectrumKind::Reflectance;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const prism::SpectraTable t = prism::parse_spectra_csv(text, "fuzz.csv", kind);
    for (size_t i = 0; i < t.names.size(); ++i) {
      const prism::SampledSpectrum s = t.spectrum(i);
      (void)s;
      (void)t.column_index(t.names[i], "fuzz.csv");
    }
  } catch (const prism::Error&) {
  }
  return 0;
}
