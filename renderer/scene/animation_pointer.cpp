#include "renderer/scene/animation_pointer.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace prism::render {
// A named namespace, not an anonymous one: the sanitizer stage builds the
// library as unity units, where file-local names of two sources meet.
namespace pointer_setters {

using Coll = PointerTarget::Collection;

// Values are clamped to the property's range before they are set (the
// extension's rule), here the ranges the material readers accept.
float unit(double v) { return float(std::clamp(v, 0.0, 1.0)); }
float nonneg(double v) { return float(std::max(0.0, v)); }

template <float Material::*F>
void unit_factor(PoseState& s, int i, const double* v, int) {
  s.scene.materials[size_t(i)].*F = unit(v[0]);
}
template <float Material::*F>
void positive_factor(PoseState& s, int i, const double* v, int) {
  s.scene.materials[size_t(i)].*F = nonneg(v[0]);
}
template <float Material::*F>
void any_factor(PoseState& s, int i, const double* v, int) {
  s.scene.materials[size_t(i)].*F = float(v[0]);
}
template <float (Material::*F)[3]>
void colour3(PoseState& s, int i, const double* v, int) {
  for (int c = 0; c < 3; ++c) (s.scene.materials[size_t(i)].*F)[c] = unit(v[c]);
}

void base_colour(PoseState& s, int i, const double* v, int) {
  for (int c = 0; c < 4; ++c) s.scene.materials[size_t(i)].base_color[c] = unit(v[c]);
}
// emissive holds factor x KHR_materials_emissive_strength.
void emissive_factor(PoseState& s, int i, const double* v, int) {
  Material& m = s.scene.materials[size_t(i)];
  for (int c = 0; c < 3; ++c) m.emissive[c] = unit(v[c]) * m.emissive_strength;
}
void emissive_strength(PoseState& s, int i, const double* v, int) {
  Material& m = s.scene.materials[size_t(i)];
  const float k = nonneg(v[0]);
  // The factor alone is emissive / strength (a strength of 0 keeps no
  // factor to scale: the file's factor is then lost, documented).
  for (int c = 0; c < 3; ++c) m.emissive[c] = m.emissive_strength > 0 ? m.emissive[c] / m.emissive_strength * k : 0;
  m.emissive_strength = k;
}
void ior(PoseState& s, int i, const double* v, int) {
  s.scene.materials[size_t(i)].ior = float(v[0] == 0 ? 0.0 : std::max(1.0, v[0]));
}
void attenuation_distance(PoseState& s, int i, const double* v, int) {
  s.scene.materials[size_t(i)].attenuation_distance = v[0] > 0 ? float(v[0]) : INFINITY;
}

// KHR_texture_transform of texture slot `Slot` (texture_slots() order).
template <int Slot>
TextureTransform& transform_of(PoseState& s, int i) {
  return const_cast<TextureSlot*>(texture_slots(s.scene.materials[size_t(i)])[Slot].second)->transform;
}
template <int Slot>
void tt_offset(PoseState& s, int i, const double* v, int) {
  TextureTransform& t = transform_of<Slot>(s, i);
  t.offset[0] = float(v[0]), t.offset[1] = float(v[1]);
  t.rebuild();
}
template <int Slot>
void tt_rotation(PoseState& s, int i, const double* v, int) {
  TextureTransform& t = transform_of<Slot>(s, i);
  t.rotation = v[0];
  t.rebuild();
}
template <int Slot>
void tt_scale(PoseState& s, int i, const double* v, int) {
  TextureTransform& t = transform_of<Slot>(s, i);
  t.scale[0] = float(v[0]), t.scale[1] = float(v[1]);
  t.rebuild();
}

// Lights: every placement of file light i (Scene::lights is per node).
void light_colour(PoseState& s, int i, const double* v, int) {
  for (PunctualLight& L : s.scene.lights)
    if (L.source == i)
      for (int c = 0; c < 3; ++c) L.color[c] = nonneg(v[c]);
}
void light_intensity(PoseState& s, int i, const double* v, int) {
  for (PunctualLight& L : s.scene.lights)
    if (L.source == i) L.intensity = nonneg(v[0]) * L.unit_scale;
}
void light_range(PoseState& s, int i, const double* v, int) {
  for (PunctualLight& L : s.scene.lights)
    if (L.source == i) L.range = v[0] > 0 ? float(v[0]) : 0.0f;
}
void light_inner(PoseState& s, int i, const double* v, int) {
  for (PunctualLight& L : s.scene.lights)
    if (L.source == i) L.cos_inner = float(std::cos(std::clamp(v[0], 0.0, 1.5707963)));
}
void light_outer(PoseState& s, int i, const double* v, int) {
  for (PunctualLight& L : s.scene.lights)
    if (L.source == i) L.cos_outer = float(std::cos(std::clamp(v[0], 0.0, 1.5707963)));
}

void camera_yfov(PoseState& s, int i, const double* v, int) {
  s.scene.cameras[size_t(i)].yfov = float(std::clamp(v[0], 1e-6, 3.1));
}
void camera_xmag(PoseState& s, int i, const double* v, int) {
  s.scene.cameras[size_t(i)].xmag = float(std::max(1e-9, std::abs(v[0])));
}
void camera_ymag(PoseState& s, int i, const double* v, int) {
  s.scene.cameras[size_t(i)].ymag = float(std::max(1e-9, std::abs(v[0])));
}
void camera_znear(PoseState& s, int i, const double* v, int) {
  s.scene.cameras[size_t(i)].znear = nonneg(v[0]);
}

void node_translation(PoseState& s, int i, const double* v, int) { std::copy(v, v + 3, s.nodes[size_t(i)].translation); }
void node_rotation(PoseState& s, int i, const double* v, int) { std::copy(v, v + 4, s.nodes[size_t(i)].rotation); }
void node_scale(PoseState& s, int i, const double* v, int) { std::copy(v, v + 3, s.nodes[size_t(i)].scale); }
void node_weights(PoseState& s, int i, const double* v, int n) {
  std::vector<float>& w = s.nodes[size_t(i)].weights;
  w.resize(size_t(n));
  for (int k = 0; k < n; ++k) w[size_t(k)] = float(v[k]);
}
void node_visible(PoseState& s, int i, const double* v, int) { s.nodes[size_t(i)].visible = v[0] != 0; }
// A mesh's weights: the nodes that use its default weights (Deformer).
void mesh_weights(PoseState& s, int i, const double* v, int n) {
  for (const Deformer& d : s.scene.deformers)
    if (d.gltf_mesh == i && !d.own_weights) node_weights(s, d.node, v, n);
}

#define MAT(path) "/materials/{}/" path
#define EXT(name, path) "/materials/{}/extensions/" name "/" path
#define TT(slot_path, slot)                                                                               \
  {slot_path "/extensions/KHR_texture_transform/offset", Coll::Material, 2, false, false, tt_offset<slot>},   \
      {slot_path "/extensions/KHR_texture_transform/rotation", Coll::Material, 1, false, false, tt_rotation<slot>}, \
      {slot_path "/extensions/KHR_texture_transform/scale", Coll::Material, 2, false, false, tt_scale<slot>}

}  // namespace pointer_setters

