#pragma once
// A small glTF writer for the animation tests: typed accessors packed into
// one data-URI buffer, the rest of the JSON given by the test.
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "test_support.h"

namespace prism::test {

class GltfWriter {
 public:
  // componentType 5126 float, 5121 ubyte, 5123 ushort, 5125 uint.
  int floats(const std::vector<float>& v, const char* type, bool minmax = false, int ncomp = 3) {
    std::string extra;
    if (minmax) {
      std::vector<float> lo(size_t(ncomp), 1e30f), hi(size_t(ncomp), -1e30f);
      for (size_t i = 0; i < v.size(); ++i) {
        lo[i % size_t(ncomp)] = std::min(lo[i % size_t(ncomp)], v[i]);
        hi[i % size_t(ncomp)] = std::max(hi[i % size_t(ncomp)], v[i]);
      }
      extra = ",\"min\":" + list(lo) + ",\"max\":" + list(hi);
    }
    return add(v.data(), v.size() * 4, 5126, v.size() / size_t(components(type)), type, extra);
  }
  int ubytes(const std::vector<uint8_t>& v, const char* type) {
    return add(v.data(), v.size(), 5121, v.size() / size_t(components(type)), type, "");
  }
  int uints(const std::vector<uint32_t>& v) { return add(v.data(), v.size() * 4, 5125, v.size(), "SCALAR", ""); }

  // The whole file: `body` holds every top-level member but asset, buffers,
  // bufferViews and accessors (no leading or trailing comma).
  std::string json(const std::string& body) const {
    std::string j = "{\"asset\":{\"version\":\"2.0\"}," + body + ",\"buffers\":[{\"byteLength\":" +
                    std::to_string(bin_.size()) + ",\"uri\":\"data:application/octet-stream;base64," + base64(bin_) +
                    "\"}],\"bufferViews\":[" + views_ + "],\"accessors\":[" + accessors_ + "]}";
    return j;
  }

  static std::string list(const std::vector<float>& v) {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + std::to_string(v[i]);
    return s + "]";
  }

 private:
  static int components(const std::string& t) {
    return t == "SCALAR" ? 1 : t == "VEC2" ? 2 : t == "VEC3" ? 3 : t == "VEC4" ? 4 : t == "MAT4" ? 16 : 0;
  }
  int add(const void* data, size_t bytes, int ctype, size_t count, const char* type, const std::string& extra) {
    while (bin_.size() % 4) bin_.push_back(0);
    const size_t off = bin_.size();
    bin_.append(static_cast<const char*>(data), bytes);
    const int view = n_++;
    views_ += std::string(view ? "," : "") + "{\"buffer\":0,\"byteOffset\":" + std::to_string(off) +
              ",\"byteLength\":" + std::to_string(bytes) + "}";
    accessors_ += std::string(view ? "," : "") + "{\"bufferView\":" + std::to_string(view) +
                  ",\"componentType\":" + std::to_string(ctype) + ",\"count\":" + std::to_string(count) +
                  ",\"type\":\"" + type + "\"" + extra + "}";
    return view;
  }
  std::string bin_, views_, accessors_;
  int n_ = 0;
};

}  // namespace prism::test
