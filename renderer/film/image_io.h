#pragma once
// Image output. Every file is written through a temporary file in the same
// folder and a rename, so a failure never leaves a half-written image that
// looks complete.
//  * OpenEXR: linear RGB (or XYZ), 32-bit float or 16-bit half, with the
//    `chromaticities` attribute naming the primaries and white.
//  * PNG: 8-bit preview, linear × 2^exposure, encoded with the output
//    space's transfer function.
#include <string>
#include <vector>

namespace prism::render {

// xy of R, G, B, white (OpenEXR's order).
struct Chromaticities {
  float red[2], green[2], blue[2], white[2];
};
Chromaticities srgb_chromaticities();
Chromaticities wrgb_chromaticities();
Chromaticities xyz_chromaticities();  // the convention for XYZ stored as RGB

// rgb: 3 floats per pixel, top row first. spp > 0: recorded as the int
// attribute "prism:spp" (the samples per pixel the image holds).
constexpr const char* kSppAttribute = "prism:spp";
// Lets OpenEXR compress and decompress line blocks on every core (once per
// process; the bytes written do not depend on it).
void enable_exr_threads();

std::string encode_exr(int width, int height, const std::vector<float>& rgb, const Chromaticities& c, bool half,
                       int spp = 0);
void write_exr(const std::string& path, int width, int height, const std::vector<float>& rgb,
               const Chromaticities& c, bool half, int spp = 0);

// encode: linear -> encoded value in [0, 1] (e.g. the sRGB curve).
void write_png(const std::string& path, int width, int height, const std::vector<float>& rgb, float exposure,
               double (*encode)(double));
// The PNG's bytes (path only names it in errors).
std::string encode_png(const std::string& path, int width, int height, const std::vector<float>& rgb, float exposure,
                       double (*encode)(double));

// An 8-bit RGBA PNG: `rgb` display-linear and not premultiplied (PNG's
// convention), encoded; `alpha` (one per pixel, linear) stored as it is.
std::string encode_png_rgba(const std::string& path, int width, int height, const std::vector<float>& rgb,
                            const std::vector<float>& alpha, double (*encode)(double));

double srgb_encode(double linear);

}  // namespace prism::render
