#include "renderer/job/render_job.h"
#include "renderer/job/render_options.h"
#include "renderer/job/blender_export.h"
#include "renderer/job/scene_settings.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <thread>

#include "renderer/scene/animation.h"
#include "renderer/scene/ground.h"
#include "renderer/lights/environment_map.h"
#include "renderer/film/partial_exr.h"
#include "renderer/film/image_io.h"
#include "renderer/film/ocio_view.h"
#include "renderer/film/output_space.h"
#include "renderer/job/interrupt.h"
#include "renderer/integrator/bdpt_integrator.h"
#include "renderer/integrator/coverage.h"
#include "renderer/integrator/render_loop.h"
#include "renderer/film/spectral_exr.h"
#include "renderer/film/tonemap.h"
#include "common/error.h"
#include "common/text.h"
#include "uplift/camera_fit.h"
#include "uplift/spectra_csv.h"
#include "uplift/illuminant.h"
#include "uplift/rgb_space.h"
#include "uplift/uplifter.h"

namespace prism::render {

size_t peak_memory_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return size_t(u.ru_maxrss) * 1024;  // Linux reports kilobytes
}

namespace {

std::string png_path_for(const std::string& exr) {
  std::filesystem::path p(exr);
  p.replace_extension(".png");
  return p.string();
}

// -o OUT.png: the preview alone, no EXR.
bool png_only(const RenderJob& job) { return ascii_lower(std::filesystem::path(job.output).extension().string()) == ".png"; }

double encode_srgb(double v) { return rgb_space(RgbSpaceId::SRGB).encode(v); }
double identity_encode(double v) { return v; }

// The RGBA preview of a film with alpha: the colour un-premultiplied where
// anything covers the pixel, exposed over the pixels that show some light
// (the transparent ones and a shadow catcher's, black with partial alpha,
// would pull the log-average down) and are mostly covered (a catcher's
// reflections over a faint shadow, divided by its small alpha, would too;
// docs/compositing.md), tone-mapped, encoded.
std::string encode_preview_rgba(const std::string& path, int w, int h, const std::vector<float>& premultiplied,
                                const std::vector<float>& alpha, PreviewSettings preview) {
  constexpr float kCovered = 1e-3f, kMostly = 0.5f;
  std::vector<float> straight(premultiplied.size(), 0.0f), covered, mostly;
  for (size_t i = 0; i < alpha.size(); ++i)
    if (alpha[i] > kCovered) {
      const float* p = &premultiplied[3 * i];
      for (int k = 0; k < 3; ++k) straight[3 * i + size_t(k)] = p[k] / alpha[i];
      if (p[0] + p[1] + p[2] > 0) {
        covered.insert(covered.end(), &straight[3 * i], &straight[3 * i] + 3);
        if (alpha[i] >= kMostly) mostly.insert(mostly.end(), &straight[3 * i], &straight[3 * i] + 3);
      }
    }
  preview.exposure =
      std::log2(preview_scale(!mostly.empty() ? mostly : covered.empty() ? straight : covered, preview));
  preview.auto_exposure = false;
  return encode_png_rgba(path, w, h, tonemap_preview(straight, preview), alpha, &encode_srgb);
}

// Film XYZ → an --output-space: white-balanced from the illuminant's white,
// else from D65 (the white prism's sRGB output is relative to: a D65-lit
// white is (1, 1, 1) in every RGB space, as OCIO's ACES transforms have
// it), XYZ unadapted (docs/display-transforms.md, "Output spaces").
Mat3 film_to_output_space(const OutputSpace& s, bool white_balance, const Vec3& white) {
  if (s.xyz && !white_balance) return s.xyz_to_rgb;
  return output_space_matrix(s, white_balance ? white : d65_white_xyz());
}

}  // namespace

void fit_to_camera_aspect(RenderJob& job, const Scene& scene) {
  if (job.given.count("res")) return;
  const CameraDesc cam = choose_camera(job, scene);
  if (cam.aspect > 0 && std::isfinite(cam.aspect))
    job.settings.height = std::clamp(int(std::lround(double(job.settings.width) / double(cam.aspect))), 1, 32768);
}

CameraDesc choose_camera(const RenderJob& job, const Scene& scene) {
  const float aspect = float(job.settings.width) / float(job.settings.height);
  CameraDesc cam;
  if (job.look_from_set) {
    const Vec3f at = job.look_at_set ? job.look_at : (scene.bounds.empty() ? Vec3f{0, 0, 0} : scene.bounds.center());
    cam = look_at_camera(job.look_from, at, job.up, job.yfov > 0 ? job.yfov : 0.8f);
  } else if (job.camera >= 0) {
    if (size_t(job.camera) >= scene.cameras.size())
      throw Error(job.scene_path + ": --camera " + std::to_string(job.camera) + " does not exist (the scene has " +
                  std::to_string(scene.cameras.size()) + " cameras)");
    cam = scene.cameras[size_t(job.camera)];
  } else {
    // The first camera the chosen scene places (a file's cameras may
    // belong to its other scenes), else automatic framing.
    const CameraDesc* first = nullptr;
    for (const CameraDesc& c : scene.cameras)
      if (c.placed && c.usable && !first) first = &c;
    cam = first ? *first : frame_bounds(scene.bounds, aspect);
  }
  if (job.yfov > 0 && !job.look_from_set) {
    if (cam.projection != Projection::Perspective) throw Error("--yfov: the camera is orthographic");
    cam.yfov = job.yfov;
  }
  return cam;
}

