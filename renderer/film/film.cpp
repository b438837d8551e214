#include "renderer/film/film.h"

#include "uplift/colorimetry.h"
#include "uplift/rgb_space.h"

namespace prism::render {

using prism::operator*;  // Mat3 / Vec3 products (std::array: no ADL into prism)

CmfTable::CmfTable() {
  const Observer& o = cie1931();
  xyz_.resize(size_t(kGridCount) * 3);
  for (int i = 0; i < kGridCount; ++i) {
    xyz_[size_t(i) * 3] = float(o.x[size_t(i)]);
    xyz_[size_t(i) * 3 + 1] = float(o.y[size_t(i)]);
    xyz_[size_t(i) * 3 + 2] = float(o.z[size_t(i)]);
  }
}

CmfTable& CmfTable::table() {
  static CmfTable t;
  return t;
}

const CmfTable& CmfTable::get() { return table(); }

void CmfTable::use(const Observer& o) {
  CmfTable& t = table();
  for (int i = 0; i < kGridCount; ++i) {
    t.xyz_[size_t(i) * 3] = float(o.x[size_t(i)]);
    t.xyz_[size_t(i) * 3 + 1] = float(o.y[size_t(i)]);
    t.xyz_[size_t(i) * 3 + 2] = float(o.z[size_t(i)]);
  }
}

Mat3 output_matrix(const RgbSpace* space, bool white_balance, const Vec3& scene_white) {
  Mat3 m = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  if (white_balance) {
    // Normalise the illuminant white to Y = 1 (Bradford is linear in scale).
    const Vec3 from{scene_white[0] / scene_white[1], 1.0, scene_white[2] / scene_white[1]};
    const Vec3 to = space ? space->white_xyz() : xyY_to_xyz({1.0 / 3, 1.0 / 3, 1.0});
    m = bradford(from, to);
  }
  if (space) m = space->xyz_to_rgb * m;
  return m;
}

std::vector<float> transform_pixels(const Film& film, const Mat3& m) {
  std::vector<float> out(film.xyz.size());
  for (size_t i = 0; i < film.xyz.size(); i += 3) {
    const Vec3 v{film.xyz[i], film.xyz[i + 1], film.xyz[i + 2]};
    const Vec3 r = m * v;
    out[i] = float(r[0]), out[i + 1] = float(r[1]), out[i + 2] = float(r[2]);
  }
  return out;
}

}  // namespace prism::render
