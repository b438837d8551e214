#pragma once
// Textures, samplers and images: a material's textureInfo becomes a
// TextureSlot (image, UV set, wrap and filter, KHR_texture_transform); the
// image source is chosen among the texture's own `source` and its
// extensions (EXT_texture_webp is decoded; KHR_texture_basisu has no
// decoder here, so its fallback `source` is used). Images are decoded once
// per (image, colour/data) use, all in parallel at the end.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "renderer/gltf/document.h"
#include "renderer/scene/scene.h"

namespace prism {
struct RgbSpace;
}

namespace prism::render::gltf {

class TextureReader {
 public:
  // colour_space: the transfer function of colour textures (sRGB for glTF).
  TextureReader(Document& doc, Scene& scene, const RgbSpace* colour_space)
      : doc_(doc), scene_(scene), space_(colour_space) {}

  // info: a textureInfo object; what: "material 2 baseColorTexture".
  // An absent texture gives an invalid slot.
  TextureSlot slot(const Json& info, const std::string& what, bool colour);
  // Decodes every image slot() referenced; the first failure in image order
  // is reported, so the message does not depend on scheduling.
  void decode_all();

 private:
  int image(int index, bool colour, const std::string& what);
  Document& doc_;
  Scene& scene_;
  const RgbSpace* space_;
  std::map<std::pair<int, bool>, int> images_;  // (glTF image, colour) -> Scene image
  struct Pending {
    std::vector<uint8_t> owned;  // file / data URI bytes
    Bytes bytes;                 // owned, or a bufferView's
    std::string what;
    bool colour = false;
  };
  std::vector<Pending> pending_;  // in Scene::images order
};

}  // namespace prism::render::gltf