ThinLens choose_lens(const RenderJob& job, const CameraDesc& cam, const Scene& scene, const RayTracer& tracer) {
  ThinLens lens;
  const float n = job.f_number > 0 ? job.f_number : cam.f_number;
  if (!(n > 0)) return lens;  // a pinhole
  if (cam.projection != Projection::Perspective)
    throw Error("--aperture: the camera is orthographic (a thin lens needs a focal length from yfov)");
  const float sensor = job.sensor_height > 0 ? job.sensor_height : cam.sensor_height > 0 ? cam.sensor_height : 24.0f;
  lens.radius = focal_length_m(cam.yfov, sensor) / (2 * n);
  lens.blades = job.aperture_blades >= 0 ? job.aperture_blades : cam.aperture_blades;
  lens.rotation = (std::isnan(job.aperture_rotation) ? cam.aperture_rotation : job.aperture_rotation) * kPi / 180.0f;
  const Camera pinhole(cam, job.settings.width, job.settings.height);
  if (job.focus_on) {
    // The depth, along the view axis, of what the pixel's centre sees.
    const Ray r = pinhole.generate(job.focus_x + 0.5f, job.focus_y + 0.5f);
    Hit hit;
    if (!tracer.intersect(r, hit))
      throw Error("--focus-on " + std::to_string(int(job.focus_x)) + "," + std::to_string(int(job.focus_y)) +
                  ": the camera ray through that pixel hits nothing");
    lens.focus_distance = hit.t * dot(r.d, pinhole.forward());
  } else if (job.focus_distance > 0) {
    lens.focus_distance = job.focus_distance;
  } else if (cam.focus_distance > 0) {
    lens.focus_distance = cam.focus_distance;
  } else {
    const Vec3f c = scene.bounds.empty() ? Vec3f{0, 0, 0} : scene.bounds.center();
    lens.focus_distance = std::max(dot(c - pinhole.origin(), pinhole.forward()), 1e-3f);
  }
  return lens;
}

