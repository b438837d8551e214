#pragma once
// Small float vector / matrix types for rendering. Scene transforms are kept
// in double (Mat4) while loading and converted once; everything per-ray is
// float. Header-only and light: included by most renderer files.
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace prism::render {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvPi = 0.31830988618379067154f;

// Luminance (CIE Y) of linear Rec. 709 / sRGB values.
inline float rgb_luminance(const float* c) { return 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2]; }

struct Vec2f {
  float x = 0, y = 0;
};

struct Vec3f {
  float x = 0, y = 0, z = 0;
  constexpr Vec3f() = default;
  constexpr Vec3f(float a, float b, float c) : x(a), y(b), z(c) {}
  float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
};

inline Vec3f operator+(Vec3f a, Vec3f b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3f operator-(Vec3f a, Vec3f b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3f operator-(Vec3f a) { return {-a.x, -a.y, -a.z}; }
inline Vec3f operator*(Vec3f a, float s) { return {a.x * s, a.y * s, a.z * s}; }
inline Vec3f operator*(float s, Vec3f a) { return a * s; }
inline Vec3f operator*(Vec3f a, Vec3f b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline Vec3f operator/(Vec3f a, float s) { return a * (1.0f / s); }
inline Vec3f& operator+=(Vec3f& a, Vec3f b) { return a = a + b; }
inline float dot(Vec3f a, Vec3f b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3f cross(Vec3f a, Vec3f b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float length(Vec3f a) { return std::sqrt(dot(a, a)); }
inline Vec3f normalize(Vec3f a) {
  const float l = length(a);
  return l > 0 ? a / l : Vec3f{0, 0, 1};
}
inline Vec3f vmin(Vec3f a, Vec3f b) {
  return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
}
inline Vec3f vmax(Vec3f a, Vec3f b) {
  return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}
inline bool finite(Vec3f a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }

struct Vec4f {
  float x = 0, y = 0, z = 0, w = 0;
};

// An orthonormal frame; to_local / to_world rotate directions.
struct Frame {
  Vec3f s, t, n;
  static Frame from_normal(Vec3f n) {
    // Duff et al. 2017, "Building an orthonormal basis, revisited".
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float b = n.x * n.y * a;
    return {{1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x}, {b, sign + n.y * n.y * a, -n.y}, n};
  }
  // n must be unit; t is Gram-Schmidt orthogonalised against it.
  static Frame from_normal_tangent(Vec3f n, Vec3f tangent) {
    Vec3f s = tangent - n * dot(n, tangent);
    const float l = length(s);
    if (!(l > 1e-6f)) return from_normal(n);
    s = s / l;
    return {s, cross(n, s), n};
  }
  Vec3f to_local(Vec3f v) const { return {dot(v, s), dot(v, t), dot(v, n)}; }
  Vec3f to_world(Vec3f v) const { return s * v.x + t * v.y + n * v.z; }
};

struct Bounds3f {
  Vec3f lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  void extend(Vec3f p) { lo = vmin(lo, p), hi = vmax(hi, p); }
  void extend(const Bounds3f& b) { lo = vmin(lo, b.lo), hi = vmax(hi, b.hi); }
  bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
  Vec3f center() const { return (lo + hi) * 0.5f; }
  Vec3f diagonal() const { return hi - lo; }
};

struct Ray {
  Vec3f o, d;  // d need not be unit for Embree, but the integrator keeps it unit
  float tmin = 0, tmax = INFINITY;
  uint32_t mask = ~0u;  // Embree ray mask: geometry whose mask shares no bit is skipped
};

// A ray origin leaving a surface at p: offset along the geometric normal
// towards the side of `dir` by a scale-aware epsilon, against
// self-intersection (both integrators).
inline Vec3f offset_origin(const Vec3f& p, const Vec3f& ng, const Vec3f& dir) {
  const float m = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z), 1.0f});
  const float eps = 2e-5f * m;
  return p + ng * (dot(ng, dir) >= 0 ? eps : -eps);
}

// Column-major 4x4 affine transform in double (glTF stores column-major).
struct Mat4 {
  double m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  double& at(int row, int col) { return m[col * 4 + row]; }
  double at(int row, int col) const { return m[col * 4 + row]; }

  friend Mat4 operator*(const Mat4& a, const Mat4& b) {
    Mat4 r;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        double s = 0;
        for (int k = 0; k < 4; ++k) s += a.at(i, k) * b.at(k, j);
        r.at(i, j) = s;
      }
    return r;
  }
  Vec3f point(Vec3f p) const {
    return {float(at(0, 0) * p.x + at(0, 1) * p.y + at(0, 2) * p.z + at(0, 3)),
            float(at(1, 0) * p.x + at(1, 1) * p.y + at(1, 2) * p.z + at(1, 3)),
            float(at(2, 0) * p.x + at(2, 1) * p.y + at(2, 2) * p.z + at(2, 3))};
  }
  Vec3f vector(Vec3f v) const {
    return {float(at(0, 0) * v.x + at(0, 1) * v.y + at(0, 2) * v.z),
            float(at(1, 0) * v.x + at(1, 1) * v.y + at(1, 2) * v.z),
            float(at(2, 0) * v.x + at(2, 1) * v.y + at(2, 2) * v.z)};
  }
  double det3() const {
    return at(0, 0) * (at(1, 1) * at(2, 2) - at(1, 2) * at(2, 1)) -
           at(0, 1) * (at(1, 0) * at(2, 2) - at(1, 2) * at(2, 0)) +
           at(0, 2) * (at(1, 0) * at(2, 1) - at(1, 1) * at(2, 0));
  }
  // Inverse transpose of the upper 3x3 (for normals), as a Mat4 without
  // translation. Singular matrices give the identity (normals stay usable).
  Mat4 normal_matrix() const {
    const double d = det3();
    Mat4 r;
    if (!(std::abs(d) > 1e-300)) return r;
    const double inv = 1.0 / d;
    // cofactor matrix / det = inverse transpose
    r.at(0, 0) = (at(1, 1) * at(2, 2) - at(1, 2) * at(2, 1)) * inv;
    r.at(0, 1) = (at(1, 2) * at(2, 0) - at(1, 0) * at(2, 2)) * inv;
    r.at(0, 2) = (at(1, 0) * at(2, 1) - at(1, 1) * at(2, 0)) * inv;
    r.at(1, 0) = (at(0, 2) * at(2, 1) - at(0, 1) * at(2, 2)) * inv;
    r.at(1, 1) = (at(0, 0) * at(2, 2) - at(0, 2) * at(2, 0)) * inv;
    r.at(1, 2) = (at(0, 1) * at(2, 0) - at(0, 0) * at(2, 1)) * inv;
    r.at(2, 0) = (at(0, 1) * at(1, 2) - at(0, 2) * at(1, 1)) * inv;
    r.at(2, 1) = (at(0, 2) * at(1, 0) - at(0, 0) * at(1, 2)) * inv;
    r.at(2, 2) = (at(0, 0) * at(1, 1) - at(0, 1) * at(1, 0)) * inv;
    return r;
  }
  static Mat4 translation(double x, double y, double z) {
    Mat4 r;
    r.at(0, 3) = x, r.at(1, 3) = y, r.at(2, 3) = z;
    return r;
  }
  static Mat4 scale(double x, double y, double z) {
    Mat4 r;
    r.at(0, 0) = x, r.at(1, 1) = y, r.at(2, 2) = z;
    return r;
  }
  // Unit quaternion (x, y, z, w) as glTF stores it.
  static Mat4 rotation(double x, double y, double z, double w) {
    const double n = std::sqrt(x * x + y * y + z * z + w * w);
    if (n > 0) x /= n, y /= n, z /= n, w /= n;
    Mat4 r;
    r.at(0, 0) = 1 - 2 * (y * y + z * z), r.at(0, 1) = 2 * (x * y - z * w), r.at(0, 2) = 2 * (x * z + y * w);
    r.at(1, 0) = 2 * (x * y + z * w), r.at(1, 1) = 1 - 2 * (x * x + z * z), r.at(1, 2) = 2 * (y * z - x * w);
    r.at(2, 0) = 2 * (x * z - y * w), r.at(2, 1) = 2 * (y * z + x * w), r.at(2, 2) = 1 - 2 * (x * x + y * y);
    return r;
  }
};

// A float 3x4 affine map (row-major), converted once from a Mat4 for use
// on the per-hit path.
struct Affine3f {
  float m[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  // Exactly the identity (meshes baked into world space): point() and
  // vector() would return their argument (up to the sign of a zero), so
  // the per-hit path skips them.
  bool identity = true;
  Affine3f() = default;
  explicit Affine3f(const Mat4& a) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) m[r * 4 + c] = float(a.at(r, c));
    const Affine3f id;
    identity = true;
    for (int i = 0; i < 12; ++i) identity = identity && m[i] == id.m[i];
  }
  Vec3f point_fast(Vec3f p) const { return identity ? p : point(p); }
  Vec3f vector_fast(Vec3f v) const { return identity ? v : vector(v); }
  Vec3f point(Vec3f p) const {
    return {m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3], m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7],
            m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]};
  }
  Vec3f vector(Vec3f v) const {
    return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[4] * v.x + m[5] * v.y + m[6] * v.z,
            m[8] * v.x + m[9] * v.y + m[10] * v.z};
  }
  // The cofactor matrix of the 3x3 part times n: the inverse transpose up
  // to the determinant's magnitude, with its sign kept so normals face out.
  // For maps built per vertex (skinning blends), where a full inverse per
  // vertex would cost a division and the length is renormalised anyway.
  Vec3f cofactor(Vec3f n) const {
    const float a = m[0], b = m[1], c = m[2], d = m[4], e = m[5], f = m[6], g = m[8], h = m[9], i = m[10];
    const float c00 = e * i - f * h, c01 = f * g - d * i, c02 = d * h - e * g;
    const float c10 = c * h - b * i, c11 = a * i - c * g, c12 = b * g - a * h;
    const float c20 = b * f - c * e, c21 = c * d - a * f, c22 = a * e - b * d;
    const float det = a * c00 + b * c01 + c * c02;
    const float s = det < 0 ? -1.0f : 1.0f;
    return Vec3f{c00 * n.x + c01 * n.y + c02 * n.z, c10 * n.x + c11 * n.y + c12 * n.z,
                 c20 * n.x + c21 * n.y + c22 * n.z} * s;
  }
};

}  // namespace prism::render
