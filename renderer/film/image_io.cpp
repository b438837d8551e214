#include "renderer/film/image_io.h"

#include <Imath/half.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStdIO.h>
#include <ImfThreading.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <thread>

#include "common/error.h"
#include "uplift/spectra_csv.h"

namespace prism::render {

Chromaticities srgb_chromaticities() { return {{0.64f, 0.33f}, {0.30f, 0.60f}, {0.15f, 0.06f}, {0.3127f, 0.3290f}}; }
Chromaticities wrgb_chromaticities() {
  return {{0.7347f, 0.2653f}, {0.1152f, 0.8264f}, {0.1566f, 0.0177f}, {0.3457f, 0.3585f}};
}
Chromaticities xyz_chromaticities() { return {{1, 0}, {0, 1}, {0, 0}, {1.0f / 3, 1.0f / 3}}; }

void enable_exr_threads() {
  static std::once_flag once;
  std::call_once(once, [] { Imf::setGlobalThreadCount(int(std::max(1u, std::thread::hardware_concurrency()))); });
}

std::string encode_exr(int width, int height, const std::vector<float>& rgb, const Chromaticities& c, bool half,
                       int spp) {
  enable_exr_threads();
  Imf::Header header(width, height);
  const Imf::PixelType type = half ? Imf::HALF : Imf::FLOAT;
  header.channels().insert("R", Imf::Channel(type));
  header.channels().insert("G", Imf::Channel(type));
  header.channels().insert("B", Imf::Channel(type));
  header.compression() = Imf::ZIP_COMPRESSION;
  if (spp > 0) header.insert(kSppAttribute, Imf::IntAttribute(spp));
  Imf::addChromaticities(header, Imf::Chromaticities(Imath::V2f(c.red[0], c.red[1]), Imath::V2f(c.green[0], c.green[1]),
                                                     Imath::V2f(c.blue[0], c.blue[1]),
                                                     Imath::V2f(c.white[0], c.white[1])));
  // Half overflows above 65504: clamp instead of writing Inf.
  std::vector<float> data(rgb);
  for (float& v : data) {
    if (!std::isfinite(v)) v = 0;
    if (half) v = std::clamp(v, -65504.0f, 65504.0f);
  }
  // The frame buffer's pixel type must match the file's.
  std::vector<Imath::half> halves;
  if (half) halves.assign(data.begin(), data.end());
  const size_t elem = half ? sizeof(Imath::half) : sizeof(float);
  const size_t xs = 3 * elem, ys = xs * size_t(width);
  char* base = half ? reinterpret_cast<char*>(halves.data()) : reinterpret_cast<char*>(data.data());
  Imf::FrameBuffer fb;
  fb.insert("R", Imf::Slice(type, base, xs, ys));
  fb.insert("G", Imf::Slice(type, base + elem, xs, ys));
  fb.insert("B", Imf::Slice(type, base + 2 * elem, xs, ys));
  Imf::StdOSStream stream;
  {
    Imf::OutputFile file(stream, header);
    file.setFrameBuffer(fb);
    file.writePixels(height);
  }
  return stream.str();
}

void write_exr(const std::string& path, int width, int height, const std::vector<float>& rgb, const Chromaticities& c,
               bool half, int spp) {
  std::string bytes;
  try {
    bytes = encode_exr(width, height, rgb, c, half, spp);
  } catch (const std::exception& e) {
    throw Error(path + ": cannot encode OpenEXR (" + e.what() + ")");
  }
  write_file_atomically(path, bytes);
}

double srgb_encode(double v) {
  v = std::clamp(v, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

namespace {

void put_u32(std::string& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out += char((v >> shift) & 0xff);
}

void put_chunk(std::string& out, const char type[4], const unsigned char* data, size_t size) {
  put_u32(out, uint32_t(size));
  const size_t start = out.size();
  out.append(type, 4);
  if (size) out.append(reinterpret_cast<const char*>(data), size);
  put_u32(out, uint32_t(crc32(0, reinterpret_cast<const Bytef*>(out.data() + start), uInt(size + 4))));
}

// An 8-bit RGB PNG: every row with the "Up" filter and zlib's fastest level.
// A rendered preview is noise at the pixel level, where adaptive filters and
// higher levels gain a few percent of size at several times the time (stb's
// encoder took 4x longer for a 25% larger file at 1920x1080).
std::string png_bytes(const std::string& path, int width, int height, const std::vector<unsigned char>& px,
                      int channels = 3) {
  const size_t stride = size_t(width) * size_t(channels);
  std::vector<unsigned char> filtered(size_t(height) * (stride + 1));
  for (size_t y = 0; y < size_t(height); ++y) {
    unsigned char* out = &filtered[y * (stride + 1)];
    const unsigned char* row = &px[y * stride];
    // The row above by its own pointer: row[i - stride] adds a wrapped
    // size_t to the pointer (undefined; clang's UBSan stops there).
    const unsigned char* above = y ? &px[(y - 1) * stride] : nullptr;
    out[0] = 2;  // Up
    for (size_t i = 0; i < stride; ++i) out[1 + i] = static_cast<unsigned char>(row[i] - (above ? above[i] : 0));
  }
  uLongf size = compressBound(uLong(filtered.size()));
  std::vector<unsigned char> z(size);
  if (compress2(z.data(), &size, filtered.data(), uLong(filtered.size()), Z_BEST_SPEED) != Z_OK)
    throw Error(path + ": cannot encode PNG");
  std::string bytes("\x89PNG\r\n\x1a\n", 8);
  unsigned char ihdr[13] = {};
  for (int k = 0; k < 4; ++k) ihdr[k] = (uint32_t(width) >> (24 - 8 * k)) & 0xff, ihdr[4 + k] = (uint32_t(height) >> (24 - 8 * k)) & 0xff;
  ihdr[8] = 8;   // bits per channel
  ihdr[9] = channels == 4 ? 6 : 2;  // RGBA : RGB
  put_chunk(bytes, "IHDR", ihdr, sizeof ihdr);
  put_chunk(bytes, "IDAT", z.data(), size);
  put_chunk(bytes, "IEND", nullptr, 0);
  return bytes;
}

}  // namespace

std::string encode_png(const std::string& path, int width, int height, const std::vector<float>& rgb, float exposure,
                       double (*encode)(double)) {
  const float scale = std::exp2(exposure);
  std::vector<unsigned char> px(rgb.size());
  for (size_t i = 0; i < rgb.size(); ++i) {
    float v = rgb[i] * scale;
    if (!std::isfinite(v)) v = 0;
    px[i] = static_cast<unsigned char>(std::lround(255.0 * encode(std::clamp(double(v), 0.0, 1.0))));
  }
  return png_bytes(path, width, height, px);
}

std::string encode_png_rgba(const std::string& path, int width, int height, const std::vector<float>& rgb,
                            const std::vector<float>& alpha, double (*encode)(double)) {
  const size_t n = size_t(width) * size_t(height);
  std::vector<unsigned char> px(n * 4);
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      const float v = rgb[3 * i + size_t(k)];
      px[4 * i + size_t(k)] =
          static_cast<unsigned char>(std::lround(255.0 * encode(std::isfinite(v) ? std::clamp(double(v), 0.0, 1.0) : 0.0)));
    }
    const float a = alpha[i];
    px[4 * i + 3] = static_cast<unsigned char>(std::lround(255.0 * (std::isfinite(a) ? std::clamp(double(a), 0.0, 1.0) : 0.0)));
  }
  return png_bytes(path, width, height, px, 4);
}

void write_png(const std::string& path, int width, int height, const std::vector<float>& rgb, float exposure,
               double (*encode)(double)) {
  write_file_atomically(path, encode_png(path, width, height, rgb, exposure, encode));
}

}  // namespace prism::render
