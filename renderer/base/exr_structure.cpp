#include "renderer/base/exr_structure.h"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"

namespace prism::render {
namespace {

// Little-endian reads from a buffer (OpenEXR is little-endian).
uint64_t le(const std::string& b, size_t at, int bytes) {
  uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = v << 8 | uint8_t(b[at + size_t(i)]);
  return v;
}

// Scanlines per chunk of each compression (OpenEXR's Imf::Compression ids).
int lines_per_chunk(int compression) {
  switch (compression) {
    case 0: case 1: case 2: return 1;  // none, RLE, ZIPS
    case 3: case 5: return 16;         // ZIP, PXR24
    case 4: case 6: case 7: case 8: return 32;  // PIZ, B44, B44A, DWAA
    case 9: return 256;                // DWAB
    default: return 0;                 // unknown: OpenEXR refuses it
  }
}

// The bytes of a value of OpenEXR's fixed-size attribute types (0: sized
// by its content, or a type this check does not know).
int fixed_size(const std::string& type) {
  static const std::pair<const char*, int> sizes[] = {
      {"int", 4},        {"float", 4},     {"double", 8},     {"box2i", 16},      {"box2f", 16},
      {"v2i", 8},        {"v2f", 8},       {"v2d", 16},       {"v3i", 12},        {"v3f", 12},
      {"v3d", 24},       {"m33f", 36},     {"m33d", 72},      {"m44f", 64},       {"m44d", 128},
      {"compression", 1}, {"lineOrder", 1}, {"envmap", 1},    {"deepImageState", 1}, {"chromaticities", 32},
      {"rational", 8},   {"timecode", 8},  {"keycode", 28},   {"tiledesc", 9}};
  for (const auto& [name, bytes] : sizes)
    if (type == name) return bytes;
  return 0;
}

// A name from the file as a message may show it: printable ASCII, at most
// `max` characters.
std::string shown(const std::string& s, size_t max) {
  std::string out;
  for (const char c : s.substr(0, max)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  return s.size() > max ? out + "..." : out;
}

}  // namespace

void check_exr_structure(const std::string& path) {
  std::error_code ec;
  const uint64_t file_size = std::filesystem::file_size(path, ec);
  if (ec) return;  // the reader says why it cannot open it
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return;
  // Headers are small: look at the first 16 MB (a larger header is not
  // checked past that, and OpenEXR still reads it).
  std::string b(size_t(std::min<uint64_t>(file_size, uint64_t(16) << 20)), '\0');
  b.resize(std::fread(b.data(), 1, b.size(), f));
  std::fclose(f);
  if (b.size() < 8 || b.compare(0, 4, "\x76\x2f\x31\x01") != 0) return;
  auto fail = [&](const std::string& what) {
    throw Error(path + ": not a readable OpenEXR file (" + what + "; the file has " + std::to_string(file_size) +
                " bytes)");
  };
  const uint64_t version = le(b, 4, 4);
  const bool tiled = version & 0x200, multipart = version & 0x1000;
  size_t pos = 8;
  // Imf::Header's defaults where the file has no such attribute: a 64 × 64
  // data window, ZIP compression (OpenEXR reads into a default header).
  int64_t y_min = 0, y_max = 63;
  int compression = 3;
  bool has_tiles = false;
  for (int part = 0;; ++part) {
    if (multipart && pos < b.size() && b[pos] == '\0') break;  // the empty header ends the list
    for (;;) {
      if (pos >= b.size()) return;  // past the window: not checked further
      if (b[pos] == '\0') {
        ++pos;
        break;  // end of this header
      }
      const size_t name_end = b.find('\0', pos);
      if (name_end == std::string::npos) return;
      const std::string name = b.substr(pos, name_end - pos);
      const size_t type_end = b.find('\0', name_end + 1);
      if (type_end == std::string::npos || type_end + 5 > b.size()) return;
      const std::string type = b.substr(name_end + 1, type_end - name_end - 1);
      const int64_t size = int32_t(uint32_t(le(b, type_end + 1, 4)));
      pos = type_end + 5;
      if (size < 0 || uint64_t(pos) + uint64_t(size) > file_size)
        fail("header attribute '" + shown(name, 60) + "' (" + shown(type, 20) + ") of " + std::to_string(size) +
             " bytes runs past the end");
      if (type == "chlist") {
        // OpenEXR reads a channel list by its entries (name, 16 bytes of
        // type and sampling) up to the empty name, whatever its size says.
        size_t q = pos;
        while (q < b.size() && b[q] != '\0') {
          q = b.find('\0', q);
          if (q == std::string::npos) return;
          q += 1 + 16;
        }
        if (q >= b.size()) return;
        pos = q + 1;
        continue;
      }
      // OpenEXR reads a value of a fixed-size type by its type, not by the
      // declared size, and would parse what follows from the wrong place
      // (a fuzzed 'float' of 128 bytes became a 2 GB opaque attribute).
      if (const int expected = fixed_size(type); expected > 0 && size != expected)
        fail("header attribute '" + shown(name, 60) + "' (" + shown(type, 20) + ") declares " +
             std::to_string(size) + " bytes, not " + std::to_string(expected));
      if (part == 0 && name == "dataWindow" && type == "box2i" && size == 16 && pos + 16 <= b.size())
        y_min = int32_t(uint32_t(le(b, pos + 4, 4))), y_max = int32_t(uint32_t(le(b, pos + 12, 4)));
      if (part == 0 && name == "compression" && type == "compression" && size == 1 && pos < b.size())
        compression = uint8_t(b[pos]);
      if (name == "tiles") has_tiles = true;
      pos += size_t(size);
    }
    if (!multipart) break;
  }
  // Single-part scanline files: the line offset table and the chunks it
  // points to (4 bytes y, 4 bytes data size, then the data).
  if (multipart || tiled || has_tiles || y_max < y_min) return;
  const int lpc = lines_per_chunk(compression);
  if (lpc == 0) return;
  const uint64_t chunks = uint64_t((y_max - y_min) / lpc + 1);
  if (uint64_t(pos) + 8 * chunks > file_size)
    fail("the line offset table of " + std::to_string(chunks) + " chunks runs past the end");
  for (uint64_t c = 0; c < chunks; ++c) {
    if (pos + 8 * (c + 1) > b.size()) return;
    const uint64_t offset = le(b, pos + size_t(8 * c), 8);
    // Compared without wrapping: a fuzzed offset can be near 2^64.
    if (offset == 0 || file_size < 8 || offset > file_size - 8) continue;  // OpenEXR reconstructs bad offsets
    if (offset > b.size() - 8) continue;
    const int64_t data = int32_t(uint32_t(le(b, size_t(offset) + 4, 4)));
    if (data < 0 || offset + 8 + uint64_t(data) > file_size)
      fail("chunk " + std::to_string(c) + " declares " + std::to_string(data) + " bytes of pixel data past the end");
  }
}

}  // namespace prism::render
