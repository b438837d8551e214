// KHR_materials_pbrSpecularGlossiness (archived), converted at load to the
// metallic-roughness model plus KHR_materials_specular and _ior (as
// glTF-Transform's metalRough() does, with ior 0 instead of 1000); the
// conversion and how far it departs from the original model:
// khr_materials_pbrSpecularGlossiness.md.
#include <cmath>

#include "renderer/gltf/material_extensions/registry.h"

namespace prism::render::gltf {
namespace {

// KHR_materials_ior's ior 0 means F0 = 1 (((0 − 1)/(0 + 1))²), so
// KHR_materials_specular's colour is F0 itself: F0 = min(1 × colour, 1) × 1.
// (glTF-Transform writes 1000, F0 0.996; prism clamps iors above 10.)
constexpr float kSpecGlossIor = 0.0f;

}  // namespace

void read_khr_materials_pbr_specular_glossiness(const ExtensionObject& e, Material& m) {
  float diffuse[4] = {1, 1, 1, 1};
  e.numbers("diffuseFactor", 4, diffuse, 0.0f, 1.0f);
  for (int c = 0; c < 4; ++c) m.base_color[c] = diffuse[c];
  m.base_color_texture = e.texture("diffuseTexture", true);  // replaces the core fallback's
  m.metallic = 0;
  float specular[3] = {1, 1, 1};
  e.numbers("specularFactor", 3, specular, 0.0f, 1.0f);
  const float glossiness = e.number("glossinessFactor", 1.0f, 0.0f, 1.0f);
  // roughness = 1 − glossiness (α = (1 − g)² in both models); a texture's
  // alpha is converted per texel by the finish step below.
  m.metallic_roughness_texture = e.texture("specularGlossinessTexture", false);
  m.roughness = 1.0f - glossiness;
  if (m.metallic_roughness_texture.valid()) m.glossiness_pending = glossiness, m.roughness = 1.0f;
  m.specular = 1;
  m.specular_texture = {};
  for (int c = 0; c < 3; ++c) m.specular_color[c] = specular[c];
  m.specular_color_texture = e.texture("specularGlossinessTexture", true);  // RGB: sRGB specular colour
  m.ior = kSpecGlossIor;
}

// The specular-glossiness texture's alpha (glossiness, linear) into a new
// data image whose G is 1 − glossinessFactor × A (the roughness the core
// reads from metallicRoughnessTexture G); R and B are 0 (metallic 0).
void finish_khr_materials_pbr_specular_glossiness(Scene& scene, Material& m) {
  if (m.glossiness_pending < 0) return;
  const float g = m.glossiness_pending;
  m.glossiness_pending = -1;
  const size_t from = size_t(m.metallic_roughness_texture.image);
  Image out;
  SceneInfo::ImageSource info;
  {
    const Image& src = scene.images[from];
    out.width = src.width, out.height = src.height, out.bits = src.bits;
    out.lut_rgb = src.lut_rgb;  // a data decode: code / max
    out.lut_alpha = src.lut_alpha;
    const size_t n = size_t(src.width) * size_t(src.height);
    const float top = src.bits == 8 ? 255.0f : 65535.0f;
    auto rough = [&](float alpha) { return std::lround(top * std::clamp(1.0f - g * alpha, 0.0f, 1.0f)); };
    if (src.bits == 8) {
      out.codes8.assign(4 * n, 0);
      for (size_t i = 0; i < n; ++i)
        out.codes8[4 * i + 1] = uint8_t(rough(src.lut_alpha[src.codes8[4 * i + 3]])), out.codes8[4 * i + 3] = 255;
    } else {
      out.codes16.assign(4 * n, 0);
      for (size_t i = 0; i < n; ++i)
        out.codes16[4 * i + 1] = uint16_t(rough(src.lut_alpha[src.codes16[4 * i + 3]])), out.codes16[4 * i + 3] = 65535;
    }
    if (from < scene.info.images.size()) info = scene.info.images[from];
  }
  info.format += ", converted: roughness = 1 - glossiness x A (KHR_materials_pbrSpecularGlossiness)";
  info.encoded_bytes = 0;
  info.colour = false;
  scene.images.push_back(std::move(out));
  if (scene.info.images.size() + 1 == scene.images.size()) scene.info.images.push_back(std::move(info));
  m.metallic_roughness_texture.image = int(scene.images.size()) - 1;
}

}  // namespace prism::render::gltf
