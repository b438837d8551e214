#pragma once
// The renderer's own scene description, independent of glTF and Embree:
// meshes in object space, instances placing them in the world, materials,
// images, punctual lights and cameras. The glTF loader fills it; the Embree
// layer and the integrator only read it.
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "renderer/base/math.h"
#include "renderer/scene/texture.h"

namespace prism::render {

struct SpectralInputs;  // renderer/scene/spectral_inputs.h
class Fluorescence;

enum class AlphaMode : uint8_t { Opaque, Mask, Blend };

// A glTF material: the core metallic-roughness model plus every material
// extension prism reads, each block filled by one unit of the loader
// (renderer/gltf/material_extensions/). RGB values are linear in the scene's RGB
// space and uplifted to spectra at every hit; scalar texture channels follow
// the extension texts (noted per slot). Defaults are the spec's, so a block
// left untouched means "extension absent".
struct Material {
  std::string name;
  // Core (glTF 2.0 §3.9).
  float base_color[4] = {1, 1, 1, 1};
  TextureSlot base_color_texture;
  float metallic = 1, roughness = 1;
  TextureSlot metallic_roughness_texture;  // B = metallic, G = roughness
  TextureSlot normal_texture;
  float normal_scale = 1;
  float emissive[3] = {0, 0, 0};  // factor × KHR_materials_emissive_strength
  float emissive_strength = 1;    // that strength alone (for `prism info`)
  TextureSlot emissive_texture;
  AlphaMode alpha_mode = AlphaMode::Opaque;
  float alpha_cutoff = 0.5f;
  bool double_sided = false;

  // KHR_materials_unlit: the base colour is emitted radiance under the
  // chosen illuminant (E(λ) · uplift), or under the material's own
  // emission_spectrum; nothing scatters.
  bool unlit = false;
  // A shadow catcher (issue 32, docs/compositing.md): seen from the camera
  // it shows only the light the rest of the scene takes from it (film
  // alpha); to every other ray it is an ordinary surface. Material extras
  // `prism:shadow_catcher`, a node's extras (its mesh's materials), or
  // `--ground`.
  bool shadow_catcher = false;
  // KHR_materials_ior.
  float ior = 1.5f;
  // KHR_materials_pbrSpecularGlossiness, converted at load to the fields
  // above (gltf/material_extensions/khr_materials_pbrSpecularGlossiness.md):
  // the glossinessFactor while its texture awaits the per-texel conversion
  // into metallic_roughness_texture G (−1: nothing pending).
  float glossiness_pending = -1;
  // KHR_materials_specular: specularFactor × texture.A scales the
  // dielectric Fresnel (0: pure Lambertian); colour × texture.RGB (colour
  // texture) tints F0.
  float specular = 1;
  TextureSlot specular_texture;  // A
  float specular_color[3] = {1, 1, 1};
  TextureSlot specular_color_texture;  // RGB, colour
  // KHR_materials_transmission.
  float transmission = 0;
  TextureSlot transmission_texture;  // R
  // KHR_materials_volume: without it (or thickness 0) the surface is thin
  // walled. attenuation_color is uplifted: σ_a(λ) = −ln T(λ) / distance.
  // A closed mesh gives the path length; thickness × texture G (mesh units)
  // is used only on an open mesh (MeshPrimitive::open_volume).
  bool thin_walled = true;
  float thickness = 0;
  TextureSlot thickness_texture;  // G
  float attenuation_distance = INFINITY;
  float attenuation_color[3] = {1, 1, 1};
  // KHR_materials_volume_scatter (renderer/shading/random_walk.h): the
  // medium also scatters. Its extinction is KHR_materials_volume's
  // σ_t(λ) = −ln c(λ) / distance; the single-scatter albedo comes from the
  // uplifted multiscatter colour; Henyey–Greenstein with g = anisotropy.
  bool volume_scatter = false;
  float multiscatter_color[3] = {0, 0, 0};
  float scatter_anisotropy = 0;
  // KHR_materials_dispersion: 20 / Abbe number (0: none).
  float dispersion = 0;
  // KHR_materials_iridescence (thicknesses in nm).
  float iridescence = 0;
  TextureSlot iridescence_texture;  // R
  float iridescence_ior = 1.3f;
  float iridescence_thickness_min = 100, iridescence_thickness_max = 400;
  TextureSlot iridescence_thickness_texture;  // G, lerps min..max
  // KHR_materials_clearcoat.
  float clearcoat = 0;
  TextureSlot clearcoat_texture;  // R
  float clearcoat_roughness = 0;
  TextureSlot clearcoat_roughness_texture;  // G
  TextureSlot clearcoat_normal_texture;
  float clearcoat_normal_scale = 1;
  // KHR_materials_sheen.
  float sheen_color[3] = {0, 0, 0};
  TextureSlot sheen_color_texture;  // RGB, colour
  float sheen_roughness = 0;
  TextureSlot sheen_roughness_texture;  // A
  // KHR_materials_anisotropy (rotation in radians, counter-clockwise from
  // the tangent).
  float anisotropy_strength = 0, anisotropy_rotation = 0;
  TextureSlot anisotropy_texture;  // RG direction in [-1, 1], B strength
  // KHR_materials_diffuse_transmission.
  float diffuse_transmission = 0;
  TextureSlot diffuse_transmission_texture;  // A
  float diffuse_transmission_color[3] = {1, 1, 1};
  TextureSlot diffuse_transmission_color_texture;  // RGB, colour

