// Image decoding (stb_image) and texture sampling.
#include "renderer/texture.h"

#include <stb_image.h>

#include <climits>
#include <cmath>

#include "uplift/error.h"
#include "uplift/rgb_space.h"

namespace prism::render {

Image decode_image(const unsigned char* bytes, size_t size, const std::string& what,
                   const RgbSpace* space) {
  if (size == 0) throw Error(what + ": empty image data");
  if (size > size_t(INT_MAX)) throw Error(what + ": image data larger than 2 GiB");
  int w = 0, h = 0, comp = 0;
  // Check the header before decoding: a hostile file may declare a
  // 65535 x 65535 image in a few bytes.
  if (!stbi_info_from_memory(bytes, int(size), &w, &h, &comp))
    throw Error(what + ": not a decodable image (" + stbi_failure_reason() + ")");
  if (w <= 0 || h <= 0 || w > kMaxImageSide || h > kMaxImageSide ||
      uint64_t(w) * uint64_t(h) > kMaxImageTexels)
    throw Error(what + ": image of " + std::to_string(w) + "x" + std::to_string(h) +
                " texels exceeds the limit of " + std::to_string(kMaxImageSide) + " per side");
  const bool sixteen = stbi_is_16_bit_from_memory(bytes, int(size));
  Image img;
  img.width = w, img.height = h;
  img.bits = sixteen ? 16 : 8;
  // A lookup table per 8/16-bit code: decoding is exact and cheap.
  const int levels = sixteen ? 65536 : 256;
  img.lut_rgb.resize(size_t(levels));
  img.lut_alpha.resize(size_t(levels));
  for (int i = 0; i < levels; ++i) {
    const double v = double(i) / double(levels - 1);
    img.lut_alpha[size_t(i)] = float(v);
    img.lut_rgb[size_t(i)] = float(space ? space->decode(v) : v);
  }
  int cw = 0, ch = 0, cc = 0;
  const size_t n = size_t(w) * size_t(h) * 4;
  auto take = [&](auto* px, auto& codes) {
    if (!px) throw Error(what + ": cannot decode image (" + stbi_failure_reason() + ")");
    if (cw != w || ch != h) {
      stbi_image_free(px);
      throw Error(what + ": image size changed while decoding");
    }
    codes.assign(px, px + n);
    stbi_image_free(px);
  };
  if (sixteen)
    take(stbi_load_16_from_memory(bytes, int(size), &cw, &ch, &cc, 4), img.codes16);
  else
    take(stbi_load_from_memory(bytes, int(size), &cw, &ch, &cc, 4), img.codes8);
  return img;
}

namespace {

// Wraps integer texel coordinate i into [0, n).
inline int wrap_index(int i, int n, Wrap mode) {
  if (unsigned(i) < unsigned(n)) return i;  // the common case, for every mode
  switch (mode) {
    case Wrap::Clamp:
      return std::clamp(i, 0, n - 1);
    case Wrap::Mirror: {
      const int period = 2 * n;
      int k = i % period;
      if (k < 0) k += period;
      return k < n ? k : period - 1 - k;
    }
    case Wrap::Repeat:
    default: {
      int k = i % n;
      return k < 0 ? k + n : k;
    }
  }
}

inline Vec4f texel(const Image& im, int x, int y) { return im.texel(size_t(x), size_t(y)); }

inline Vec4f lerp4(const Vec4f& a, const Vec4f& b, float t) {
  return {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t,
          a.w + (b.w - a.w) * t};
}

}  // namespace

TexelFootprint texel_footprint(int width, int height, const TextureSlot& slot, Vec2f uv0) {
  const Vec2f uv = slot.transform.apply(uv0);
  // Texel centres sit at (i + 0.5) / n; guard huge or NaN coordinates.
  float fx = uv.x * float(width) - 0.5f, fy = uv.y * float(height) - 0.5f;
  if (!std::isfinite(fx) || !std::isfinite(fy) || std::abs(fx) > 1e8f || std::abs(fy) > 1e8f)
    fx = fy = 0;
  TexelFootprint f;
  f.nearest = slot.nearest;
  if (slot.nearest) {
    f.xa = wrap_index(int(std::floor(fx + 0.5f)), width, slot.wrap_s);
    f.ya = wrap_index(int(std::floor(fy + 0.5f)), height, slot.wrap_t);
    return f;
  }
  const float x0f = std::floor(fx), y0f = std::floor(fy);
  f.tx = fx - x0f, f.ty = fy - y0f;
  const int x0 = int(x0f), y0 = int(y0f);
  f.xa = wrap_index(x0, width, slot.wrap_s), f.xb = wrap_index(x0 + 1, width, slot.wrap_s);
  f.ya = wrap_index(y0, height, slot.wrap_t), f.yb = wrap_index(y0 + 1, height, slot.wrap_t);
  return f;
}

Vec4f sample_footprint(const Image& im, const TexelFootprint& f) {
  if (f.nearest) return texel(im, f.xa, f.ya);
  return lerp4(lerp4(texel(im, f.xa, f.ya), texel(im, f.xb, f.ya), f.tx),
               lerp4(texel(im, f.xa, f.yb), texel(im, f.xb, f.yb), f.tx), f.ty);
}

Vec4f sample_texture(const Image& im, const TextureSlot& slot, Vec2f uv) {
  return sample_footprint(im, texel_footprint(im.width, im.height, slot, uv));
}

}  // namespace prism::render
