#pragma once
// One glTF material extension = one unit: a function that reads the
// extension's JSON object into the Material (renderer/scene/scene.h),
// registered by name in registry.cpp. Units see their object only through
// ExtensionObject's checked getters, so they need no JSON library and every
// bad value is one line naming the material, the extension and the field.
#include <string>
#include <vector>

#include "renderer/scene/scene.h"

namespace prism::render::gltf {

class ExtensionObject {
 public:
  virtual ~ExtensionObject() = default;
  virtual bool has(const char* key) const = 0;
  // A finite number in [lo, hi]; fallback when absent.
  virtual float number(const char* key, float fallback, float lo, float hi) const = 0;
  // Three non-negative numbers into out (left unchanged when absent).
  virtual void color(const char* key, float out[3]) const = 0;
  // n finite numbers in [lo, hi] into out (left unchanged when absent).
  virtual void numbers(const char* key, size_t n, float* out, float lo, float hi) const = 0;
  // A textureInfo (invalid slot when absent). colour: decoded with the
  // colour transfer function (RGB colour textures), else as data.
  virtual TextureSlot texture(const char* key, bool colour) const = 0;
  // A normalTextureInfo: its slot, and its scale into *scale.
  virtual TextureSlot normal_texture(const char* key, float* scale) const = 0;
  virtual void warn(const std::string& what) const = 0;
};

using MaterialExtensionReader = void (*)(const ExtensionObject&, Material&);
// Optional second step, after every image is decoded: what a unit can only
// do on texels (a per-texel conversion into a new image appended to
// Scene::images). Called for each material that has the extension.
using MaterialExtensionFinish = void (*)(Scene&, Material&);

struct MaterialExtension {
  const char* name;
  MaterialExtensionReader read;
  MaterialExtensionFinish finish = nullptr;
};

// Every material extension prism applies, in the order they are applied
// (a unit may rely on the core material having been read).
const std::vector<MaterialExtension>& material_extensions();

}  // namespace prism::render::gltf
