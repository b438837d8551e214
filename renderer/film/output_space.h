#pragma once
// The colour spaces an EXR can be written in (`--output-space`): linear
// sRGB (Rec.709 primaries, D65), Adobe Wide Gamut RGB (D50), ACEScg (AP1
// primaries, the ACES white ≈ D60), Rec.2020 (D65), Display P3 (P3
// primaries, D65) and CIE XYZ. Matrices are derived from primaries and
// white (uplift/rgb_space.h's rule), never copied. docs/display-transforms.md,
// "Output spaces", says how film XYZ reaches each of them.
#include <string>

#include "renderer/film/image_io.h"
#include "uplift/vec3.h"

namespace prism::render {

struct OutputSpace {
  const char* name;        // as --output-space spells it
  double primaries[3][2];  // xy of R, G, B (XYZ: the convention R=(1,0), G=(0,1), B=(0,0))
  double white[2];         // xy of the white
  bool xyz = false;        // CIE XYZ stored as R, G, B
  Mat3 rgb_to_xyz, xyz_to_rgb;
  Vec3 white_xyz() const;  // Y = 1
  Chromaticities chromaticities() const;
};

// "srgb" | "wrgb" | "acescg" | "rec2020" | "display-p3" | "xyz"
// (case-insensitive); prism::Error naming them otherwise.
const OutputSpace& output_space(const std::string& name);

// Film XYZ → the space: a Bradford adaptation from `from_white` (XYZ, any
// scale) to the space's white (skipped when the two whites' xy agree),
// then XYZ → RGB. For XYZ output the target white is E (1/3, 1/3).
Mat3 output_space_matrix(const OutputSpace& space, const Vec3& from_white);

// XYZ (Y = 1) of the D65 white prism's default sRGB output is relative to.
Vec3 d65_white_xyz();

}  // namespace prism::render
