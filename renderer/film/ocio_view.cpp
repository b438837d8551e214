#include "renderer/film/ocio_view.h"

#include <OpenColorIO/OpenColorIO.h>

#include <cmath>
#include <filesystem>
#include <functional>

#include "common/error.h"
#include "uplift/colorimetry.h"
#include "uplift/rgb_space.h"

namespace OCIO = OCIO_NAMESPACE;

namespace prism::render {

using prism::operator*;

struct OcioView::Impl {
  OCIO::ConstCPUProcessorRcPtr cpu;
  bool to_ap0 = false;
  Mat3 srgb_to_ap0{};
};

namespace {

// Linear sRGB → ACES2065-1 (AP0 primaries, the ACES white, S-2008-001),
// Bradford-adapted from D65 like OpenColorIO's own ACES transforms.
Mat3 srgb_to_ap0() {
  const RgbSpace& srgb = rgb_space(RgbSpaceId::SRGB);
  const double p[3][2] = {{0.7347, 0.2653}, {0.0, 1.0}, {0.0001, -0.0770}}, white[2] = {0.32168, 0.33767};
  const Mat3 ap0_to_xyz = matrix_from_primaries(p, white);
  return inverse(ap0_to_xyz) * bradford(srgb.white_xyz(), xyY_to_xyz({white[0], white[1], 1.0})) * srgb.rgb_to_xyz;
}

std::string build_view(OcioView::Impl& impl, const std::string& file, const OCIO::Config& cfg, const std::string& display,
                       const std::string& view);

std::string list_of(int n, const std::function<const char*(int)>& at) {
  std::string s;
  for (int i = 0; i < n && i < 20; ++i) s += std::string(i ? ", " : "") + at(i);
  return s.empty() ? "none" : s;
}

}  // namespace

OcioView::OcioView(const std::string& file, const std::string& display, const std::string& view)
    : impl_(std::make_shared<Impl>()) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw Error(file + ": no such OpenColorIO config");
  OCIO::ConstConfigRcPtr config;
  try {
    OCIO::SetLoggingLevel(OCIO::LOGGING_LEVEL_NONE);
    config = OCIO::Config::CreateFromFile(file.c_str());
    config->validate();
  } catch (const std::exception& e) {
    std::string what = e.what();
    for (char& c : what)
      if (c == '\n' || c == '\r') c = ' ';
    throw Error(file + ": not a usable OpenColorIO config (" + what.substr(0, 300) + ")");
  }
  try {
    role_ = build_view(*impl_, file, *config, display, view);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(file + ": " + std::string(e.what()).substr(0, 300));
  }
}

namespace {

// The display and view checked against the config, the input role chosen,
// the processor built (OcioView's constructor; OCIO may throw anywhere).
std::string build_view(OcioView::Impl& impl, const std::string& file, const OCIO::Config& cfg, const std::string& display,
                       const std::string& view) {
  const OCIO::Config* config = &cfg;
  std::string role_;
  OcioView::Impl* impl_ = &impl;
  const char* d = display.empty() ? config->getDefaultDisplay() : display.c_str();
  bool known = false;
  for (int i = 0; i < config->getNumDisplays(); ++i) known |= display.empty() || display == config->getDisplay(i);
  if (!known)
    throw Error(file + ": no display '" + display + "' (the config has " +
                list_of(config->getNumDisplays(), [&](int i) { return config->getDisplay(i); }) + ")");
  const std::string dn = d;
  const char* v = view.empty() ? config->getDefaultView(dn.c_str()) : view.c_str();
  known = false;
  for (int i = 0; i < config->getNumViews(dn.c_str()); ++i) known |= std::string(v) == config->getView(dn.c_str(), i);
  if (!known)
    throw Error(file + ": display '" + dn + "' has no view '" + v + "' (it has " +
                list_of(config->getNumViews(dn.c_str()), [&](int i) { return config->getView(dn.c_str(), i); }) + ")");
  if (config->hasRole("aces_interchange")) {
    role_ = "aces_interchange";
    impl_->to_ap0 = true;
    impl_->srgb_to_ap0 = srgb_to_ap0();
  } else if (config->hasRole("scene_linear")) {
    role_ = "scene_linear";
  } else {
    throw Error(file + ": the config has neither an aces_interchange nor a scene_linear role to take prism's linear light");
  }
  try {
    impl_->cpu = config->getProcessor(role_.c_str(), dn.c_str(), v, OCIO::TRANSFORM_DIR_FORWARD)->getDefaultCPUProcessor();
  } catch (const std::exception& e) {
    std::string what = e.what();
    for (char& c : what)
      if (c == '\n' || c == '\r') c = ' ';
    throw Error(file + ": display '" + dn + "' view '" + v + "' cannot be built (" + what.substr(0, 300) + ")");
  }
  return role_;
}

}  // namespace

OcioView::~OcioView() = default;

std::vector<float> OcioView::apply(const std::vector<float>& linear) const {
  std::vector<float> out(linear.size());
  for (size_t i = 0; i + 2 < linear.size(); i += 3) {
    Vec3 v{linear[i], linear[i + 1], linear[i + 2]};
    for (double& x : v)
      if (!std::isfinite(x)) x = 0;
    if (impl_->to_ap0) v = impl_->srgb_to_ap0 * v;
    for (int k = 0; k < 3; ++k) out[i + size_t(k)] = float(v[size_t(k)]);
  }
  try {
    OCIO::PackedImageDesc img(out.data(), long(out.size() / 3), 1, 3);
    impl_->cpu->apply(img);
  } catch (const std::exception& e) {
    throw Error(std::string("OpenColorIO: cannot apply the view (") + std::string(e.what()).substr(0, 200) + ")");
  }
  return out;
}

}  // namespace prism::render
