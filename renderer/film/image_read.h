#pragma once
// Reading images back as linear colour, for comparisons (`prism diff`) and
// tests: OpenEXR R, G, B (half or float) with the primaries of its
// `chromaticities` attribute (sRGB/Rec.709 when absent), and 8/16-bit PNG or
// JPEG decoded with the sRGB transfer curve (what Blender and prism write).
#include <array>
#include <string>
#include <vector>

namespace prism::render {

struct LinearImage {
  int width = 0, height = 0;
  std::vector<float> rgb;             // 3 per pixel, top row first, linear
  std::array<double, 9> to_xyz{};     // row-major: XYZ = M · rgb (white has Y = 1)
  std::array<double, 3> white_xyz{};  // the file's white, Y = 1
  // The RGB was Bradford-adapted from D65 to the file's white when it was
  // written (a `prism:output_space` EXR, docs/display-transforms.md): its
  // white stands for a D65 white, and comparisons adapt it back.
  bool white_adapted = false;
};

// Throws prism::Error "<path>: <what is wrong>".
LinearImage read_linear_image(const std::string& path);

}  // namespace prism::render
