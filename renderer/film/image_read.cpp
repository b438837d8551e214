#include "renderer/film/image_read.h"

#include <ImfChromaticities.h>
#include <ImfRgbaFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <stb_image.h>

#include <cmath>
#include <filesystem>

#include "common/error.h"

namespace prism::render {
namespace {

void set_matrix(LinearImage& im, const Imf::Chromaticities& c) {
  // OpenEXR's RGBtoXYZ is for row vectors: (X Y Z) = (R G B) · M.
  const Imath::M44f m = Imf::RGBtoXYZ(c, 1.0f);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) im.to_xyz[size_t(r * 3 + k)] = m[k][r];
  const double x = c.white.x, y = c.white.y;
  im.white_xyz = {x / y, 1.0, (1 - x - y) / y};
}

double srgb_decode(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

LinearImage read_linear_exr(const std::string& path) {
  LinearImage im;
  try {
    Imf::RgbaInputFile file(path.c_str());
    const Imath::Box2i dw = file.dataWindow();
    const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
    if (w <= 0 || h <= 0 || w > 65536 || h > 65536 || w * h > (int64_t(1) << 28))
      throw Error(path + ": data window of " + std::to_string(w) + "x" + std::to_string(h) + " pixels is not readable");
    im.width = int(w), im.height = int(h);
    std::vector<Imf::Rgba> px(size_t(w * h));
    file.setFrameBuffer(px.data() - dw.min.x - int64_t(dw.min.y) * w, 1, size_t(w));
    file.readPixels(dw.min.y, dw.max.y);
    im.rgb.resize(px.size() * 3);
    for (size_t i = 0; i < px.size(); ++i) {
      im.rgb[3 * i] = px[i].r, im.rgb[3 * i + 1] = px[i].g, im.rgb[3 * i + 2] = px[i].b;
    }
    set_matrix(im, Imf::hasChromaticities(file.header()) ? Imf::chromaticities(file.header()) : Imf::Chromaticities());
    im.white_adapted = file.header().findTypedAttribute<Imf::StringAttribute>("prism:output_space") != nullptr;
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(path + ": not a readable OpenEXR file (" + std::string(e.what()).substr(0, 200) + ")");
  }
  return im;
}

LinearImage read_ldr(const std::string& path) {
  int w = 0, h = 0, n = 0;
  if (!stbi_info(path.c_str(), &w, &h, &n)) throw Error(path + ": not a readable PNG or JPEG image");
  if (int64_t(w) * h > (int64_t(1) << 28)) throw Error(path + ": image too large");
  const bool sixteen = stbi_is_16_bit(path.c_str());
  LinearImage im;
  im.width = w, im.height = h;
  im.rgb.resize(size_t(w) * size_t(h) * 3);
  if (sixteen) {
    stbi_us* p = stbi_load_16(path.c_str(), &w, &h, &n, 3);
    if (!p) throw Error(path + ": cannot decode (" + std::string(stbi_failure_reason()) + ")");
    for (size_t i = 0; i < im.rgb.size(); ++i) im.rgb[i] = float(srgb_decode(p[i] / 65535.0));
    stbi_image_free(p);
  } else {
    stbi_uc* p = stbi_load(path.c_str(), &w, &h, &n, 3);
    if (!p) throw Error(path + ": cannot decode (" + std::string(stbi_failure_reason()) + ")");
    for (size_t i = 0; i < im.rgb.size(); ++i) im.rgb[i] = float(srgb_decode(p[i] / 255.0));
    stbi_image_free(p);
  }
  set_matrix(im, Imf::Chromaticities());  // Rec.709 / sRGB primaries, D65
  return im;
}

}  // namespace

LinearImage read_linear_image(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such file");
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".exr" ? read_linear_exr(path) : read_ldr(path);
}

}  // namespace prism::render