  // Measured optics from the material's extras (beyond the spec; other
  // viewers use the factors above): "prism:ior" names a catalogue
  // dielectric (its IOR per wavelength replaces `ior` and `dispersion`),
  // "prism:conductor" a measured metal (complex IOR per wavelength
  // replaces the base-colour metal Fresnel). Indices into
  // renderer/scene/optics_catalogue.h; -1: none.
  int dielectric = -1;
  int conductor = -1;
  // Spectral inputs (issue 34, renderer/scene/spectral_inputs.h): extras
  // "prism:spectral_texture" (a reflective spectral EXR replacing the
  // base-colour texture) and "prism:emission_spectrum" (an SPD replacing
  // the illuminant's); indices into Scene::spectral; -1: none.
  int spectral_texture = -1;
  int emission_spectrum = -1;
  // "prism:fluorescence" (docs/fluorescence.md): a fluorescent layer over
  // the material (renderer/scene/fluorescence.h); null: none. Its paths
  // change wavelength, which the path integrator's general instantiation
  // handles (renderer/integrator/path_integrator.h).
  std::shared_ptr<const Fluorescence> fluorescence;

  // The extensions this material uses that the loader applied, in file
  // order (for `prism info`).
  std::vector<std::string> extensions;

  bool is_emissive() const { return emissive[0] > 0 || emissive[1] > 0 || emissive[2] > 0; }
  // Some lobe scatters below the surface (KHR_materials_transmission,
  // _diffuse_transmission): both faces are traced, media may be entered.
  bool transmits() const { return transmission > 0 || diffuse_transmission > 0; }
  // The mesh encloses a medium (transmits, not thin-walled; an open mesh is
  // still rendered thin-walled, see mesh_topology.h).
  bool bounds_volume() const { return !thin_walled && transmits(); }
  // Uses anything beyond the core metallic-roughness model: the core takes
  // a faster shading path (shading/material.cpp) that renders exactly as
  // the full composition would. Inline: asked at every path vertex. A new
  // extension whose defaults leave the core BSDF unchanged adds its test here.
  bool extended() const {
    const float* sc = specular_color;
    return transmits() || clearcoat > 0 || iridescence > 0 || anisotropy_strength > 0 || sheen_color[0] > 0 ||
           sheen_color[1] > 0 || sheen_color[2] > 0 || specular_texture.valid() || specular_color_texture.valid() ||
           !(sc[0] == 1 && sc[1] == 1 && sc[2] == 1) || conductor >= 0 || dielectric >= 0 || ior != 1.5f ||
           dispersion > 0 || spectral_texture >= 0;
  }
};

// Every texture slot of a material with its glTF name (for checks and
// `prism info`).
inline std::vector<std::pair<const char*, const TextureSlot*>> texture_slots(const Material& m) {
  return {{"baseColorTexture", &m.base_color_texture},
          {"metallicRoughnessTexture", &m.metallic_roughness_texture},
          {"normalTexture", &m.normal_texture},
          {"emissiveTexture", &m.emissive_texture},
          {"specularTexture", &m.specular_texture},
          {"specularColorTexture", &m.specular_color_texture},
          {"transmissionTexture", &m.transmission_texture},
          {"thicknessTexture", &m.thickness_texture},
          {"iridescenceTexture", &m.iridescence_texture},
          {"iridescenceThicknessTexture", &m.iridescence_thickness_texture},
          {"clearcoatTexture", &m.clearcoat_texture},
          {"clearcoatRoughnessTexture", &m.clearcoat_roughness_texture},
          {"clearcoatNormalTexture", &m.clearcoat_normal_texture},
          {"sheenColorTexture", &m.sheen_color_texture},
          {"sheenRoughnessTexture", &m.sheen_roughness_texture},
          {"anisotropyTexture", &m.anisotropy_texture},
          {"diffuseTransmissionTexture", &m.diffuse_transmission_texture},
          {"diffuseTransmissionColorTexture", &m.diffuse_transmission_color_texture}};
}

// TEXCOORD_0 .. TEXCOORD_3 are read (a texture may name any of them).
constexpr int kUvSets = 4;

// One glTF primitive as an indexed triangle list (strips and fans are
// converted). Optional attributes are empty when absent.
struct MeshPrimitive {
  std::vector<Vec3f> positions;
  std::vector<Vec3f> normals;   // empty: flat shading with the geometric normal
  std::vector<Vec4f> tangents;  // xyz + handedness w; generated for normal maps
  std::vector<Vec2f> uv[kUvSets];
  std::vector<Vec4f> colors;    // COLOR_0 (multiplies the base colour)
  std::vector<uint32_t> indices;  // 3 per triangle, all < positions.size()
  int material = -1;              // -1: the glTF default material
  // Its material bounds a volume but the surface is not closed
  // (mesh_topology.h): rendered thin walled with the thickness approximation.
  bool open_volume = false;
  size_t triangle_count() const { return indices.size() / 3; }
};

// Whether a mesh can shadow light that it emits itself, for shadow rays
// towards a point sampled on it (mesh_topology.h): if not, they skip its
// geometry (Instance::shadow_bit).
enum class SelfShadow : uint8_t {
  Possible,
  Never,           // planar: a segment ending on the plane meets it only there
  NeverFacingOut,  // a closed convex surface with counter-clockwise normals
                   // outward: never towards a triangle whose front faces the receiver
  NeverFacingIn,   // the same with the normals inward: towards a triangle whose back faces it
};

struct Mesh {
  std::string name;
  std::vector<MeshPrimitive> primitives;
  Bounds3f bounds;  // object space
  SelfShadow self_shadow = SelfShadow::Possible;  // set for large meshes that emit
};

// A mesh placed in the world by a node's global transform.
struct Instance {
  int mesh = -1;
  // The glTF node that places it and the transform below the node's
  // (EXT_mesh_gpu_instancing's per-instance TRS; identity otherwise), so
  // an animation can re-place it. animated: some animation moves the node
  // or an ancestor (the instance is then never baked into world space).
  int node = -1;
  Mat4 local;
  bool animated = false;
  // Its vertices change with the pose (a skin whose joints move, animated
  // morph weights: renderer/scene/deform.h): its BVH is refit per frame.
  bool deforms = false;
  // KHR_node_visibility: false when the node or an ancestor is hidden.
  bool visible = true;
  Mat4 to_world;
  Mat4 normal_to_world;  // inverse transpose
  bool mirrored = false;  // negative determinant: glTF reverses the winding
  // Its Embree ray-mask bit when its mesh never shadows its own light (0:
  // none; at most 31 instances get one): shadow rays towards it then carry
  // the mask ~shadow_bit and skip its BVH.
  uint32_t shadow_bit = 0;
  Affine3f xf, normal_xf;  // float copies of the two for shading

