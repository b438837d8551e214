#pragma once
// Minimal 3-vectors and 3x3 matrices for colour conversions. Eigen would do,
// but this header is included everywhere and must stay light to compile.
#include <array>
#include <cmath>

namespace prism {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<std::array<double, 3>, 3>;

inline Vec3 operator*(const Mat3& m, const Vec3& v) {
  return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
          m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
          m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

inline Mat3 operator*(const Mat3& a, const Mat3& b) {
  Mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}

inline Mat3 diagonal(const Vec3& d) {
  return {{{d[0], 0, 0}, {0, d[1], 0}, {0, 0, d[2]}}};
}

inline Mat3 inverse(const Mat3& m) {
  const double a = m[1][1] * m[2][2] - m[1][2] * m[2][1];
  const double b = m[1][2] * m[2][0] - m[1][0] * m[2][2];
  const double c = m[1][0] * m[2][1] - m[1][1] * m[2][0];
  const double det = m[0][0] * a + m[0][1] * b + m[0][2] * c;
  const double s = 1.0 / det;
  Mat3 r;
  r[0] = {a * s, (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * s,
          (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * s};
  r[1] = {b * s, (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * s,
          (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * s};
  r[2] = {c * s, (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * s,
          (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * s};
  return r;
}

}  // namespace prism