const std::vector<PointerTarget>& pointer_targets() {
  using namespace pointer_setters;
  // The texture slots by their index in texture_slots() (scene.h), each at
  // its place in the material's JSON.
  static const std::vector<PointerTarget> table = {
      {"/nodes/{}/translation", Coll::Node, 3, false, true, node_translation},
      {"/nodes/{}/rotation", Coll::Node, 4, true, true, node_rotation},
      {"/nodes/{}/scale", Coll::Node, 3, false, true, node_scale},
      {"/nodes/{}/weights", Coll::Node, 0, false, true, node_weights},
      {"/nodes/{}/extensions/KHR_node_visibility/visible", Coll::Node, 1, false, true, node_visible},
      {"/meshes/{}/weights", Coll::Mesh, 0, false, true, mesh_weights},
      {MAT("pbrMetallicRoughness/baseColorFactor"), Coll::Material, 4, false, false, base_colour},
      {MAT("pbrMetallicRoughness/metallicFactor"), Coll::Material, 1, false, false, unit_factor<&Material::metallic>},
      {MAT("pbrMetallicRoughness/roughnessFactor"), Coll::Material, 1, false, false, unit_factor<&Material::roughness>},
      {MAT("emissiveFactor"), Coll::Material, 3, false, false, emissive_factor},
      {MAT("alphaCutoff"), Coll::Material, 1, false, false, positive_factor<&Material::alpha_cutoff>},
      {MAT("normalTexture/scale"), Coll::Material, 1, false, false, any_factor<&Material::normal_scale>},
      {EXT("KHR_materials_emissive_strength", "emissiveStrength"), Coll::Material, 1, false, false, emissive_strength},
      {EXT("KHR_materials_ior", "ior"), Coll::Material, 1, false, false, ior},
      {EXT("KHR_materials_specular", "specularFactor"), Coll::Material, 1, false, false, unit_factor<&Material::specular>},
      {EXT("KHR_materials_specular", "specularColorFactor"), Coll::Material, 3, false, false,
       [](PoseState& s, int i, const double* v, int) {
         for (int c = 0; c < 3; ++c) s.scene.materials[size_t(i)].specular_color[c] = nonneg(v[c]);
       }},
      {EXT("KHR_materials_transmission", "transmissionFactor"), Coll::Material, 1, false, false,
       unit_factor<&Material::transmission>},
      {EXT("KHR_materials_volume", "thicknessFactor"), Coll::Material, 1, false, false, positive_factor<&Material::thickness>},
      {EXT("KHR_materials_volume", "attenuationDistance"), Coll::Material, 1, false, false, attenuation_distance},
      {EXT("KHR_materials_volume", "attenuationColor"), Coll::Material, 3, false, false, colour3<&Material::attenuation_color>},
      {EXT("KHR_materials_dispersion", "dispersion"), Coll::Material, 1, false, false, positive_factor<&Material::dispersion>},
      {EXT("KHR_materials_iridescence", "iridescenceFactor"), Coll::Material, 1, false, false,
       unit_factor<&Material::iridescence>},
      {EXT("KHR_materials_iridescence", "iridescenceIor"), Coll::Material, 1, false, false,
       positive_factor<&Material::iridescence_ior>},
      {EXT("KHR_materials_iridescence", "iridescenceThicknessMinimum"), Coll::Material, 1, false, false,
       positive_factor<&Material::iridescence_thickness_min>},
      {EXT("KHR_materials_iridescence", "iridescenceThicknessMaximum"), Coll::Material, 1, false, false,
       positive_factor<&Material::iridescence_thickness_max>},
      {EXT("KHR_materials_clearcoat", "clearcoatFactor"), Coll::Material, 1, false, false, unit_factor<&Material::clearcoat>},
      {EXT("KHR_materials_clearcoat", "clearcoatRoughnessFactor"), Coll::Material, 1, false, false,
       unit_factor<&Material::clearcoat_roughness>},
      {EXT("KHR_materials_clearcoat", "clearcoatNormalTexture/scale"), Coll::Material, 1, false, false,
       any_factor<&Material::clearcoat_normal_scale>},
      {EXT("KHR_materials_sheen", "sheenColorFactor"), Coll::Material, 3, false, false, colour3<&Material::sheen_color>},
      {EXT("KHR_materials_sheen", "sheenRoughnessFactor"), Coll::Material, 1, false, false,
       unit_factor<&Material::sheen_roughness>},
      {EXT("KHR_materials_anisotropy", "anisotropyStrength"), Coll::Material, 1, false, false,
       unit_factor<&Material::anisotropy_strength>},
      {EXT("KHR_materials_anisotropy", "anisotropyRotation"), Coll::Material, 1, false, false,
       any_factor<&Material::anisotropy_rotation>},
      {EXT("KHR_materials_diffuse_transmission", "diffuseTransmissionFactor"), Coll::Material, 1, false, false,
       unit_factor<&Material::diffuse_transmission>},
      {EXT("KHR_materials_diffuse_transmission", "diffuseTransmissionColorFactor"), Coll::Material, 3, false, false,
       colour3<&Material::diffuse_transmission_color>},
      TT(MAT("pbrMetallicRoughness/baseColorTexture"), 0),
      TT(MAT("pbrMetallicRoughness/metallicRoughnessTexture"), 1),
      TT(MAT("normalTexture"), 2),
      TT(MAT("emissiveTexture"), 3),
      TT(EXT("KHR_materials_specular", "specularTexture"), 4),
      TT(EXT("KHR_materials_specular", "specularColorTexture"), 5),
      TT(EXT("KHR_materials_transmission", "transmissionTexture"), 6),
      TT(EXT("KHR_materials_volume", "thicknessTexture"), 7),
      TT(EXT("KHR_materials_iridescence", "iridescenceTexture"), 8),
      TT(EXT("KHR_materials_iridescence", "iridescenceThicknessTexture"), 9),
      TT(EXT("KHR_materials_clearcoat", "clearcoatTexture"), 10),
      TT(EXT("KHR_materials_clearcoat", "clearcoatRoughnessTexture"), 11),
      TT(EXT("KHR_materials_clearcoat", "clearcoatNormalTexture"), 12),
      TT(EXT("KHR_materials_sheen", "sheenColorTexture"), 13),
      TT(EXT("KHR_materials_sheen", "sheenRoughnessTexture"), 14),
      TT(EXT("KHR_materials_anisotropy", "anisotropyTexture"), 15),
      TT(EXT("KHR_materials_diffuse_transmission", "diffuseTransmissionTexture"), 16),
      TT(EXT("KHR_materials_diffuse_transmission", "diffuseTransmissionColorTexture"), 17),
      {"/extensions/KHR_lights_punctual/lights/{}/color", Coll::Light, 3, false, false, light_colour},
      {"/extensions/KHR_lights_punctual/lights/{}/intensity", Coll::Light, 1, false, false, light_intensity},
      {"/extensions/KHR_lights_punctual/lights/{}/range", Coll::Light, 1, false, false, light_range},
      {"/extensions/KHR_lights_punctual/lights/{}/spot/innerConeAngle", Coll::Light, 1, false, false, light_inner},
      {"/extensions/KHR_lights_punctual/lights/{}/spot/outerConeAngle", Coll::Light, 1, false, false, light_outer},
      {"/cameras/{}/perspective/yfov", Coll::Camera, 1, false, false, camera_yfov},
      {"/cameras/{}/perspective/znear", Coll::Camera, 1, false, false, camera_znear},
      {"/cameras/{}/orthographic/xmag", Coll::Camera, 1, false, false, camera_xmag},
      {"/cameras/{}/orthographic/ymag", Coll::Camera, 1, false, false, camera_ymag},
      {"/cameras/{}/orthographic/znear", Coll::Camera, 1, false, false, camera_znear},
  };
  return table;
}
#undef MAT
#undef EXT
#undef TT

int match_pointer(const std::string& pointer, int& index) {
  const std::vector<PointerTarget>& t = pointer_targets();
  for (size_t k = 0; k < t.size(); ++k) {
    const char* hole = std::strstr(t[k].pattern, "{}");
    const size_t pre = size_t(hole - t[k].pattern);
    const char* post = hole + 2;
    if (pointer.compare(0, pre, t[k].pattern, pre) != 0) continue;
    size_t i = pre, digits = 0;
    long long value = 0;
    while (i < pointer.size() && pointer[i] >= '0' && pointer[i] <= '9' && digits < 9)
      value = value * 10 + (pointer[i++] - '0'), ++digits;
    // RFC 6901 array indices: no leading zeros (but "0" itself).
    if (!digits || (digits > 1 && pointer[pre] == '0')) continue;
    if (pointer.compare(i, std::string::npos, post) != 0) continue;
    index = int(value);
    return int(k);
  }
  return -1;
}

}  // namespace prism::render