  void set_transform(const Mat4& world) {
    to_world = world;
    normal_to_world = world.normal_matrix();
    mirrored = world.det3() < 0;
    xf = Affine3f(to_world);
    normal_xf = Affine3f(normal_to_world);
  }
};

enum class LightType : uint8_t { Point, Spot, Directional };

// KHR_lights_punctual in world space. Intensity is photometric as the
// extension defines (cd for point/spot, lux for directional); the spectrum is
// the illuminant's unit-luminance SPD × intensity × uplifted colour tint.
struct PunctualLight {
  LightType type = LightType::Point;
  float color[3] = {1, 1, 1};
  float intensity = 1;
  Vec3f position;
  Vec3f direction{0, 0, -1};  // the direction the light points to
  float cos_inner = 1, cos_outer = 0.70710678f;
  float range = 0;  // point / spot cut-off distance; 0: infinite
  int node = -1;    // the glTF node that places it (for animation)
  int source = -1;  // its index in the file's KHR_lights_punctual list (animation pointers)
  // The factor the lighting mode applied to the file's intensity
  // (render_job.cpp), so an animated intensity keeps it.
  float unit_scale = 1;
  bool visible = true;  // KHR_node_visibility of its node
  // Its own SPD (light extras "prism:emission_spectrum", index into
  // Scene::spectral->spectra); -1: the illuminant's.
  int emission_spectrum = -1;
};

// KHR_lights_punctual's recommended range window, max(min(1 - (d/r)^4, 1), 0)
// (the 1/d^2 falloff is applied separately); 1 for an infinite range.
inline float light_range_window(float distance, float range) {
  if (!(range > 0)) return 1.0f;
  const float q = distance / range, q2 = q * q;
  return std::clamp(1.0f - q2 * q2, 0.0f, 1.0f);
}

enum class Projection : uint8_t { Perspective, Orthographic };

struct CameraDesc {
  std::string name;
  Projection projection = Projection::Perspective;
  float yfov = 0.8f;          // perspective: vertical field of view, radians
  float aspect = 0;           // 0: from the image
  float xmag = 1, ymag = 1;   // orthographic half extents
  float znear = 0.001f;
  Mat4 to_world;              // camera looks down -Z, +Y up
  int node = -1;              // the glTF node that places it (for animation)
  bool placed = false;        // a node of the chosen scene places it
  bool usable = true;         // false: a camera type prism does not know
  // A thin lens (issue 32, docs/depth-of-field.md), from the camera's glTF
  // extras (`prism:f_number`, `prism:focus_distance` in m,
  // `prism:aperture_blades`, `prism:aperture_rotation` in degrees,
  // `prism:sensor_height` in mm); 0: not given (a pinhole unless the
  // command line sets them).
  float f_number = 0, focus_distance = 0, aperture_rotation = 0, sensor_height = 0;
  int aperture_blades = 0;
};

// The glTF node graph, kept so that animations can re-pose the scene
// (renderer/scene/animation.h). Rest pose: the node's own TRS (or matrix).
struct SceneNode {
  double translation[3] = {0, 0, 0}, rotation[4] = {0, 0, 0, 1}, scale[3] = {1, 1, 1};
  bool has_matrix = false;  // a matrix node (animation cannot target it, the spec's rule)
  Mat4 matrix;
  std::vector<int> children;
  bool visible = true;         // KHR_node_visibility (hides the node and its descendants)
  std::vector<float> weights;  // morph weights (the node's, else its mesh's; empty: none)
};

// A glTF skin: joints (node indices) and their inverse bind matrices.
// A skinned vertex is sum_j w_j * world(joint_j) * inverse_bind_j * v
// (glTF 2.0 §3.7.3); the node's own transform is ignored.
struct Skin {
  std::string name;
  std::vector<int> joints;
  std::vector<Mat4> inverse_bind;  // one per joint (identity when absent)
};

// The rest data of one primitive that deforms (renderer/scene/deform.h):
// base attributes, morph-target deltas and skin influences. Its
// MeshPrimitive holds the deformed attributes of the current pose.
struct PrimitiveRest {
  std::vector<Vec3f> positions, normals;
  std::vector<Vec4f> tangents;
  struct Target {
    std::vector<Vec3f> positions, normals, tangents;  // deltas; empty: none
  };
  std::vector<Target> targets;
  int influences = 0;              // joints per vertex (4 per JOINTS_n set)
  std::vector<uint16_t> joints;    // influences per vertex, into Skin::joints
  std::vector<float> weights;      // the same, normalised to sum 1
};

// A mesh deformed for one node: a private copy of the mesh (Instance
// `instance` places it), its rest data and its skin (-1: morphs only).
struct Deformer {
  int node = -1, instance = -1, mesh = -1, skin = -1;
  int gltf_mesh = -1;       // the file's mesh (for /meshes/N/weights)
  bool own_weights = false;  // the node has its own weights (else the mesh's)
  std::vector<PrimitiveRest> rest;  // parallel to the mesh's primitives
  size_t targets = 0;               // morph targets of the mesh
};

// One glTF animation channel with its sampler, on TRS paths (morph
// weights are not animated). Keys are strictly increasing times in
// seconds; values hold 3 (translation, scale) or 4 (rotation, xyzw)
// numbers per key, three times that for CUBICSPLINE (in-tangent, value,
// out-tangent, as the spec stores them).
struct AnimationChannel {
  // Weights: the node's morph weights; Pointer: a KHR_animation_pointer
  // target (renderer/scene/animation_pointer.h), `pointer` its index in the
  // table and `node` the index the pointer names (material, light, ...).
  enum class Path : uint8_t { Translation, Rotation, Scale, Weights, Pointer };
  enum class Interpolation : uint8_t { Linear, Step, CubicSpline };
  int node = -1;
  Path path = Path::Translation;
  Interpolation interpolation = Interpolation::Linear;
  int components = 0;        // numbers per key value (0: 3, or 4 for rotation)
  bool quaternion = false;   // slerp and renormalise (rotations)
  int pointer = -1;
  std::string target;        // the JSON pointer it animates (for messages and `prism info`)
  std::vector<float> times, values;
  int width() const { return components > 0 ? components : path == Path::Rotation ? 4 : 3; }
};

struct Animation {
  std::string name;
  std::vector<AnimationChannel> channels;
  float start = 0, end = 0;  // seconds: the first and last key over all channels
};

// What the loader saw beyond the renderable scene, for `prism info`.
// One render setting a glTF file records for itself (issue 29): a member
// of the object `"prism:render"` in the asset's or the chosen scene's
// extras (docs/scene-settings.md), e.g. {"max_depth": 16}. The loader keeps
// the JSON scalar; renderer/job/scene_settings.cpp knows the keys.
struct SceneSetting {
  enum class Kind : uint8_t { Number, Boolean, Text, Other };
  std::string key;
  Kind kind = Kind::Other;
  double number = 0;
  bool boolean = false;
  std::string text;
  std::string where;  // "asset extras" | "scene 0 extras"
};

struct SceneInfo {
  std::string generator;
  std::vector<SceneSetting> render_settings;  // asset's first, then the scene's (later ones win)
  std::vector<std::string> extensions_used, extensions_required;
  struct ImageSource {
    int gltf_index = -1;
    std::string name, source, format;  // source: "file 'x.png'", "bufferView 3", "data URI"
    size_t encoded_bytes = 0;
    bool colour = false;  // decoded with the colour transfer function
  };
  std::vector<ImageSource> images;  // parallel to Scene::images
  std::vector<std::string> variants;  // KHR_materials_variants names
  std::string variant;                // the one applied ("" : the default materials)
  std::vector<std::string> animations;
  // Thin-walled transmissive materials on closed meshes
  // (closed_transmission.h), described for prism info and the summary;
  // closed_transmission_solid: rendered as solid glass (LoadOptions).
  std::string thin_glass_on_closed;
  bool closed_transmission_solid = false;
  std::vector<std::string> files;  // every file the loader read, the glTF first (scene hash)
  size_t nodes = 0, gltf_meshes = 0, skins = 0, morph_targets = 0, gpu_instanced_nodes = 0;
};

struct Scene {
  std::string source;  // the file it was loaded from (for messages)
  SceneInfo info;
  std::vector<Mesh> meshes;
  std::vector<Instance> instances;
  std::vector<Material> materials;
  std::vector<Image> images;
  std::vector<PunctualLight> lights;
  std::vector<CameraDesc> cameras;  // in node order of the chosen scene
  std::vector<SceneNode> nodes;     // every glTF node (the graph for animation)
  std::vector<int> roots;           // the chosen scene's root nodes
  std::vector<Animation> animations;
  std::vector<Skin> skins;
  std::vector<Deformer> deformers;
  std::vector<std::string> warnings;
  Bounds3f bounds;  // world space
  // Measured spectra the materials and lights name (null: none).
  std::shared_ptr<const SpectralInputs> spectral;

