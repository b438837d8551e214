#include "uplift/cube_file.h"

#include <algorithm>
#include <cstring>
#include <xxhash.h>

#include "common/error.h"

namespace prism {
namespace {
constexpr char kMagic[8] = {'P', 'R', 'I', 'S', 'M', 'C', 'U', 'B'};
}

const char* model_name(CubeModel m) {
  switch (m) {
    case CubeModel::Sigmoid: return "sigmoid";
    case CubeModel::Moment: return "moment";
  }
  return "unknown";
}

void ByteWriter::u32(uint32_t v) {
  for (int i = 0; i < 4; ++i) s_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void ByteWriter::u64(uint64_t v) {
  for (int i = 0; i < 8; ++i) s_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void ByteWriter::f32(float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  u32(u);
}
void ByteWriter::f64(double v) {
  uint64_t u;
  std::memcpy(&u, &v, 8);
  u64(u);
}

void ByteReader::fail(const std::string& why) const { throw Error(source_ + ": " + why); }

void ByteReader::require(size_t n, const char* what) const {
  if (n > remaining())
    fail(std::string("truncated: ") + what + " needs " + std::to_string(n) + " bytes, " +
         std::to_string(remaining()) + " left");
}

uint8_t ByteReader::u8() {
  require(1, "a byte");
  return static_cast<uint8_t>(b_[pos_++]);
}
uint8_t ByteReader::peek_u8() const {
  require(1, "a byte");
  return static_cast<uint8_t>(b_[pos_]);
}
uint32_t ByteReader::u32() {
  require(4, "a 32-bit field");
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= uint32_t(static_cast<uint8_t>(b_[pos_ + i])) << (8 * i);
  pos_ += 4;
  return v;
}
uint64_t ByteReader::u64() {
  require(8, "a 64-bit field");
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= uint64_t(static_cast<uint8_t>(b_[pos_ + i])) << (8 * i);
  pos_ += 8;
  return v;
}
float ByteReader::f32() {
  const uint32_t u = u32();
  float v;
  std::memcpy(&v, &u, 4);
  return v;
}
double ByteReader::f64() {
  const uint64_t u = u64();
  double v;
  std::memcpy(&v, &u, 8);
  return v;
}
std::string ByteReader::bytes(size_t n) {
  require(n, "a byte string");
  std::string s = b_.substr(pos_, n);
  pos_ += n;
  return s;
}

std::string encode_cube(const CubeHeader& h, const std::string& payload, uint32_t version) {
  ByteWriter w;
  w.bytes(std::string(kMagic, 8));
  w.u32(version);
  w.u8(static_cast<uint8_t>(h.model));
  w.u8(static_cast<uint8_t>(h.space));
  w.u8(0);
  w.u8(0);
  w.u32(static_cast<uint32_t>(h.res));
  w.f64(h.max_delta_e);
  w.u32(static_cast<uint32_t>(h.illuminant.size()));
  w.bytes(h.illuminant);
  w.u32(static_cast<uint32_t>(h.settings.size()));
  w.bytes(h.settings);
  w.u64(payload.size());
  w.bytes(payload);
  w.u64(XXH64(w.str().data(), w.str().size(), 0));
  return w.str();
}

DecodedCube decode_cube(const std::string& bytes, const std::string& source, bool verify) {
  ByteReader r(bytes, source);
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kMagic, 8) != 0) {
    if (bytes.size() < 8 && std::memcmp(bytes.data(), kMagic, bytes.size()) == 0 && !bytes.empty())
      r.fail("truncated: shorter than the 8-byte magic");
    r.fail("not a prism cube file (bad magic)");
  }
  r.bytes(8);
  const uint32_t version = r.u32();
  if (version < kOldestCubeFormatVersion || version > kCubeFormatVersion)
    r.fail("cube format version " + std::to_string(version) + ", this build reads versions " +
           std::to_string(kOldestCubeFormatVersion) + ".." + std::to_string(kCubeFormatVersion));
  DecodedCube d;
  d.version = version;
  const uint8_t model = r.u8(), space = r.u8();
  r.u8();
  r.u8();
  if (model != 1 && model != 2) r.fail("unknown model id " + std::to_string(model));
  if (space > 1) r.fail("unknown RGB space id " + std::to_string(space));
  d.header.model = static_cast<CubeModel>(model);
  d.header.space = static_cast<RgbSpaceId>(space);
  const uint32_t res = r.u32();
  if (res < 2 || res > 256) r.fail("resolution " + std::to_string(res) + " outside 2..256");
  d.header.res = static_cast<int>(res);
  d.header.max_delta_e = r.f64();
  const uint32_t n = r.u32();
  if (n > 4096) r.fail("illuminant name of " + std::to_string(n) + " bytes (limit 4096)");
  d.header.illuminant = r.bytes(n);
  const uint32_t m = r.u32();
  if (m > 65536) r.fail("settings of " + std::to_string(m) + " bytes (limit 65536)");
  d.header.settings = r.bytes(m);
  const uint64_t p = r.u64();
  if (p > r.remaining()) r.fail("truncated: payload of " + std::to_string(p) + " bytes, " +
                                std::to_string(r.remaining()) + " present");
  d.payload = r.bytes(static_cast<size_t>(p));
  const size_t checked = bytes.size() - r.remaining();
  if (r.remaining() < 8) r.fail("truncated: the checksum is missing");
  d.stored_checksum = r.u64();
  if (r.remaining() != 0) r.fail(std::to_string(r.remaining()) + " unexpected bytes after the checksum");
  d.computed_checksum = XXH64(bytes.data(), checked, 0);
  if (verify && !d.checksum_ok()) r.fail("checksum mismatch: the file is corrupted");
  return d;
}

std::string cube_observer(const CubeHeader& h) {
  const std::string& s = h.settings;
  for (size_t i = 0; i < s.size();) {
    const size_t end = std::min(s.find(';', i), s.size());
    if (s.compare(i, 9, "observer=") == 0 && end > i + 9) return s.substr(i + 9, end - i - 9);
    i = end + 1;
  }
  return "cie1931-2";
}

}  // namespace prism
