// The canonical option string of a render job (what a partial render
// records and `prism merge` compares) and the scene's content hash.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "renderer/film/partial_exr.h"
#include "renderer/job/render_options.h"
#include "uplift/colorimetry.h"
#include "uplift/spectra_csv.h"

namespace prism::render {

namespace {

// One field of the canonical option string (floats with round-trip digits).
void field(std::string& out, const char* key, const std::string& v) { out += std::string(key) + "=" + v + ";"; }
void field(std::string& out, const char* key, double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  field(out, key, std::string(b));
}
std::string vec(const Vec3f& v) {
  char b[96];
  std::snprintf(b, sizeof b, "%.9g,%.9g,%.9g", v.x, v.y, v.z);
  return b;
}

}  // namespace

std::string image_options(const RenderJob& j) {
  const RenderSettings& s = j.settings;
  std::string o;
  field(o, "scene_index", j.scene);
  field(o, "camera", j.camera);
  field(o, "look_from", j.look_from_set ? vec(j.look_from) : "");
  field(o, "look_at", j.look_at_set ? vec(j.look_at) : "");
  field(o, "up", vec(j.up));
  field(o, "yfov", j.yfov);
  field(o, "variant", j.variant);
  field(o, "res", std::to_string(s.width) + "x" + std::to_string(s.height));
  field(o, "spp", s.spp);
  field(o, "max_depth", s.max_depth);
  field(o, "seed", double(s.seed));
  field(o, "illuminant", j.illuminant);
  // Hero wavelengths from the illuminant (base/wavelength_distribution.h),
  // stratified over a pixel's samples (base/wavelength_sequence.h): parts
  // of renders before either drew them elsewhere and are refused.
  field(o, "wavelength_sampling", "light-xyz-stratified");
  field(o, "environment", j.environment ? "1" : "0");
  field(o, "force_environment", j.force_environment ? "1" : "0");
  field(o, "env_strength", j.env_strength);
  field(o, "env_map", j.env_map);
  field(o, "env_rotate", j.env_rotate);
  field(o, "env_hidden", j.env_hidden ? "1" : "0");
  field(o, "light_sampler", j.light_sampler);
  field(o, "lighting_mode", j.lighting_mode);
  field(o, "uplift", j.uplift);
  field(o, "cube", j.cube);
  field(o, "interp", j.interp);
  field(o, "space", j.space);
  field(o, "half", j.half ? "1" : "0");
  field(o, "xyz", j.xyz ? "1" : "0");
  field(o, "white_balance", j.white_balance ? "1" : "0");
  field(o, "png", j.png ? "1" : "0");
  field(o, "exposure", j.exposure);
  field(o, "exposure_fixed", j.exposure_fixed ? "1" : "0");
  field(o, "tonemap", j.tonemap);
  field(o, "frame_time", j.frame_time);
  {
    // The animations played ("" : all; the field's old single-name form).
    std::string names;
    for (const std::string& a : j.animations) names += (names.empty() ? "" : "\x1f") + a;
    field(o, "animation", names);
  }
  // Options added later are recorded only when given, so that partial
  // renders without them keep their bytes (and merge with older parts).
  if (!j.output_space.empty()) field(o, "output_space", j.output_space);
  if (!j.white_balance_from.empty()) field(o, "white_balance_from", j.white_balance_from);
  if (j.f_number > 0) field(o, "f_number", j.f_number);
  if (j.focus_distance > 0) field(o, "focus_distance", j.focus_distance);
  if (j.focus_on) field(o, "focus_on", std::to_string(j.focus_x) + "," + std::to_string(j.focus_y));
  if (j.aperture_blades >= 0) field(o, "aperture_blades", j.aperture_blades);
  if (!std::isnan(j.aperture_rotation)) field(o, "aperture_rotation", j.aperture_rotation);
  if (j.sensor_height > 0) field(o, "sensor_height", j.sensor_height);
  if (j.transparent) field(o, "transparent", "1");
  if (j.closed_transmission != "thin") field(o, "closed_transmission", j.closed_transmission);
  if (j.integrator != "path") field(o, "integrator", j.integrator);
  if (j.ground) field(o, "ground", j.ground_height);
  if (!j.ocio_config.empty()) field(o, "ocio", j.ocio_config + "|" + j.ocio_display + "|" + j.ocio_view);
  if (j.orbit != 0) field(o, "orbit", std::to_string(j.orbit) + "@" + vec(j.orbit_axis));
  // Issue 34: the observer the film integrated against (the default CIE
  // 1931 2°, named or not, records nothing: older parts still merge). A CSV
  // also records its content hash, so the same path holding other
  // sensitivities on another machine is refused too.
  if (!j.observer.empty()) {
    const Observer obs = observer(j.observer);
    if (obs.name != "cie1931-2") {
      field(o, "observer", obs.name);  // built-ins in lower case; a CSV by its path
      const std::vector<std::string> b = builtin_observer_names();
      if (std::find(b.begin(), b.end(), obs.name) == b.end()) {
        const std::string bytes = read_text_file(j.observer, size_t(1) << 26);
        field(o, "observer_hash", hex64(hash_bytes(bytes.data(), bytes.size())));
      }
    }
  }
  return o;
}

RenderJob job_from_image_options(const std::string& options) {
  std::map<std::string, std::string> kv;
  size_t i = 0;
  while (i < options.size()) {
    const size_t semi = options.find(';', i), eq = options.find('=', i);
    if (semi == std::string::npos || eq == std::string::npos || eq > semi) break;
    kv[options.substr(i, eq - i)] = options.substr(eq + 1, semi - eq - 1);
    i = semi + 1;
  }
  auto num = [&](const char* k) { return kv.count(k) ? std::strtod(kv[k].c_str(), nullptr) : 0.0; };
  RenderJob j;
  int w = 0, h = 0;
  std::sscanf(kv["res"].c_str(), "%dx%d", &w, &h);
  j.settings.width = w, j.settings.height = h;
  j.settings.spp = int(num("spp"));
  j.illuminant = kv["illuminant"];
  j.space = kv["space"];
  j.half = kv["half"] == "1";
  j.xyz = kv["xyz"] == "1";
  j.white_balance = kv["white_balance"] == "1";
  j.png = kv["png"] == "1";
  j.exposure = float(num("exposure"));
  j.exposure_fixed = kv["exposure_fixed"] == "1";
  j.tonemap = kv["tonemap"];
  j.output_space = kv["output_space"];
  j.white_balance_from = kv["white_balance_from"];
  j.observer = kv["observer"];
  if (kv.count("ocio")) {
    const std::string& v = kv["ocio"];
    const size_t a = v.find('|'), b = v.find('|', a + 1);
    if (a != std::string::npos && b != std::string::npos)
      j.ocio_config = v.substr(0, a), j.ocio_display = v.substr(a + 1, b - a - 1), j.ocio_view = v.substr(b + 1);
  }
  return j;
}

std::string scene_hash(const Scene& scene) {
  uint64_t h = 0;
  for (const std::string& f : scene.info.files) {
    const std::string bytes = read_text_file(f, size_t(1) << 31);
    h = hash_bytes(bytes.data(), bytes.size(), h);
  }
  return hex64(h);
}

}  // namespace prism::render