std::string write_film_outputs(const RenderJob& job, const Film& film, int spp, const SpectralFilm* spectral,
                               const AovImages* aov, const std::vector<unsigned char>& key_mask,
                               const std::vector<uint32_t>* pixel_spp) {
  if (job.output.empty()) return "";
  const RenderSettings& s = job.settings;
  const RgbSpace& space = rgb_space(job.space);
  const std::string& wb_from = job.white_balance_from.empty() ? job.illuminant : job.white_balance_from;
  const Vec3 white = Colorimeter(illuminant(wb_from)).white();
  PreviewSettings preview;
  preview.curve = parse_tone_curve(ascii_lower(job.tonemap));
  preview.auto_exposure = !job.exposure_fixed;
  preview.exposure = job.exposure;
  if (preview.auto_exposure && job.png) preview.key_mask = key_mask;
  const RgbSpace* target = job.xyz ? nullptr : &space;
  // --output-space: the named space (film/output_space.h); without it the
  // scene space (or XYZ) as before.
  const OutputSpace* out_space = job.output_space.empty() ? nullptr : &output_space(job.output_space);
  const bool alpha = !film.alpha.empty();
  const std::vector<float> pixels = transform_pixels(
      film, out_space ? film_to_output_space(*out_space, job.white_balance, white) : output_matrix(target, job.white_balance, white));
  const Chromaticities chroma =
      out_space ? out_space->chromaticities()
                : job.xyz ? xyz_chromaticities() : (space.id == RgbSpaceId::SRGB ? srgb_chromaticities() : wrgb_chromaticities());
  // What the header records beyond the image (issue 32): the white balance
  // and the output space, only when asked for (other files stay as they were).
  std::vector<std::pair<std::string, std::string>> records;
  if (job.white_balance)
    records.push_back({"prism:white_balance", wb_from + " -> " + (out_space ? out_space->name : job.xyz ? "xyz" : space.name) +
                                                  " white (Bradford)"});
  if (out_space) records.push_back({"prism:output_space", out_space->name});
  if (!job.observer.empty()) {
    const Observer obs = observer(job.observer);
    records.push_back({"prism:observer", obs.name});
    if (obs.camera) {
      records.push_back({"prism:camera_rgb", "R, G, B are the raw responses of the camera sensitivities " + obs.name +
                                                 " (not XYZ; the chromaticities attribute is XYZ's convention)"});
      records.push_back({"prism:camera_to_xyz", fit_camera_to_xyz(obs, illuminant(job.illuminant)).describe(job.illuminant)});
    }
  }
  if (!records.empty()) records.push_back({"prism:illuminant", job.illuminant});
  if (alpha) records.push_back({"prism:alpha", "coverage; RGB premultiplied; glass transparent by its transmittance"});
  if (job.integrator == "bdpt") records.push_back({"prism:integrator", "bdpt"});
  // The PNG preview (always display-referred sRGB) is tone-mapped and
  // encoded on its own thread while the EXR is written, and written only
  // after the EXR was (no preview without its image).
  std::exception_ptr png_failed;
  std::string png_bytes;
  std::thread png;
  if (job.png)
    png = std::thread([&] {
      try {
        const std::vector<float> linear =
            (job.xyz || space.id != RgbSpaceId::SRGB || out_space)
                ? transform_pixels(film, output_matrix(&rgb_space(RgbSpaceId::SRGB), job.white_balance, white))
                : pixels;
        if (!job.ocio_config.empty()) {
          // The config's view takes the exposed linear light and encodes it.
          const OcioView ocio(job.ocio_config, job.ocio_display, job.ocio_view);
          std::vector<float> exposed(linear);
          const float scale = preview_scale(linear, preview);
          for (float& v : exposed) v *= scale;
          png_bytes = encode_png(png_path_for(job.output), s.width, s.height, ocio.apply(exposed), 0.0f, &identity_encode);
        } else if (alpha) png_bytes = encode_preview_rgba(png_path_for(job.output), s.width, s.height, linear, film.alpha, preview);
        else
          png_bytes = encode_png(png_path_for(job.output), s.width, s.height, tonemap_preview(linear, preview), 0.0f,
                                 &encode_srgb);
      } catch (...) {
        png_failed = std::current_exception();
      }
    });
  std::exception_ptr exr_failed;
  try {
    std::vector<float> spp_layer;
    if (png_only(job)) {
      // -o OUT.png: the preview is the output.
    } else if (spectral || aov || !records.empty() || pixel_spp) {
      // One file: R, G, B (the preview the spectral layout asks for), the
      // S0.<λ>nm bins, the AOV layers, the adaptive render's spp.
      ExrOutput exr;
      exr.width = s.width, exr.height = s.height;
      exr.has_chromaticities = true;
      exr.chromaticities = chroma;
      if (spectral || aov) exr.strings.push_back({"prism:spp", std::to_string(spp)});
      else if (spp > 0) exr.ints.push_back({kSppAttribute, spp});
      for (const auto& r : records) exr.strings.push_back(r);
      for (int c = 0; c < 3; ++c) exr.channels.push_back({std::string(1, "RGB"[c]), pixels.data() + c, 3, job.half});
      if (alpha) exr.channels.push_back({"A", film.alpha.data(), 1, job.half});
      if (spectral) add_spectral_layout(exr, *spectral);
      if (aov) add_aov_layers(exr, *aov, job.half);
      if (pixel_spp) {
        // Float: exact for counts below 2^24.
        spp_layer.assign(pixel_spp->begin(), pixel_spp->end());
        exr.channels.push_back({"spp", spp_layer.data(), 1, false});
        uint64_t total = 0;
        uint32_t least = UINT32_MAX;
        for (uint32_t c : *pixel_spp) total += c, least = std::min(least, c);
        char b[64];
        std::snprintf(b, sizeof b, "%.6g", double(total) / double(std::max<size_t>(pixel_spp->size(), 1)));
        exr.strings.push_back({"prism:spp_mean", b});
        exr.strings.push_back({"prism:spp_min", std::to_string(least)});
        exr.strings.push_back({"prism:spp_max", std::to_string(spp)});
        std::snprintf(b, sizeof b, "%.9g", job.settings.noise_threshold);
        exr.strings.push_back({"prism:noise_threshold", b});
      }
      write_exr_channels(job.output, exr);
    } else {
      write_exr(job.output, s.width, s.height, pixels, chroma, job.half, spp);
    }
  } catch (...) {
    exr_failed = std::current_exception();
  }
  if (png.joinable()) png.join();
  if (exr_failed) std::rethrow_exception(exr_failed);
  if (png_failed) std::rethrow_exception(png_failed);
  if (png_only(job)) {
    write_file_atomically(job.output, png_bytes);
    return job.output;
  }
  std::string written = job.output;
  if (job.png) {
    write_file_atomically(png_path_for(job.output), png_bytes);
    written += ", " + png_path_for(job.output);
  }
  return written;
}

