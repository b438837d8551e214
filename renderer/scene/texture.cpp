// Image decoding (stb_image) and texture sampling.
#include "renderer/scene/texture.h"

#include <webp/decode.h>

#include <stb_image.h>

#include <cctype>
#include <climits>
#include <cmath>
#include <cstring>

#include "common/error.h"
#include "common/hot_text.h"
#include "uplift/rgb_space.h"

namespace prism::render {

namespace {

std::string chunk_name(const unsigned char* t) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const unsigned char c = t[i];
    if (std::isalnum(c)) {
      s += char(c);
    } else {
      static const char* hex = "0123456789abcdef";
      s += "\\x";
      s += hex[c >> 4];
      s += hex[c & 15];
    }
  }
  return s;
}

}  // namespace

void check_image_structure(const unsigned char* bytes, size_t size, const std::string& what) {
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size >= 8 && std::memcmp(bytes, kPng, 8) == 0) {
    // length (4, big-endian) + type (4) + data + CRC (4), until IEND.
    size_t at = 8;
    while (size - at >= 12) {
      const unsigned char* c = bytes + at;
      const uint32_t len = uint32_t(c[0]) << 24 | uint32_t(c[1]) << 16 | uint32_t(c[2]) << 8 | uint32_t(c[3]);
      const size_t remain = size - at - 12;
      if (len > remain)
        throw Error(what + ": PNG chunk '" + chunk_name(c + 4) + "' at byte " + std::to_string(at) + " declares " +
                    std::to_string(len) + " bytes of data but only " + std::to_string(remain) +
                    " bytes follow (truncated or corrupted file)");
      if (std::memcmp(c + 4, "IEND", 4) == 0) break;
      at += 12 + size_t(len);
    }
    return;
  }
  if (size >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF) {
    // JPEG: marker segments FF xx + length (2, big-endian, counting itself)
    // up to the first scan; entropy-coded data follows SOS. Anything this
    // walk does not understand is left to the decoder.
    size_t at = 2;
    while (at + 2 <= size && bytes[at] == 0xFF) {
      const unsigned char m = bytes[at + 1];
      if (m == 0xFF) {  // fill byte
        ++at;
        continue;
      }
      if (m == 0xD9) break;  // EOI
      if (m == 0x01 || (m >= 0xD0 && m <= 0xD8)) {  // no length field
        at += 2;
        continue;
      }
      if (at + 4 > size) break;
      const size_t len = size_t(bytes[at + 2]) << 8 | size_t(bytes[at + 3]);
      const size_t remain = size - at - 2;
      if (len < 2 || len > remain) {
        static const char* hex = "0123456789ABCDEF";
        const std::string marker = std::string("0xFF") + hex[m >> 4] + hex[m & 15];
        throw Error(what + ": JPEG segment " + marker + " at byte " + std::to_string(at) + " declares " +
                    std::to_string(len) + " bytes but " +
                    (len < 2 ? std::string("the length counts its own 2 bytes")
                             : "only " + std::to_string(remain) + " bytes follow (truncated or corrupted file)"));
      }
      if (m == 0xDA) break;  // SOS: scan data follows
      at += 2 + len;
    }
  }
}

