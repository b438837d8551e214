// libFuzzer target: the cube readers (uplift/sigmoid_cube.h
// SigmoidCube::decode, uplift/moment_cube.h MomentCube::decode; both run on
// every input). A cube that decodes is also looked up at a few RGB values,
// so an inconsistent decoded structure shows as an out-of-bounds read.
// prism::Error is the expected outcome for bad input.
#include <cstdint>
#include <string>

#include <xxhash.h>

#include "common/error.h"
#include "uplift/moment_cube.h"
#include "uplift/sigmoid_cube.h"

namespace {
void probe(const prism::Uplifter& u) {
  static const float rgb[][3] = {{0, 0, 0}, {1, 1, 1}, {0.5f, 0.2f, 0.9f}, {0.999f, 0.001f, 0.5f}, {-1, 2, 0.3f}};
  const float lambda[4] = {360, 500, 650, 830};
  float out[4];
  for (const auto& c : rgb) u.reflectance(c, lambda, out);
  (void)u.describe();
}
}  // namespace

void decode_both(const std::string& bytes);

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  decode_both(bytes);
  // Most mutations break the checksum and stop there; the same input with
  // its last 8 bytes replaced by a valid XXH64 reaches the payload parsers.
  if (size >= 8) {
    std::string fixed = bytes;
    const uint64_t h = XXH64(fixed.data(), fixed.size() - 8, 0);
    for (int i = 0; i < 8; ++i) fixed[fixed.size() - 8 + i] = static_cast<char>((h >> (8 * i)) & 0xff);
    decode_both(fixed);
  }
  return 0;
}

void decode_both(const std::string& bytes) {
  try {
    prism::SigmoidCube c = prism::SigmoidCube::decode(bytes, "fuzz.cube");
    probe(c);
    c.set_interpolation(prism::Interpolation::Spectra);
    probe(c);
  } catch (const prism::Error&) {
  }
  try {
    const prism::MomentCube c = prism::MomentCube::decode(bytes, "fuzz.cube");
    probe(c);
    // Seeded voxels take the seed-blend path.
    const float lambda[4] = {360, 500, 650, 830};
    float out[4];
    for (size_t i = 0; i < c.constraint_names().size(); ++i)
      if (const prism::SeedRep* s = c.seed(i)) c.reflectance(s->rgb, lambda, out);
  } catch (const prism::Error&) {
  }
}
