#pragma once
// The PNG preview through an OpenColorIO config's display and view
// (`--ocio-config FILE --ocio-display D --ocio-view V`, docs/display-transforms.md,
// "OpenColorIO"): prism's linear sRGB goes in as the config's
// `aces_interchange` role (ACES2065-1, Bradford D65 → ACES white) when the
// config defines it, else as its `scene_linear` role (assumed linear
// Rec.709, as Blender's and Khronos PBR Neutral's configs have it); the
// view's output is display-encoded and written as it is. OpenColorIO stays
// out of this header.
#include <memory>
#include <string>
#include <vector>

namespace prism::render {

class OcioView {
 public:
  // Loads the config and builds the processor; throws prism::Error
  // "<file>: <what is wrong>" for a config that does not load, a display
  // or view it does not have (naming those it has), or neither role.
  OcioView(const std::string& config, const std::string& display, const std::string& view);
  ~OcioView();
  // Linear sRGB pixels (3 floats each, already exposed) → display-encoded values.
  std::vector<float> apply(const std::vector<float>& linear_srgb) const;
  const std::string& input_role() const { return role_; }
  struct Impl;  // the OpenColorIO processor (opaque)

 private:
  std::shared_ptr<Impl> impl_;
  std::string role_;
};

}  // namespace prism::render
