#include "tools/shared_options.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "common/error.h"

namespace prism::cli {

std::shared_ptr<SharedRenderOptions> add_shared_render_options(CLI::App* sub, render::RenderJob& job) {
  auto o = std::make_shared<SharedRenderOptions>();
  o->sub = sub;
  render::RenderSettings& s = job.settings;
  sub->add_option("--spp", s.spp, "samples per pixel (the most with --time-limit)")
      ->check(CLI::Range(1, 1 << 20))->capture_default_str();
  sub->add_option("--res", o->res,
                  "resolution WxH of each image (default: 640 wide, the height from the camera's aspectRatio, "
                  "else 640x360)");
  sub->add_option("--max-depth", s.max_depth, "maximum number of bounces (0: emission only; Cycles' default 12)")
      ->check(CLI::Range(0, 1000))->capture_default_str();
  sub->add_option("--seed", s.seed, "random seed (same seed: bitwise identical image)")->capture_default_str();
  sub->add_option("--threads", s.threads, "worker threads (0: all cores)")->check(CLI::Range(0, 4096))
      ->capture_default_str();
  sub->add_option("--time-limit", job.time_limit,
                  "render whole passes until SECONDS are spent (at most --spp samples if given)");
  sub->add_option("--camera", job.camera, "glTF camera index (default: the first camera, or automatic framing)");
  sub->add_option("--yfov", o->yfov,
                  "vertical field of view of the camera: 40deg, or radians (0.7 or 0.7rad)");
  sub->add_option("--fov", o->fov_degrees, "vertical field of view of the camera in degrees (as --yfov 40deg)");
  sub->add_option("--variant", job.variant, "KHR_materials_variants variant to apply, by name");
  sub->add_flag("--allow-outside-uris", job.allow_outside_uris, "let the scene reference files outside its folder");
  sub->add_option("--space", job.space,
                  "RGB space of the scene's colours: srgb | wrgb (default: the --cube's, else srgb)")
      ->check(CLI::IsMember({"srgb", "wrgb"}))->capture_default_str();
  sub->add_option("--env-strength", job.env_strength,
                  "luminance of the uniform environment of the illuminant (on by default only when the scene has no "
                  "punctual lights; giving this turns it on), or the multiplier of --env-map")
      ->capture_default_str();
  sub->add_flag("--no-env", o->no_env, "no environment light");
  sub->add_option("--env-map", job.env_map,
                  "equirectangular environment map (.exr or .hdr; Blender Cycles' orientation for the glTF); "
                  "--env-strength multiplies it");
  sub->add_option("--env-rotate", job.env_rotate,
                  "rotation of the environment map about the up axis in degrees (Blender Mapping node Z rotation)")
      ->capture_default_str();
  sub->add_flag("--env-hidden", job.env_hidden, "the environment lights the scene but camera rays see black");
  sub->add_option("--light-sampler", job.light_sampler,
                  "bvh | power: choose lights by spatial importance (light BVH) or by power alone")
      ->capture_default_str();
  sub->add_option("--integrator", job.integrator,
                  "path | bdpt: unidirectional path tracing, or bidirectional path tracing for caustics and small "
                  "lamps behind glass (docs/bdpt.md)")
      ->capture_default_str();
  sub->add_option("--exposure", job.exposure, "exposure of the previews in stops (render: added to auto-exposure)")
      ->capture_default_str();
  sub->add_option("--tonemap", job.tonemap, "tone curve of the previews: clip | aces | agx | pbr-neutral")->capture_default_str();
  sub->add_option("--spectral", job.spectral,
                  "LO:HI:STEP (nm): also write the binned spectral radiance into the EXR(s), channels S0.<nm>nm "
                  "(OpenEXR spectral layout of Fichet et al. 2021; e.g. 380:780:5 = 81 bins)");
  sub->add_option("--max-film-memory", job.max_film_mb, "limit in MB for the spectral film(s) (checked before rendering)")
      ->capture_default_str();
  return o;
}

float parse_angle(const std::string& option, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  const std::string unit = end ? std::string(end) : "";
  double rad = 0;
  if (end == text.c_str() || !std::isfinite(v)) throw Error(option + ": '" + text + "' is not an angle (e.g. 40deg)");
  if (unit == "deg" || unit == "\u00b0" || unit == "d") rad = v * M_PI / 180.0;
  else if (unit == "rad" || unit.empty()) rad = v;
  else throw Error(option + ": '" + text + "': unknown unit '" + unit + "' (deg or rad)");
  if (unit.empty() && v >= M_PI)
    throw Error(option + ": " + text + " radians is not a field of view; for degrees write " + text + "deg");
  if (!(rad > 0 && rad < M_PI)) throw Error(option + ": must be between 0 and 180deg");
  return float(rad);
}

void apply_shared_render_options(const SharedRenderOptions& o, render::RenderJob& job) {
  CLI::App* sub = o.sub;
  auto given = [&](const char* name) { return sub->get_option(name)->count() > 0; };
  if (given("--res")) {
    int w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(o.res.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w <= 0 || h <= 0 || w > 32768 || h > 32768)
      throw Error("--res: '" + o.res + "' is not WxH (1..32768, e.g. 640x360)");
    job.settings.width = w, job.settings.height = h;
    job.given.insert("res");
  } else {
    job.settings.width = 640, job.settings.height = 360;  // the height follows the camera's aspect ratio
  }
  if (given("--yfov") && given("--fov")) throw Error("--yfov and --fov exclude each other");
  if (given("--yfov")) job.yfov = parse_angle("--yfov", o.yfov);
  if (given("--fov")) job.yfov = parse_angle("--fov", std::to_string(o.fov_degrees) + "deg");
  job.environment = !o.no_env;
  job.force_environment = given("--env-strength");
  // The options a scene's "prism:render" extras may also set, by key.
  static const std::pair<const char*, const char*> kKeys[] = {
      {"--spp", "spp"},           {"--max-depth", "max_depth"}, {"--env-strength", "env_strength"},
      {"--no-env", "environment"}, {"--exposure", "exposure"},   {"--tonemap", "tonemap"},
      {"--space", "space"}};
  for (const auto& [option, key] : kKeys)
    if (given(option)) job.given.insert(key);
}

}  // namespace prism::cli