namespace {

// Every option checked before any work (a mistake costs no scene load).
void check_job(const RenderJob& job) {
  const RenderSettings& s = job.settings;
  const bool partial = job.sample_end > 0;
  if (partial) {
    if (job.sample_begin < 0 || job.sample_end <= job.sample_begin || job.sample_end > s.spp)
      throw Error("--samples: " + std::to_string(job.sample_begin) + ":" + std::to_string(job.sample_end) +
                  " is not a non-empty range inside [0, --spp " + std::to_string(s.spp) + "]");
    if (!job.spectral.empty() || !job.aov.empty())
      throw Error("--samples: spectral films and AOVs are not split across partial renders (render them whole)");
    if (job.time_limit > 0 || job.checkpoint > 0) throw Error("--samples: a partial render has no time limit or checkpoints");
    if (job.output.empty()) throw Error("--samples: needs -o PART.exr");
  }
  if (s.noise_threshold != 0) {
    if (!(s.noise_threshold > 0) || !std::isfinite(s.noise_threshold))
      throw Error("--noise-threshold: must be a positive relative error (e.g. 0.01)");
    // Refused rather than split: a pixel's stop decision needs all of its
    // samples so far, which a part of a split does not have.
    if (partial)
      throw Error("--samples: adaptive sampling (--noise-threshold) decides from every sample a pixel has, which a part "
                  "does not have; render adaptive images whole");
    if (!job.spectral.empty()) throw Error("--noise-threshold: spectral films are rendered at a fixed --spp");
    if (s.min_spp < 1) throw Error("--min-spp: must be at least 1");
  }
  if (s.width <= 0 || s.height <= 0 || s.width > 32768 || s.height > 32768)
    throw Error("--res: " + std::to_string(s.width) + "x" + std::to_string(s.height) + " is not a valid resolution");
  if (s.spp <= 0) throw Error("--spp: must be at least 1");
  if (s.max_depth < 0) throw Error("--max-depth: must not be negative");
  if (!std::isfinite(job.env_strength) || job.env_strength < 0) throw Error("--env-strength: must be >= 0");
  if (!std::isfinite(job.env_rotate)) throw Error("--env-rotate: must be a finite angle in degrees");
  if (!std::isfinite(job.exposure)) throw Error("--exposure: must be finite");
  if (!(job.time_limit >= 0) || !std::isfinite(job.time_limit)) throw Error("--time-limit: must be >= 0 seconds");
  if (!(job.checkpoint >= 0) || !std::isfinite(job.checkpoint)) throw Error("--checkpoint: must be >= 0 seconds");
  if (job.checkpoint > 0 && job.output.empty()) throw Error("--checkpoint needs an output file");
  parse_tone_curve(ascii_lower(job.tonemap));  // a bad --tonemap is refused before any work
  if (!job.output_space.empty()) {
    output_space(job.output_space);
    if (job.xyz) throw Error("--xyz and --output-space exclude each other (--output-space xyz writes XYZ)");
  }
  if (!job.ocio_config.empty()) OcioView(job.ocio_config, job.ocio_display, job.ocio_view);  // refused before any work
  else if (!job.ocio_display.empty() || !job.ocio_view.empty())
    throw Error("--ocio-display and --ocio-view need --ocio-config FILE");
  if (!std::isfinite(job.f_number) || job.f_number < 0)
  {
    char v[32];
    std::snprintf(v, sizeof v, "%g", double(job.f_number));
    throw Error(std::string("--aperture: the f-number must be positive (e.g. 2.8), not ") + v);
  }
  if (!std::isfinite(job.focus_distance) || job.focus_distance < 0)
    throw Error("--focus-distance: must be a positive distance in metres");
  if (job.focus_on && job.focus_distance > 0) throw Error("--focus-on and --focus-distance exclude each other");
  if (job.focus_on && (!(job.focus_x >= 0) || !(job.focus_y >= 0) || job.focus_x >= float(s.width) ||
                       job.focus_y >= float(s.height)))
    throw Error("--focus-on: pixel " + std::to_string(int(job.focus_x)) + "," + std::to_string(int(job.focus_y)) +
                " is outside the " + std::to_string(s.width) + "x" + std::to_string(s.height) + " image");
  if (job.aperture_blades > 64) throw Error("--aperture-blades: at most 64");
  if (!std::isnan(job.aperture_rotation) && !std::isfinite(job.aperture_rotation))
    throw Error("--aperture-rotation: must be a finite angle in degrees");
  if (!std::isfinite(job.sensor_height) || job.sensor_height < 0 || job.sensor_height > 1e4f)
    throw Error("--sensor-height: must be a positive height in mm (e.g. 24)");
  if (!job.white_balance_from.empty()) {
    if (!job.white_balance) throw Error("--white-balance: an illuminant to balance from needs white balancing on");
    illuminant(job.white_balance_from);  // a bad name is refused before any work
  }
  parse_light_selection(job.light_sampler);
  if (job.integrator != "path" && job.integrator != "bdpt")
    throw Error("--integrator: '" + job.integrator + "' is not one of path, bdpt");
  if (job.integrator == "bdpt") {
    // What light tracing's splats do not feed yet (docs/bdpt.md), one line each.
    if (!job.spectral.empty()) throw Error("--integrator bdpt: --spectral films are not supported");
    if (job.transparent) throw Error("--integrator bdpt: --transparent (film alpha) is not supported");
  }
  if (const std::string e = lighting_options_error(job.lighting_mode, job.closed_transmission); !e.empty()) throw Error(e);
  if (job.look_from_set && job.camera >= 0) throw Error("--camera and --look-from exclude each other");
  if (job.look_at_set && !job.look_from_set) throw Error("--look-at needs --look-from");
  if (!(job.yfov >= 0 && job.yfov < 3.14159f)) throw Error("--yfov: must be in (0, pi) radians");
  if (!job.output.empty()) {
    const std::string ext = ascii_lower(std::filesystem::path(job.output).extension().string());
    if (ext != ".exr" && ext != ".png")
      throw Error(job.output + ": the output must be an OpenEXR file (.exr), or a .png for the preview alone");
    if (ext == ".png") {
      if (!job.png) throw Error(job.output + ": --no-png with a .png output would write nothing");
      if (partial) throw Error(job.output + ": a partial render (--samples) is an OpenEXR file (.exr)");
      if (!job.spectral.empty() || !job.aov.empty())
        throw Error(job.output + ": --spectral and --aov write EXR layers; give -o OUT.exr");
      if (job.xyz || job.half) throw Error(job.output + ": --xyz and --half are EXR options; give -o OUT.exr");
    }
    const auto dir = std::filesystem::path(job.output).parent_path();
    std::error_code ec;
    if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
      throw Error(job.output + ": the folder " + dir.string() + " does not exist");
  }
}

// The uplifter a job names (or its override); `owned` keeps a loaded one.
// A --cube's file says its RGB space: without --space the scene's space is
// the cube's (job.space is set to it).
const Uplifter& choose_uplifter(RenderJob& job, std::unique_ptr<Uplifter>& owned) {
  const Uplifter* up = job.uplifter_override;
  if (!up) {
    std::string name = job.cube;
    if (name.empty()) {
      const std::string u = ascii_lower(job.uplift);
      if (u == "moment") {
        if (rgb_space(job.space).id != RgbSpaceId::SRGB)
          throw Error("--uplift moment: the built-in moment cube is for srgb; pass --cube FILE for " + job.space);
        name = "builtin-moment-srgb";
      } else if (u == "sigmoid") {
        name = std::string("builtin-sigmoid-") + rgb_space(job.space).name;
      } else {
        throw Error("--uplift: '" + job.uplift + "' is not one of moment, sigmoid");
      }
    }
    const std::string interp = ascii_lower(job.interp);
    if (interp != "coeff" && interp != "spectral") throw Error("--interp: '" + job.interp + "' is not one of coeff, spectral");
    owned = load_uplifter(name, interp == "coeff" ? Interpolation::Coefficients : Interpolation::Spectra);
    up = owned.get();
    if (!job.cube.empty() && !job.given.count("space")) job.space = rgb_space(up->space()).name;
  }
  const RgbSpace& space = rgb_space(job.space);
  if (up->space() != space.id)
    throw Error((job.cube.empty() ? std::string("uplifter") : job.cube) + ": the cube is for " +
                rgb_space(up->space()).name + " but the scene space is " + space.name + " (--space)");
  return *up;
}

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// What every frame of a job shares: loaded once.
struct LoadedJob {
  const Uplifter* up = nullptr;
  const Illuminant* il = nullptr;
  SpectralContext ctx;
  const EnvironmentMap* env_map = nullptr;
  Scene* scene = nullptr;
  const RayTracer* tracer = nullptr;
  bool spectral = false;
  SpectralBins bins;
  size_t spectral_bytes = 0;
  AovSet aovs;
  bool catcher = false;  // a material is a shadow catcher: the film has alpha
  std::string notes;     // what the summary says about the scene's reading (blender_export.h)
};

// One frame of a loaded job (job.frame_time already posed): lights, the
// integrator and the camera for this pose, the passes, the outputs.
RenderOutcome render_frame(const RenderJob& job, const LoadedJob& L, double load_seconds, double build_seconds) {
  const RenderSettings& s = job.settings;
  const Scene& scene = *L.scene;
  const bool partial = job.sample_end > 0;
  const bool spectral = L.spectral;
  RenderOutcome out;
  out.load_seconds = load_seconds;
  out.texture_bytes = scene.texture_bytes();
  out.geometry_bytes = scene.geometry_bytes();

  CameraDesc camera_desc = choose_camera(job, scene);
  if (job.orbit != 0)
    camera_desc = orbit_camera(camera_desc, scene.bounds.empty() ? Vec3f{0, 0, 0} : scene.bounds.center(), job.orbit_axis,
                               job.orbit);
  const Camera camera(camera_desc, s.width, s.height, choose_lens(job, camera_desc, scene, *L.tracer));
  auto t0 = Clock::now();
  // The pixels of the scene's geometry, the preview's exposure key.
  const std::vector<unsigned char> key_mask =
      job.png && !job.exposure_fixed ? camera_coverage(*L.tracer, camera, s.width, s.height)
                                                 : std::vector<unsigned char>{};
  out.key_mask = key_mask;
  const bool env = job.environment && (job.force_environment || L.env_map || scene.lights.empty());
  const Vec3f viewer = camera.origin();
  const LightSet lights(scene, L.ctx, env, job.env_strength, L.env_map, job.env_hidden || job.transparent || L.catcher,
                        parse_light_selection(job.light_sampler), &viewer);
  // The illuminant below 360 nm, for fluorescent layers (docs/fluorescence.md).
  const UltravioletTail uv(*L.il);
  const PathIntegrator integrator(scene, *L.tracer, lights, L.ctx, s.max_depth, &uv);
  std::unique_ptr<BdptIntegrator> bdpt;
  if (job.integrator == "bdpt") {
    if (L.catcher) throw Error(job.scene_path + ": --integrator bdpt does not render shadow catchers");
    if (integrator.multi().fluorescent())
      throw Error(job.scene_path + ": --integrator bdpt does not render fluorescent materials (prism:fluorescence); use --integrator path");
    const CameraImportance importance(camera_desc, s.width, s.height, camera.lens());
    if (!importance.supported())
      throw Error("--integrator bdpt: only perspective cameras (no orthographic camera)");
    bdpt = std::make_unique<BdptIntegrator>(scene, *L.tracer, lights, L.ctx, L.env_map, importance, s.max_depth);
  }
  out.build_seconds = build_seconds + seconds_since(t0);
  if (spectral) out.spectral = SpectralFilm(s.width, s.height, L.bins);
  std::string written;
  // EXR (linear, unscaled) and PNG preview of a film of `spp` samples;
  // each file is replaced atomically, so a checkpoint is always readable.
  // with_layers: the spectral bins and AOVs too (the final write; checkpoints
  // hold the beauty pass only).
  const std::vector<uint32_t>* pixel_spp = nullptr;  // set after an adaptive render
  auto write_outputs = [&](const Film& film, int spp, bool with_layers) {
    written = write_film_outputs(job, film, spp, with_layers && spectral ? &out.spectral : nullptr,
                                 with_layers && L.aovs.any() ? &out.aov : nullptr, key_mask,
                                 with_layers ? pixel_spp : nullptr);
  };

  PassControl control;
  control.time_limit = job.time_limit;
  control.checkpoint_interval = job.checkpoint;
  control.alpha = job.transparent || L.catcher;
  control.catcher = L.catcher;
  if (job.checkpoint > 0) control.checkpoint = [&](const std::vector<Film>& films, int spp) { write_outputs(films[0], spp, false); };
  std::unique_ptr<InterruptHandler> signals;
  if (job.handle_signals) {
    InterruptHandler::clear();
    signals = std::make_unique<InterruptHandler>();
    control.stop = &InterruptHandler::requested();
  }
  if (job.stop) control.stop = job.stop;
  control.fraction = job.progress;
  std::vector<SpectralFilm> spectral_films;
  if (spectral) {
    spectral_films.push_back(std::move(out.spectral));
    control.spectral = &spectral_films;
  }
  PassReport report;
  auto passes = [&](const RenderSettings& rs) {
    return bdpt ? render_passes(*bdpt, camera, rs, control, out.stats, report)
                : render_passes(integrator.multi(), camera, rs, control, out.stats, report);
  };
  if (partial) {
    RenderSettings range = s;
    range.first_sample = job.sample_begin;
    range.spp = job.sample_end;
    std::vector<SampleSums> sums;
    control.sums = &sums;
    out.film = std::move(passes(range)[0]);
    if (report.stopped)
      throw Error("--samples " + std::to_string(job.sample_begin) + ":" + std::to_string(job.sample_end) +
                  ": stopped before the range was rendered; no partial EXR written");
    PartialHeader h;
    h.seed = s.seed;
    h.first = job.sample_begin, h.end = job.sample_end, h.spp = s.spp;
    h.width = s.width, h.height = s.height;
    h.scene_hash = scene_hash(scene);
    h.options = image_options(job);
    h.options_hash = hex64(hash_bytes(h.options.data(), h.options.size()));
    h.build = build_arch();
    h.key_mask = key_mask;  // the merge's preview keys on the same pixels
    write_partial_exr(job.output, h, sums[0]);
    out.spp = report.spp;
    out.last_pass_seconds = report.last_pass_seconds;
    char line[512];
    std::snprintf(line, sizeof line, "rendered samples %d:%d of %d at %dx%d in %.2f s (load %.2f s, BVH %.2f s) -> %s",
                  job.sample_begin, job.sample_end, s.spp, s.width, s.height, out.stats.seconds, out.load_seconds,
                  out.build_seconds, job.output.c_str());
    out.summary = line;
    return out;
  }
  out.film = std::move(passes(s)[0]);
  out.spp = report.spp;
  out.last_pass_seconds = report.last_pass_seconds;
  if (spectral) out.spectral = std::move(spectral_films[0]);
  signals.reset();
  if (L.aovs.any()) {
    t0 = Clock::now();
    const Mat3 identity = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    const RgbSpace& space = rgb_space(job.space);
    out.aov = render_aovs(scene, *L.tracer, camera, L.ctx, s, L.aovs, job.xyz ? space.rgb_to_xyz : identity);
    out.aov_seconds = seconds_since(t0);
  }
  if (s.noise_threshold > 0) {
    out.pixel_spp = std::move(report.pixel_spp);
    pixel_spp = &out.pixel_spp;
  }
  t0 = Clock::now();
  write_outputs(out.film, report.spp, true);
  out.write_seconds = seconds_since(t0);
  out.stopped = report.stopped && job.stop;
  if (report.stopped && !job.stop)
    throw Error(std::string("interrupted by ") + InterruptHandler::signal_name() + " after " +
                std::to_string(report.spp) + " of " + std::to_string(s.spp) + " spp" +
                (written.empty() ? std::string() : "; wrote " + written));
  std::string extra, adaptive;
  if (spectral) {
    char b[160];
    std::snprintf(b, sizeof b, ", spectral film %d bins %g-%g nm: %.1f MB", L.bins.count, L.bins.lo, L.bins.hi,
                  double(L.spectral_bytes) / 1048576.0);
    extra += b;
  }
  if (L.aovs.any()) {
    char b[160];
    std::snprintf(b, sizeof b, ", AOVs %.2f s: %.1f MB", out.aov_seconds, double(out.aov.bytes()) / 1048576.0);
    extra += b;
  }
  if (s.noise_threshold > 0) {
    char b[200];
    std::snprintf(b, sizeof b, " (adaptive, noise threshold %g: mean %.1f, min %d, max %d spp)", s.noise_threshold,
                  report.spp_mean, report.spp_min, report.spp);
    adaptive = b;
  }
  char line[1024];
  const double secs = std::max(out.stats.seconds, 1e-9);
  std::snprintf(line, sizeof line,
                "rendered %dx%d at %d spp%s%s in %.2f s: %.3g Msamples/s, %.3g Mrays/s, peak memory %.0f MB "
                "(textures %.0f MB + geometry %.1f MB)%s, load %.2f s, BVH %.2f s, %s, %s",
                s.width, s.height, report.spp, adaptive.c_str(), report.out_of_time ? " (time limit)" : out.stopped ? " (stopped)" : "", out.stats.seconds, double(out.stats.samples) / secs / 1e6,
                double(out.stats.rays) / secs / 1e6, double(peak_memory_bytes()) / 1048576.0,
                double(out.texture_bytes) / 1048576.0, double(out.geometry_bytes) / 1048576.0, extra.c_str(), out.load_seconds,
                out.build_seconds, L.il->name.c_str(),
                L.up->describe().c_str());
  out.summary = line + L.notes + (written.empty() ? "" : " -> " + written);
  return out;
}

}  // namespace