  // Decoded texel codes of all images, and vertex + index data of all
  // meshes (what the memory target is measured against).
  size_t texture_bytes() const {
    size_t n = 0;
    for (const Image& im : images) n += im.texel_bytes();
    return n;
  }
  size_t geometry_bytes() const {
    size_t n = 0;
    for (const Mesh& m : meshes)
      for (const MeshPrimitive& p : m.primitives)
        n += p.positions.size() * sizeof(Vec3f) + p.normals.size() * sizeof(Vec3f) +
             p.tangents.size() * sizeof(Vec4f) + (p.uv[0].size() + p.uv[1].size() + p.uv[2].size() + p.uv[3].size()) * sizeof(Vec2f) +
             p.colors.size() * sizeof(Vec4f) + p.indices.size() * sizeof(uint32_t);
    for (const Deformer& d : deformers)  // the rest data skinning and morphs start from
      for (const PrimitiveRest& r : d.rest) {
        n += r.positions.size() * sizeof(Vec3f) + r.normals.size() * sizeof(Vec3f) + r.tangents.size() * sizeof(Vec4f) +
             r.joints.size() * sizeof(uint16_t) + r.weights.size() * sizeof(float);
        for (const PrimitiveRest::Target& t : r.targets)
          n += (t.positions.size() + t.normals.size() + t.tangents.size()) * sizeof(Vec3f);
      }
    return n;
  }

  // The glTF default material for primitives without one.
  const Material& material(int index) const {
    static const Material default_material{};
    return index >= 0 ? materials[size_t(index)] : default_material;
  }
};

}  // namespace prism::render
