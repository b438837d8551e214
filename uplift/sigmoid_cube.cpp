#include "uplift/sigmoid_cube.h"

#include <cmath>

#include "common/error.h"
#include "uplift/lattice.h"

namespace prism {

SigmoidCube::SigmoidCube(CubeHeader header, std::vector<float> c)
    : header_(std::move(header)), c_(std::move(c)) {
  if (c_.size() != 3 * Lattice{header_.res}.size())
    throw std::invalid_argument("SigmoidCube: coefficient count does not match the resolution");
}

SigmoidCube SigmoidCube::decode(const std::string& bytes, const std::string& source) {
  DecodedCube d = decode_cube(bytes, source);
  if (d.header.model != CubeModel::Sigmoid)
    throw Error(source + ": is a " + model_name(d.header.model) + " cube, expected a sigmoid cube");
  const size_t points = Lattice{d.header.res}.size();
  if (d.payload.size() != points * 12)
    throw Error(source + ": sigmoid payload of " + std::to_string(d.payload.size()) +
                " bytes, a " + std::to_string(d.header.res) + "^3 cube needs " +
                std::to_string(points * 12));
  ByteReader r(d.payload, source);
  std::vector<float> c(points * 3);
  for (float& v : c) {
    v = r.f32();
    if (!std::isfinite(v)) throw Error(source + ": non-finite sigmoid coefficient");
  }
  return SigmoidCube(std::move(d.header), std::move(c));
}

std::string SigmoidCube::encode() const {
  ByteWriter w;
  for (float v : c_) w.f32(v);
  return encode_cube(header_, w.str());
}

std::string SigmoidCube::describe() const {
  return std::string("sigmoid ") + rgb_space(header_.space).name + " " + std::to_string(header_.res) +
         "^3 under " + header_.illuminant +
         (interpolation_ == Interpolation::Coefficients ? " (coefficient interpolation)"
                                                        : " (spectral interpolation)");
}

void SigmoidCube::reflectance(const float rgb_in[3], const float lambda[4], float out[4]) const {
  float rgb[3];
  for (int a = 0; a < 3; ++a) {
    const float v = rgb_in[a];
    rgb[a] = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;
  }
  if (rgb[0] == rgb[1] && rgb[1] == rgb[2]) {
    // Greys are exactly flat whatever the lattice holds (pbrt-v4 issue 54).
    for (int i = 0; i < 4; ++i) out[i] = rgb[0];
    return;
  }
  const int res = header_.res;
  const VoxelPosition p = locate(res, rgb);
  const size_t base = (size_t(p.i[2]) * res + p.i[1]) * res + p.i[0];
  const size_t dx = 1, dy = size_t(res), dz = size_t(res) * res;
  const float tx = p.t[0], ty = p.t[1], tz = p.t[2];
  const float w[8] = {(1 - tx) * (1 - ty) * (1 - tz), tx * (1 - ty) * (1 - tz),
                      (1 - tx) * ty * (1 - tz),       tx * ty * (1 - tz),
                      (1 - tx) * (1 - ty) * tz,       tx * (1 - ty) * tz,
                      (1 - tx) * ty * tz,             tx * ty * tz};
  const size_t corner[8] = {base, base + dx, base + dy, base + dx + dy,
                            base + dz, base + dx + dz, base + dy + dz, base + dx + dy + dz};
  // Lattice points on the faces of the cube (a component at 0 or 1) need
  // sigmoids with near-infinite coefficients; blending those with their
  // neighbours' coefficients gives wild spectra. In the outermost voxel
  // layer the coefficient mode therefore blends spectra instead.
  const bool outer = p.i[0] == 0 || p.i[1] == 0 || p.i[2] == 0 || p.i[0] == res - 2 ||
                     p.i[1] == res - 2 || p.i[2] == res - 2 ||
                     // and near black, where the second layer still blends badly
                     (res > 8 && (p.i[0] == 1 || p.i[1] == 1 || p.i[2] == 1));
  if (interpolation_ == Interpolation::Coefficients && !outer) {
    float c[3] = {0, 0, 0};
    for (int k = 0; k < 8; ++k)
      for (int a = 0; a < 3; ++a) c[a] += w[k] * c_[3 * corner[k] + a];
    evaluate_sigmoid4(c, lambda, out);
    return;
  }
  float acc[4] = {0, 0, 0, 0};
  for (int k = 0; k < 8; ++k) {
    if (w[k] == 0.0f) continue;
    float s[4];
    evaluate_sigmoid4(&c_[3 * corner[k]], lambda, s);
    for (int i = 0; i < 4; ++i) acc[i] += w[k] * s[i];
  }
  for (int i = 0; i < 4; ++i) out[i] = acc[i];
}

}  // namespace prism
