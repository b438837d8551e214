// libFuzzer target: the spectral OpenEXR reader behind `prism spectrum-at`
// (renderer/film/spectral_exr.h read_spectral_exr): the whole image, and one
// row band as spectrum-at reads it. The input is written as a .exr file.
// prism::Error is the expected outcome for bad input; anything else (a
// crash, a sanitizer report, another exception) is a finding.
#include <cstdint>

#include "common/error.h"
#include "fuzz_input_file.h"
#include "renderer/film/spectral_exr.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const prism_fuzz::InputFile file("fuzz_spectral_exr", "spectral.exr", data, size);
  try {
    const prism::render::SpectralImage all = prism::render::read_spectral_exr(file.path());
    if (all.width > 0 && all.height > 0 && !all.wavelengths.empty()) {
      (void)all.pixel(all.width - 1, all.height - 1)[all.wavelengths.size() - 1];
      const int y = all.height / 2;
      const prism::render::SpectralImage band = prism::render::read_spectral_exr(file.path(), y, 1);
      (void)band.pixel(0, y)[0];
    }
  } catch (const prism::Error&) {
  }
  return 0;
}