RenderOutcome run_render_sequence(const RenderJob& asked, const std::vector<FrameRequest>& frames,
                                  const std::function<void(size_t, const RenderOutcome&)>& done) {
  check_job(asked);
  RenderJob job = asked;  // + the scene's own settings, once it is loaded
  std::string film_observer;
  {
    // Issue 34: the observer of the film (every job sets it: a previous
    // job's choice must not leak into this one).
    const Observer obs = job.observer.empty() ? cie1931() : observer(job.observer);
    if (obs.camera) {
      if (!job.output_space.empty()) throw Error("--observer " + job.observer + ": a camera writes its raw RGB; --output-space does not apply");
      job.xyz = true;
    }
    CmfTable::use(obs);
    film_observer = obs.name;
  }
  const RenderSettings& s = job.settings;
  LoadedJob L;
  // Spectral film and AOVs: parsed, and the film's memory checked, before
  // anything is loaded or allocated.
  if (!job.spectral.empty()) {
    L.spectral = true;
    L.bins = SpectralBins::parse(job.spectral);
    L.spectral_bytes = SpectralFilm::bytes_for(s.width, s.height, L.bins.count);
    if (!(job.max_film_mb > 0) || double(L.spectral_bytes) > job.max_film_mb * 1048576.0) {
      char msg[256];
      std::snprintf(msg, sizeof msg,
                    "--spectral %s: the spectral film of %dx%d pixels x %d bins needs %.0f MB, above the limit of %.0f MB "
                    "(--max-film-memory)",
                    job.spectral.c_str(), s.width, s.height, L.bins.count, double(L.spectral_bytes) / 1048576.0,
                    job.max_film_mb);
      throw Error(msg);
    }
  }
  if (!job.aov.empty()) L.aovs = AovSet::parse(job.aov);
  // A sequence is an animation (every frame has a time) or a turntable at
  // the rest pose (none has).
  for (const FrameRequest& f : frames)
    if (std::isnan(f.time) != std::isnan(frames[0].time)) throw Error("a frame of the sequence has no time");

  // Colour set-up first: a bad cube or illuminant should not cost a scene load.
  const Illuminant il = illuminant(job.illuminant);
  const EmissionSpectrum emission(il);
  std::unique_ptr<Uplifter> owned;
  L.up = &choose_uplifter(job, owned);
  // Issue 34: a cube fitted for another observer than the film's (the
  // cube's header records it; older and built-in cubes: CIE 1931 2°).
  if (L.up->fitted_observer() != film_observer)
    std::fprintf(stderr, "prism: warning: the cube is fitted for the %s observer, the render integrates %s\n",
                 L.up->fitted_observer().c_str(), film_observer.c_str());
  const RgbSpace& space = rgb_space(job.space);
  L.il = &il;
  L.ctx = SpectralContext{L.up, &emission};

  auto t0 = Clock::now();
  std::unique_ptr<EnvironmentMap> env_map;
  if (!job.env_map.empty() && job.environment) {
    // A spectral map is sampled by its Y under the film's observer (docs/spectral-inputs.md).
    const Observer obs = job.observer.empty() ? cie1931() : observer(job.observer);
    env_map = load_environment_map(job.env_map, job.env_strength, job.env_rotate, &obs.y);
  }
  L.env_map = env_map.get();
  LoadOptions lo;
  lo.scene = job.scene;
  lo.allow_outside_uris = job.allow_outside_uris;
  lo.variant = job.variant;
  lo.space = &space;
  lo.closed_transmission_solid = job.closed_transmission == "solid";
  Scene scene = load_gltf(job.scene_path, lo);
  // Blender's files: its lamp balance unless --lighting-mode says otherwise,
  // and its closed glass named (blender_export.h).
  for (const std::string& n : {lighting_mode_note(job.lighting_mode, scene), closed_glass_note(scene.info)})
    if (!n.empty()) L.notes += "; " + n;
  job.lighting_mode = resolve_lighting_mode(job.lighting_mode, scene.info);
  L.scene = &scene;
  if (job.ground) add_ground(scene, job.ground_height);
  L.catcher = std::any_of(scene.materials.begin(), scene.materials.end(), [](const Material& m) { return m.shadow_catcher; });
  apply_lighting_mode(scene, job.lighting_mode);
  // The frames to render: the job itself, or the sequence.
  std::vector<FrameRequest> todo = frames;
  if (todo.empty()) todo.push_back({job.frame_time, job.output});
  const bool animated = !std::isnan(todo[0].time);
  std::vector<int> playing;
  if (animated) {
    if (scene.animations.empty()) throw Error(job.scene_path + ": --frame-time/--frame: the scene has no animations");
    playing = choose_animations(scene, job.animations);
    for (const std::string& c : animation_conflicts(scene, playing))
      scene.warnings.push_back(job.scene_path + ": " + c);
    pose_scene(scene, playing, todo[0].time);
  } else if (!job.animations.empty()) {
    throw Error("--animation needs --frame-time or --frame");
  }
  // The scene's own settings (extras "prism:render") for the options the
  // command line did not give, and the camera's aspect ratio without --res.
  const std::string scene_settings = apply_scene_settings(job, scene);
  fit_to_camera_aspect(job, scene);
  check_job(job);
  if (L.spectral) {
    L.spectral_bytes = SpectralFilm::bytes_for(s.width, s.height, L.bins.count);
    if (double(L.spectral_bytes) > job.max_film_mb * 1048576.0)
      throw Error("--spectral " + job.spectral + ": the spectral film of " + std::to_string(s.width) + "x" +
                  std::to_string(s.height) + " pixels is above the limit of --max-film-memory");
  }
  for (const std::string& w : scene.warnings) std::fprintf(stderr, "prism: warning: %s\n", w.c_str());
  if (animated) {
    // Which animations play, over which times (one line, once per run).
    std::string list;
    float lo = INFINITY, hi = -INFINITY;
    for (int a : playing) {
      const Animation& an = scene.animations[size_t(a)];
      char b[64];
      std::snprintf(b, sizeof b, " %.3g-%.3g s", double(an.start), double(an.end));
      list += (list.empty() ? "" : ", ") + std::to_string(a) + " '" + an.name + "'" + b;
      lo = std::min(lo, an.start), hi = std::max(hi, an.end);
    }
    std::fprintf(stderr, "prism: %s: playing %zu of %zu animations (%.3g-%.3g s): %s\n", job.scene_path.c_str(),
                 playing.size(), scene.animations.size(), double(lo), double(hi), list.c_str());
  }
  if (!scene_settings.empty())
    std::fprintf(stderr, "prism: %s: the scene's settings (prism:render): %s\n", job.scene_path.c_str(), scene_settings.c_str());
  const double load_seconds = seconds_since(t0);

  t0 = Clock::now();
  RayTracer tracer(scene);
  L.tracer = &tracer;
  const double build_seconds = seconds_since(t0);

  RenderOutcome last;
  for (size_t i = 0; i < todo.size(); ++i) {
    RenderJob frame_job = job;
    frame_job.frame_time = todo[i].time;
    frame_job.output = todo[i].output;
    if (!frames.empty()) frame_job.orbit = todo[i].orbit;
    double posed = 0, rebuilt = 0;
    if (i > 0 && animated) {
      // Only the pose changes: the meshes' BVHs are kept, the top level
      // is recommitted, lights and camera are rebuilt by render_frame.
      auto t = Clock::now();
      pose_scene(scene, playing, todo[i].time);
      posed = seconds_since(t);
      t = Clock::now();
      tracer.update_transforms();
      rebuilt = seconds_since(t);
    }
    RenderOutcome out = render_frame(frame_job, L, i == 0 ? load_seconds : posed, i == 0 ? build_seconds : rebuilt);
    if (done) done(i, out);
    const bool stopped = out.stopped;
    last = std::move(out);  // a long sequence keeps one film, not all
    if (stopped) break;
  }
  return last;
}

RenderOutcome run_render_job(const RenderJob& job) { return run_render_sequence(job, {}, {}); }

}  // namespace prism::render
