#pragma once
// The binary container shared by every cube file (README "Cube files"):
//
//   offset size  field
//   0      8     magic "PRISMCUB"
//   8      4     u32 format version (kCubeFormatVersion)
//   12     1     u8 model (1 sigmoid, 2 moment)
//   13     1     u8 RGB space (0 sRGB, 1 wRGB)
//   14     2     u16 reserved, 0
//   16     4     u32 resolution (lattice points per axis, 2..256)
//   20     8     f64 max ΔE of moment storage (0 for sigmoid)
//   28     4     u32 n, then n bytes: fitting illuminant name (n <= 4096)
//   ..     4     u32 m, then m bytes: fit settings, "key=value;..." (m <= 65536)
//   ..     8     u64 P, then P bytes: the model's payload
//   ..     8     u64 XXH64 (seed 0) of every byte before it
//
// All integers and floats little-endian. Decoding checks every length
// against the bytes actually present before allocating or reading.
#include <cstdint>
#include <string>

#include "uplift/rgb_space.h"

namespace prism {

// 2: moment cubes store their seeds; 3: moment cubes may refine crowded
// voxels (uplift/MOMENT_CUBE.md); 4: moment cubes may hold a learned basis
// and basis representations (the learned fill). Versions 2 and 3 still load.
constexpr uint32_t kCubeFormatVersion = 4;
constexpr uint32_t kOldestCubeFormatVersion = 2;
enum class CubeModel : uint8_t { Sigmoid = 1, Moment = 2 };
const char* model_name(CubeModel m);

struct CubeHeader {
  CubeModel model = CubeModel::Sigmoid;
  RgbSpaceId space = RgbSpaceId::SRGB;
  int res = 0;
  double max_delta_e = 0;
  std::string illuminant;
  std::string settings;
};

// Issue 34: the observer a cube was fitted for, recorded in its settings as
// "observer=NAME" (no format change; absent, as in every older cube and the
// built-in ones: "cie1931-2").
std::string cube_observer(const CubeHeader& header);

struct DecodedCube {
  CubeHeader header;
  std::string payload;
  uint32_t version = kCubeFormatVersion;
  uint64_t stored_checksum = 0, computed_checksum = 0;
  bool checksum_ok() const { return stored_checksum == computed_checksum; }
};

// `version` other than the current one only for tests of older files.
std::string encode_cube(const CubeHeader& header, const std::string& payload,
                        uint32_t version = kCubeFormatVersion);
// Throws prism::Error "<source>: <reason>" for a truncated file, a wrong
// magic or version, bad header fields, or (when verify_checksum) a checksum
// mismatch.
DecodedCube decode_cube(const std::string& bytes, const std::string& source,
                        bool verify_checksum = true);

// Bounds-checked little-endian reading of a payload.
class ByteReader {
 public:
  ByteReader(const std::string& bytes, std::string source) : b_(bytes), source_(std::move(source)) {}
  uint8_t u8();
  // The next byte without consuming it (require(1) first).
  uint8_t peek_u8() const;
  uint32_t u32();
  int32_t i32() { return static_cast<int32_t>(u32()); }
  uint64_t u64();
  float f32();
  double f64();
  std::string bytes(size_t n);
  size_t remaining() const { return b_.size() - pos_; }
  // Throws unless at least n more bytes exist (check before allocating).
  void require(size_t n, const char* what) const;
  [[noreturn]] void fail(const std::string& why) const;

 private:
  const std::string& b_;
  std::string source_;
  size_t pos_ = 0;
};

class ByteWriter {
 public:
  void u8(uint8_t v) { s_.push_back(static_cast<char>(v)); }
  void u32(uint32_t v);
  void i32(int32_t v) { u32(static_cast<uint32_t>(v)); }
  void u64(uint64_t v);
  void f32(float v);
  void f64(double v);
  void bytes(const std::string& v) { s_ += v; }
  const std::string& str() const { return s_; }
  std::string& str() { return s_; }

 private:
  std::string s_;
};

}  // namespace prism
