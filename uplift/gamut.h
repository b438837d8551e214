#pragma once
// The gamut of realisable reflectances inside an RGB cube, and the gamut
// mapping of the paper (Sec. 3.6.1, Algorithm 1): node clipping towards the
// cube centre by bisection. Used by both the sigmoid and the moment cube.
//
// Membership is exact for the object-colour solid of reflectances that are
// piecewise constant on 5 nm bands: a zonotope whose generators are the RGB
// responses of the bands; a point is inside iff it lies within every slab
// whose normal is the cross product of two generators.
#include <vector>

#include "uplift/rgb_space.h"

namespace prism {

class ReflectanceGamut {
 public:
  ReflectanceGamut(const RgbSpace& space, const Illuminant& illuminant, const Observer& observer = cie1931());
  bool contains(const Vec3& rgb) const;
  // Algorithm 1: bisect the segment from the cube centre to rgb, `depth`
  // times (depth = ceil(log2(voxels on the diagonal)) for a cube), and return
  // the last in-gamut point (the centre if none).
  Vec3 map_into(const Vec3& rgb, int depth) const;
  static int depth_for_resolution(int res);

 private:
  struct Slab {
    Vec3 n;
    double half_width;
  };
  std::vector<Slab> slabs_;
  Vec3 centre_{};
};

}  // namespace prism
