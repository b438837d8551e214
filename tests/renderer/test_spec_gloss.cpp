// KHR_materials_pbrSpecularGlossiness converted at load
// (renderer/gltf/material_extensions/khr_materials_pbrSpecularGlossiness.md):
// the fields of the converted material and the per-texel roughness.
#include <doctest/doctest.h>

#include <cmath>

#include "renderer/gltf/loader.h"

using namespace prism::render;

TEST_CASE("spec-gloss: metal/rough + specular colour + ior 0, roughness = 1 - glossiness x A per texel") {
  const std::string dir = std::string(PRISM_SOURCE_DIR) + "/tests/data/gltf-conformance/";
  const Scene plain = load_gltf(dir + "material_pbr_specular_glossiness.gltf", {});
  REQUIRE(plain.materials.size() == 1);
  const Material& p = plain.materials[0];
  CHECK(p.base_color[0] == 1.0f);
  CHECK(p.base_color[1] == 0.5f);
  CHECK(p.base_color[2] == 0.0f);
  CHECK(p.metallic == 0.0f);
  CHECK(p.roughness == doctest::Approx(0.5));  // 1 - glossinessFactor 0.5
  CHECK(p.specular_color[0] == doctest::Approx(0.2));
  CHECK(p.ior == 0.0f);  // F0 = specular colour
  CHECK(p.base_color_texture.valid());
  CHECK(!p.metallic_roughness_texture.valid());
  CHECK(p.extended());

  const Scene s = load_gltf(dir + "material_pbr_specular_glossiness_textured.gltf", {});
  REQUIRE(s.materials.size() == 1);
  const Material& m = s.materials[0];
  CHECK(m.roughness == 1.0f);
  CHECK(m.glossiness_pending < 0);
  REQUIRE(m.metallic_roughness_texture.valid());
  REQUIRE(m.specular_color_texture.valid());
  const Image& rough = s.images[size_t(m.metallic_roughness_texture.image)];
  const Image& spec = s.images[size_t(m.specular_color_texture.image)];
  REQUIRE(rough.bits == 8);
  REQUIRE(rough.width == 4);
  REQUIRE(s.info.images.size() == s.images.size());
  // The file's glossiness alpha: 255 in the top-left 2x2 block, 64 beside it.
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      const int alpha = ((x / 2 + y / 2) % 2) ? 64 : 255;
      const Vec4f t = rough.texel(size_t(x), size_t(y));
      INFO("texel " << x << "," << y);
      CHECK(t.y == doctest::Approx(std::round(255.0 * (1.0 - 0.8 * alpha / 255.0)) / 255.0));
      CHECK(t.z == 0.0f);  // metallic 0
      CHECK(spec.texel(size_t(x), size_t(y)).w == doctest::Approx(alpha / 255.0));  // the colour use keeps its texture
    }
}
