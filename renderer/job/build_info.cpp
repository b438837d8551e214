#include "renderer/job/build_info.h"

#include <OpenEXR/OpenEXRConfig.h>
#include <draco/core/draco_version.h>
#include <embree3/rtcore_config.h>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>
#include <oneapi/tbb/version.h>
#include <webp/decode.h>
#include <zlib.h>

#include "renderer/film/partial_exr.h"

namespace prism::render {

std::string build_info(const std::string& version) {
  auto dotted = [](int v) {  // WebP's 0xMMmmpp
    return std::to_string((v >> 16) & 0xff) + "." + std::to_string((v >> 8) & 0xff) + "." + std::to_string(v & 0xff);
  };
  std::string s = "prism " + version + " (built for " + build_arch() + ")\n";
  s += "  Embree " RTC_VERSION_STRING "\n";
  s += "  OpenEXR " OPENEXR_VERSION_STRING "\n";
  s += "  oneTBB " + std::string(TBB_VERSION_STRING) + " (runtime " + TBB_runtime_version() + ")\n";
  s += "  nlohmann/json " + std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
       std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." + std::to_string(NLOHMANN_JSON_VERSION_PATCH) + "\n";
  s += "  Draco " + std::string(draco::kDracoVersion) + "\n";
  s += "  meshoptimizer " + std::to_string(MESHOPTIMIZER_VERSION / 1000) + "." +
       std::to_string(MESHOPTIMIZER_VERSION % 1000 / 10) + "\n";
  s += "  libwebp " + dotted(WebPGetDecoderVersion()) + "\n";
  s += "  zlib " + std::string(zlibVersion()) + "\n";
  return s;
}

}  // namespace prism::render
