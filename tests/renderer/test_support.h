#pragma once
// Helpers for renderer tests: a smooth test uplifter, glTF writers for
// synthetic and hostile scenes, temporary folders.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "uplift/uplifter.h"

namespace prism::test {

// Pearson's chi-square of observed counts against expected ones; bins that
// expect fewer than 5 are pooled into one, which counts only if it expects
// at least 5. dof = bins counted - 1.
struct ChiSquare {
  double chi2 = 0;
  int dof = -1;
};
inline ChiSquare pooled_chi_square(const std::vector<double>& observed, const std::vector<double>& expected) {
  ChiSquare r;
  double pool_o = 0, pool_e = 0;
  for (size_t i = 0; i < expected.size(); ++i) {
    if (expected[i] < 5) {
      pool_o += observed[i], pool_e += expected[i];
      continue;
    }
    r.chi2 += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
    ++r.dof;
  }
  if (pool_e >= 5) {
    r.chi2 += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
    ++r.dof;
  }
  return r;
}

// Upper quantile of chi-square with k degrees of freedom, z standard
// deviations out (Wilson-Hilferty).
inline double chi2_quantile(double k, double z) {
  const double a = 2.0 / (9.0 * k);
  const double t = 1.0 - a + z * std::sqrt(a);
  return k * t * t * t;
}

// Reflectance = r·B_r + g·B_g + b·B_b with three broad logistic bands that
// sum to 1, so r = g = b gives exactly that flat value.
class SmoothUplifter : public Uplifter {
 public:
  void reflectance(const float rgb[3], const float lambda[4], float out[4]) const override {
    for (int i = 0; i < 4; ++i) {
      const float s490 = 1.0f / (1.0f + std::exp(-(lambda[i] - 490.0f) / 20.0f));
      const float s590 = 1.0f / (1.0f + std::exp(-(lambda[i] - 590.0f) / 20.0f));
      const float b = 1.0f - s490, r = s590, g = s490 - s590;
      const float c[3] = {std::clamp(rgb[0], 0.f, 1.f), std::clamp(rgb[1], 0.f, 1.f), std::clamp(rgb[2], 0.f, 1.f)};
      out[i] = c[0] * r + c[1] * g + c[2] * b;
    }
  }
  RgbSpaceId space() const override { return RgbSpaceId::SRGB; }
  std::string describe() const override { return "test smooth uplifter"; }
};

inline std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const uint32_t v = (uint8_t(in[i]) << 16) | (uint8_t(in[i + 1]) << 8) | uint8_t(in[i + 2]);
    out += t[v >> 18], out += t[(v >> 12) & 63], out += t[(v >> 6) & 63], out += t[v & 63];
  }
  if (i + 1 == in.size()) {
    const uint32_t v = uint8_t(in[i]) << 16;
    out += t[v >> 18], out += t[(v >> 12) & 63], out += "==";
  } else if (i + 2 == in.size()) {
    const uint32_t v = (uint8_t(in[i]) << 16) | (uint8_t(in[i + 1]) << 8);
    out += t[v >> 18], out += t[(v >> 12) & 63], out += t[(v >> 6) & 63], out += '=';
  }
  return out;
}

template <class T>
void append(std::string& bytes, const std::vector<T>& v) {
  bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& name) {
    path = std::filesystem::temp_directory_path() / ("prism_test_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const auto p = path / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
};

// A triangle mesh for a synthetic glTF.
struct TestMesh {
  std::vector<float> positions, normals;  // xyz
  std::vector<uint32_t> indices;
};

inline TestMesh uv_sphere(float radius, int slices, int stacks) {
  TestMesh m;
  for (int j = 0; j <= stacks; ++j) {
    const float th = float(M_PI) * float(j) / float(stacks);
    for (int i = 0; i <= slices; ++i) {
      const float ph = 2.0f * float(M_PI) * float(i) / float(slices);
      const float x = std::sin(th) * std::cos(ph), y = std::cos(th), z = -std::sin(th) * std::sin(ph);
      m.positions.insert(m.positions.end(), {radius * x, radius * y, radius * z});
      m.normals.insert(m.normals.end(), {x, y, z});
    }
  }
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      const uint32_t a = uint32_t(j * (slices + 1) + i), b = a + uint32_t(slices + 1);
      m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  return m;
}

// A square in the y = 0 plane, normal +y, side 2·half.
inline TestMesh quad(float half) {
  TestMesh m;
  m.positions = {-half, 0, -half, -half, 0, half, half, 0, half, half, 0, -half};
  m.normals = {0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0};
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

// One-mesh glTF with an embedded (data URI) buffer. `material` and `extra`
// are spliced into the JSON as given (extra: more top-level members).
inline std::string gltf_json(const TestMesh& m, const std::string& material, const std::string& extra = "",
                             const std::string& nodes = R"([{"mesh":0}])") {
  std::string bin;
  append(bin, m.indices);
  const size_t ib = bin.size();
  append(bin, m.positions);
  const size_t pb = bin.size() - ib;
  append(bin, m.normals);
  const size_t nb = bin.size() - ib - pb;
  const size_t nv = m.positions.size() / 3;
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  for (size_t i = 0; i < nv; ++i)
    for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], m.positions[3 * i + size_t(c)]), hi[c] = std::max(hi[c], m.positions[3 * i + size_t(c)]);
  bool finite_bounds = true;
  for (int c = 0; c < 3; ++c) finite_bounds &= std::isfinite(lo[c]) && std::isfinite(hi[c]);
  auto s = [](size_t v) { return std::to_string(v); };
  std::string j = "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],";
  j += "\"nodes\":" + nodes + ",";
  j += "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":1,\"NORMAL\":2},\"indices\":0,\"material\":0}]}],";
  j += "\"materials\":[" + material + "],";
  j += "\"buffers\":[{\"byteLength\":" + s(bin.size()) + ",\"uri\":\"data:application/octet-stream;base64," + base64(bin) + "\"}],";
  j += "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":" + s(ib) + "},{\"buffer\":0,\"byteOffset\":" + s(ib) +
       ",\"byteLength\":" + s(pb) + "},{\"buffer\":0,\"byteOffset\":" + s(ib + pb) + ",\"byteLength\":" + s(nb) + "}],";
  j += "\"accessors\":[{\"bufferView\":0,\"componentType\":5125,\"count\":" + s(m.indices.size()) +
       ",\"type\":\"SCALAR\"},{\"bufferView\":1,\"componentType\":5126,\"count\":" + s(nv) +
       ",\"type\":\"VEC3\"" +
       (finite_bounds ? ",\"min\":[" + std::to_string(lo[0]) + "," + std::to_string(lo[1]) + "," + std::to_string(lo[2]) +
                            "],\"max\":[" + std::to_string(hi[0]) + "," + std::to_string(hi[1]) + "," + std::to_string(hi[2]) + "]"
                      : std::string()) +
       "},{\"bufferView\":2,\"componentType\":5126,\"count\":" + s(nv) + ",\"type\":\"VEC3\"}]";
  if (!extra.empty()) j += "," + extra;
  j += "}";
  return j;
}

}  // namespace prism::test
