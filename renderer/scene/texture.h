#pragma once
// Images and textures. Images are decoded once and kept as the file's own
// 8- or 16-bit RGBA codes, with a per-image table from code to linear value
// (colour textures through the scene space's transfer function, data
// textures such as normal or metal-roughness maps as they are), so a fetch
// yields linear values and filtering happens in linear RGB. Textures add a glTF sampler (wrap modes, nearest / bilinear) and the
// KHR_texture_transform of the material slot that uses them.
#include <climits>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "renderer/base/math.h"

namespace prism {
struct RgbSpace;
}

namespace prism::render {

enum class Wrap : uint8_t { Repeat, Clamp, Mirror };

// A decoded image, stored compactly as the file's own 8- or 16-bit RGBA
// codes plus per-image lookup tables from code to linear value (colour
// channels through the scene space's transfer function, alpha and data
// textures as they are). A texel fetch is one table lookup per channel, so
// the linear values are exactly those of decoding to float once, at a
// quarter (8-bit) or half (16-bit) of the memory and cache footprint.
struct Image {
  int width = 0, height = 0;
  int bits = 8;                  // 8 or 16 bits per channel
  std::vector<uint8_t> codes8;   // 4 per texel when bits == 8; row 0 = top (glTF UV origin)
  std::vector<uint16_t> codes16; // 4 per texel when bits == 16
  std::vector<float> lut_rgb;    // code -> linear value of R, G, B (2^bits entries)
  std::vector<float> lut_alpha;  // code -> alpha (code / (2^bits - 1))

  Vec4f texel(size_t x, size_t y) const {
    const size_t i = 4 * (y * size_t(width) + x);
    if (bits == 8) {
      const uint8_t* p = &codes8[i];
      return {lut_rgb[p[0]], lut_rgb[p[1]], lut_rgb[p[2]], lut_alpha[p[3]]};
    }
    const uint16_t* p = &codes16[i];
    return {lut_rgb[p[0]], lut_rgb[p[1]], lut_rgb[p[2]], lut_alpha[p[3]]};
  }
  // Bytes held by the texel codes (what "decoded texture size" counts).
  size_t texel_bytes() const { return codes8.size() + codes16.size() * sizeof(uint16_t); }
  size_t bytes() const { return texel_bytes() + (lut_rgb.size() + lut_alpha.size()) * sizeof(float); }
};

// Limits on what a scene may ask us to decode (checked before decoding).
constexpr int kMaxImageSide = 16384;
constexpr uint64_t kMaxImageTexels = uint64_t(1) << 27;
constexpr size_t kMaxImageBytes = size_t(INT_MAX);  // encoded bytes (stb_image takes an int)

// Walks the container structure of PNG (chunk list) and JPEG (marker
// segments up to the first scan) and throws "<what>: ..." if a declared
// length runs past the bytes present: stb_image allocates a PNG chunk's
// declared length before reading it (2 GB for a hostile IDAT). Other
// formats pass through unchecked.
void check_image_structure(const unsigned char* bytes, size_t size, const std::string& what);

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
  // The extension's own values (animation pointers set one and rebuild M).
  float offset[2] = {0, 0}, scale[2] = {1, 1};
  double rotation = 0;
  // M from offset, rotation and scale (R = [cos sin; -sin cos]).
  void rebuild() {
    const float c = float(std::cos(rotation)), s = float(std::sin(rotation));
    m[0] = c * scale[0], m[1] = s * scale[1], m[2] = offset[0];
    m[3] = -s * scale[0], m[4] = c * scale[1], m[5] = offset[1];
    identity = false;
  }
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

// The texels and weights of one lookup: the same for every image of the
// same size sampled with the same sampler settings and transform at the
// same uv, which is the common case for the textures of one material
// (base colour, metal-roughness, normal, emissive), so a shading point
// computes it once and fetches from each image.
struct TexelFootprint {
  int xa = 0, xb = 0, ya = 0, yb = 0;  // bilinear corners (nearest: xa, ya only)
  float tx = 0, ty = 0;
  bool nearest = false;
};
TexelFootprint texel_footprint(int width, int height, const TextureSlot& slot, Vec2f uv);
Vec4f sample_footprint(const Image& image, const TexelFootprint& f);

// Asks the memory system for the texels of a footprint ahead of their use.
inline void prefetch_footprint(const Image& im, const TexelFootprint& f) {
  const size_t w = size_t(im.width);
  const size_t a = 4 * (size_t(f.ya) * w + size_t(f.xa));
  const size_t b = f.nearest ? a : 4 * (size_t(f.yb) * w + size_t(f.xb));
  if (im.bits == 8) {
    __builtin_prefetch(im.codes8.data() + a);
    if (!f.nearest) __builtin_prefetch(im.codes8.data() + b);
  } else {
    __builtin_prefetch(im.codes16.data() + a);
    if (!f.nearest) __builtin_prefetch(im.codes16.data() + b);
  }
}

// Per-shading-point memo of the last footprint: sample() equals
// sample_texture() exactly.
class TextureLookup {
 public:
  TextureLookup() {}
  Vec4f sample(const Image& image, const TextureSlot& slot, Vec2f uv) {
    update(image, slot, uv);
    return sample_footprint(image, fp_);
  }
  // Prefetches the texels a sample() with the same arguments reads (the
  // rows of the bilinear corners), so that the cache misses of the
  // textures of one point overlap instead of following each other.
  void prefetch(const Image& image, const TextureSlot& slot, Vec2f uv) {
    update(image, slot, uv);
    prefetch_footprint(image, fp_);
  }

 private:
  // Out of line: shade() looks up to four textures of a point, and an
  // inlined memo test with its slot copy at each was ~1 KB of hot code.
  [[gnu::noinline]] void update(const Image& image, const TextureSlot& slot, Vec2f uv);
  static bool same_settings(const TextureSlot& a, const TextureSlot& b);
  // Only the flag is initialised: the rest is written before it is read
  // (valid_ guards it), and zero-initialising the ~88-byte memo compiled to
  // a `rep stos` at every shading point.
  bool valid_ = false;
  int w_, h_;
  union {
    Vec2f uv_;
  };
  union {
    TextureSlot slot_;
  };
  union {
    TexelFootprint fp_;
  };
};

}  // namespace prism::render