namespace {

// The limits every decoder checks from the header, before decoding.
void check_dimensions(int w, int h, const std::string& what) {
  const std::string dims = std::to_string(w) + "x" + std::to_string(h);
  if (w <= 0 || h <= 0) throw Error(what + ": image header declares " + dims + " texels");
  if (w > kMaxImageSide)
    throw Error(what + ": image of " + dims + " texels: width " + std::to_string(w) + " exceeds the limit of " +
                std::to_string(kMaxImageSide) + " texels per side");
  if (h > kMaxImageSide)
    throw Error(what + ": image of " + dims + " texels: height " + std::to_string(h) + " exceeds the limit of " +
                std::to_string(kMaxImageSide) + " texels per side");
  if (uint64_t(w) * uint64_t(h) > kMaxImageTexels)
    throw Error(what + ": image of " + dims + " texels: " + std::to_string(uint64_t(w) * uint64_t(h)) +
                " texels exceed the limit of " + std::to_string(kMaxImageTexels) + " texels per image");
}

void fill_luts(Image& img, const RgbSpace* space) {
  // A lookup table per 8/16-bit code: decoding is exact and cheap.
  const int levels = img.bits == 16 ? 65536 : 256;
  img.lut_rgb.resize(size_t(levels));
  img.lut_alpha.resize(size_t(levels));
  for (int i = 0; i < levels; ++i) {
    const double v = double(i) / double(levels - 1);
    img.lut_alpha[size_t(i)] = float(v);
    img.lut_rgb[size_t(i)] = float(space ? space->decode(v) : v);
  }
}

bool is_webp(const unsigned char* b, size_t size) {
  return size >= 12 && std::memcmp(b, "RIFF", 4) == 0 && std::memcmp(b + 8, "WEBP", 4) == 0;
}

// EXT_texture_webp images through libwebp: the RIFF header's dimensions
// are checked before the decoder allocates anything.
Image decode_webp(const unsigned char* bytes, size_t size, const std::string& what, const RgbSpace* space) {
  WebPBitstreamFeatures f;
  const VP8StatusCode rc = WebPGetFeatures(bytes, size, &f);
  if (rc != VP8_STATUS_OK)
    throw Error(what + ": not a decodable WebP image (header status " + std::to_string(int(rc)) + ")");
  check_dimensions(f.width, f.height, what);
  Image img;
  img.width = f.width, img.height = f.height;
  img.bits = 8;
  fill_luts(img, space);
  img.codes8.resize(size_t(f.width) * size_t(f.height) * 4);
  if (!WebPDecodeRGBAInto(bytes, size, img.codes8.data(), img.codes8.size(), f.width * 4))
    throw Error(what + ": cannot decode WebP image of " + std::to_string(f.width) + "x" + std::to_string(f.height) +
                " texels (truncated or corrupt)");
  return img;
}

}  // namespace

Image decode_image(const unsigned char* bytes, size_t size, const std::string& what,
                   const RgbSpace* space) {
  if (size == 0) throw Error(what + ": empty image data");
  if (size > kMaxImageBytes)
    throw Error(what + ": image data of " + std::to_string(size) + " bytes exceeds the limit of " +
                std::to_string(kMaxImageBytes) + " bytes");
  if (is_webp(bytes, size)) return decode_webp(bytes, size, what, space);
  int w = 0, h = 0, comp = 0;
  // Check the header before decoding: a hostile file may declare a
  // 65535 x 65535 image in a few bytes.
  if (!stbi_info_from_memory(bytes, int(size), &w, &h, &comp))
    throw Error(what + ": not a decodable image: neither PNG, JPEG nor WebP (stb_image: " +
                std::string(stbi_failure_reason()) + ")");
  check_dimensions(w, h, what);
  // stb_image allocates what a PNG chunk declares before reading it.
  check_image_structure(bytes, size, what);
  const bool sixteen = stbi_is_16_bit_from_memory(bytes, int(size));
  Image img;
  img.width = w, img.height = h;
  img.bits = sixteen ? 16 : 8;
  fill_luts(img, space);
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

PRISM_HOT TexelFootprint texel_footprint(int width, int height, const TextureSlot& slot, Vec2f uv0) {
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

PRISM_HOT Vec4f sample_footprint(const Image& im, const TexelFootprint& f) {
  if (f.nearest) return texel(im, f.xa, f.ya);
  return lerp4(lerp4(texel(im, f.xa, f.ya), texel(im, f.xb, f.ya), f.tx),
               lerp4(texel(im, f.xa, f.yb), texel(im, f.xb, f.yb), f.tx), f.ty);
}

Vec4f sample_texture(const Image& im, const TextureSlot& slot, Vec2f uv) {
  return sample_footprint(im, texel_footprint(im.width, im.height, slot, uv));
}

PRISM_HOT void TextureLookup::update(const Image& image, const TextureSlot& slot, Vec2f uv) {
  if (!valid_ || image.width != w_ || image.height != h_ || uv.x != uv_.x || uv.y != uv_.y ||
      !same_settings(slot, slot_)) {
    fp_ = texel_footprint(image.width, image.height, slot, uv);
    w_ = image.width, h_ = image.height, uv_ = uv, slot_ = slot, valid_ = true;
  }
}

bool TextureLookup::same_settings(const TextureSlot& a, const TextureSlot& b) {
  if (a.wrap_s != b.wrap_s || a.wrap_t != b.wrap_t || a.nearest != b.nearest) return false;
  if (a.transform.identity && b.transform.identity) return true;
  if (a.transform.identity != b.transform.identity) return false;
  for (int i = 0; i < 6; ++i)
    if (a.transform.m[i] != b.transform.m[i]) return false;
  return true;
}

}  // namespace prism::render
