// libFuzzer target: the environment-map readers and the map built from them
// (renderer/lights/environment_map.h read_environment_image: OpenEXR, and
// Radiance RGBE through stb_image; EnvironmentMap: importance tables,
// lookups, sampling). The first byte picks the format (.exr or .hdr), the
// rest is the file. prism::Error is the expected outcome for bad input;
// anything else (a crash, a sanitizer report, another exception) is a
// finding.
#include <cstdint>
#include <string>
#include <vector>

#include "common/error.h"
#include "fuzz_input_file.h"
#include "renderer/lights/environment_map.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const bool hdr = data[0] & 1;
  const prism_fuzz::InputFile file("fuzz_env_map", hdr ? "env.hdr" : "env.exr", data + 1, size - 1);
  try {
    std::vector<std::string> warnings;
    prism::render::EnvironmentImage image = prism::render::read_environment_image(file.path(), warnings);
    const prism::render::EnvironmentMap map(std::move(image), 1.0f, 0.5f);
    float rgb[3];
    map.radiance({0, 0, 1}, rgb);
    map.radiance({0.3f, -0.9f, 0.1f}, rgb);
    for (const float u : {0.0f, 0.37f, 0.9999f}) {
      float pdf = 0;
      const prism::render::Vec3f d = map.sample(u, 1.0f - u, pdf);
      if (pdf > 0) (void)map.pdf(d);
    }
  } catch (const prism::Error&) {
  }
  return 0;
}
