// Image decoding limits and container checks (texture.cpp): every refusal
// names the limit actually exceeded, and PNG / JPEG lengths are checked
// against the bytes present before stb_image allocates anything.
#include <doctest/doctest.h>

#include <climits>
#include <string>

#include "renderer/scene/texture.h"
#include "common/error.h"

using namespace prism;
using namespace prism::render;

namespace {

std::string be32(uint32_t v) {
  return {char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
}

// Chunk with a zero CRC (stb_image does not check CRCs).
std::string png_chunk(const std::string& type, const std::string& data, uint32_t declared) {
  return be32(declared) + type + data + be32(0);
}

std::string png(uint32_t w, uint32_t h, uint32_t idat_declared = 0, size_t idat_bytes = 8) {
  const std::string ihdr = be32(w) + be32(h) + std::string("\x08\x02\x00\x00\x00", 5);
  const std::string idat(idat_bytes, '\0');
  return std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", ihdr, 13) +
         png_chunk("IDAT", idat, idat_declared ? idat_declared : uint32_t(idat_bytes)) + png_chunk("IEND", "", 0);
}

std::string decode_error(const std::string& bytes, size_t size = 0) {
  try {
    decode_image(reinterpret_cast<const unsigned char*>(bytes.data()), size ? size : bytes.size(), "img", nullptr);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string structure_error(const std::string& bytes) {
  try {
    check_image_structure(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), "img");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("image limits: each message names the limit exceeded") {
  CHECK(decode_error(png(20000, 100)) ==
        "img: image of 20000x100 texels: width 20000 exceeds the limit of 16384 texels per side");
  CHECK(decode_error(png(100, 20000)) ==
        "img: image of 100x20000 texels: height 20000 exceeds the limit of 16384 texels per side");
  CHECK(decode_error(png(16000, 16000)) ==
        "img: image of 16000x16000 texels: 256000000 texels exceed the limit of 134217728 texels per image");
  // The byte limit is checked before anything is read.
  const std::string tiny = png(4, 4);
  CHECK(decode_error(tiny, size_t(INT_MAX) + 1) ==
        "img: image data of 2147483648 bytes exceeds the limit of 2147483647 bytes");
}

TEST_CASE("PNG chunk lengths are checked against the bytes present") {
  CHECK(structure_error(png(4, 4)) == "");
  CHECK(structure_error(png(4, 4, 0x7A778018u)) ==
        "img: PNG chunk 'IDAT' at byte 33 declares 2054651928 bytes of data but only 20 bytes follow (truncated or "
        "corrupted file)");
  // The same error comes from decode_image (before stb_image allocates the 2 GB).
  CHECK(decode_error(png(4, 4, 0x7A778018u)).find("PNG chunk 'IDAT' at byte 33 declares 2054651928 bytes") == 5);
  // An odd chunk type is shown escaped; a length just past the end is caught.
  std::string odd = png(4, 4);
  odd.replace(33 + 4, 4, std::string("ID\x01T", 4));
  odd.replace(33, 4, be32(uint32_t(odd.size() - 33 - 12 + 1)));
  CHECK(structure_error(odd).find("PNG chunk 'ID\\x01T' at byte 33 declares") != std::string::npos);
  // Fewer than 12 bytes after the last chunk: left to the decoder.
  CHECK(structure_error(png(4, 4).substr(0, 33 + 8)) == "");
}

TEST_CASE("JPEG segment lengths are checked up to the first scan") {
  const std::string sof = std::string("\xff\xc0\x00\x11\x08\x00\x04\x00\x04\x03\x01\x11\x00\x02\x11\x01\x03\x11\x01", 19);
  const std::string soi("\xff\xd8", 2);
  const std::string ok = soi + sof + std::string("\xff\xda\x00\x02", 4) + std::string(100, '\x55') + "\xff\xd9";
  CHECK(structure_error(ok) == "");
  const std::string bad = soi + sof + std::string("\xff\xc4\x40\x00", 4) + std::string(20, '\0') + "\xff\xd9";
  CHECK(structure_error(bad) ==
        "img: JPEG segment 0xFFC4 at byte 21 declares 16384 bytes but only 24 bytes follow (truncated or corrupted "
        "file)");
  const std::string zero = soi + std::string("\xff\xe0\x00\x01", 4) + std::string(20, '\0');
  CHECK(structure_error(zero).find("declares 1 bytes but the length counts its own 2 bytes") != std::string::npos);
  // Entropy-coded data after SOS is not walked (it may hold anything).
  const std::string scan = soi + sof + std::string("\xff\xda\x00\x02", 4) + std::string("\xff\xc4\x7f\xff", 4) + "\xff\xd9";
  CHECK(structure_error(scan) == "");
}
