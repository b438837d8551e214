#pragma once
// Images and textures. Images are decoded once to linear float RGBA (colour
// textures through the scene space's transfer function, data textures such as
// normal or metal-roughness maps as they are), so filtering happens in linear
// RGB. Textures add a glTF sampler (wrap modes, nearest / bilinear) and the
// KHR_texture_transform of the material slot that uses them.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "renderer/math.h"

namespace prism {
struct RgbSpace;
}

namespace prism::render {

enum class Wrap : uint8_t { Repeat, Clamp, Mirror };

struct Image {
  int width = 0, height = 0;
  std::vector<Vec4f> texels;  // row-major, row 0 = top of the image (glTF UV origin)
};

// Limits on what a scene may ask us to decode (checked before decoding).
constexpr int kMaxImageSide = 16384;
constexpr uint64_t kMaxImageTexels = uint64_t(1) << 27;

// Decodes PNG / JPEG / ... bytes with stb_image after checking the header's
// dimensions against the limits. Colour channels are decoded with the
// transfer function of `space` (nullptr: data texture, kept as is); alpha is
// always linear.
// Throws prism::Error("<what>: ...").
Image decode_image(const unsigned char* bytes, size_t size, const std::string& what,
                   const RgbSpace* space);

struct TextureTransform {
  // uv' = M * (u, v, 1), M = T * R * S as KHR_texture_transform defines.
  float m[6] = {1, 0, 0, 0, 1, 0};  // rows: (m0 m1 m2), (m3 m4 m5)
  bool identity = true;
  Vec2f apply(Vec2f uv) const {
    if (identity) return uv;
    return {m[0] * uv.x + m[1] * uv.y + m[2], m[3] * uv.x + m[4] * uv.y + m[5]};
  }
};

struct TextureSlot {
  int image = -1;  // into Scene::images; -1: no texture
  int texcoord = 0;
  Wrap wrap_s = Wrap::Repeat, wrap_t = Wrap::Repeat;
  bool nearest = false;
  TextureTransform transform;
  bool valid() const { return image >= 0; }
};

// Samples an image at uv with the slot's sampler settings (no mip-mapping:
// pixel-footprint filtering comes from supersampling).
Vec4f sample_texture(const Image& image, const TextureSlot& slot, Vec2f uv);

}  // namespace prism::render
