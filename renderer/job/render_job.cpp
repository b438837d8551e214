#include "renderer/job/render_job.h"
#include "renderer/job/render_options.h"
#include "renderer/job/scene_settings.h"

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <thread>

#include "renderer/scene/animation.h"
#include "renderer/lights/environment_map.h"
#include "renderer/film/partial_exr.h"
#include "renderer/film/image_io.h"
#include "renderer/job/interrupt.h"
#include "renderer/integrator/coverage.h"
#include "renderer/integrator/render_loop.h"
#include "renderer/film/spectral_exr.h"
#include "renderer/film/tonemap.h"
#include "common/error.h"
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

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string png_path_for(const std::string& exr) {
  std::filesystem::path p(exr);
  p.replace_extension(".png");
  return p.string();
}

// -o OUT.png: the preview alone, no EXR.
bool png_only(const RenderJob& job) { return lower(std::filesystem::path(job.output).extension().string()) == ".png"; }

double encode_srgb(double v) { return rgb_space(RgbSpaceId::SRGB).encode(v); }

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

std::string write_film_outputs(const RenderJob& job, const Film& film, int spp, const SpectralFilm* spectral,
                               const AovImages* aov, const std::vector<unsigned char>& key_mask) {
  if (job.output.empty()) return "";
  const RenderSettings& s = job.settings;
  const RgbSpace& space = rgb_space(job.space);
  const Vec3 white = Colorimeter(illuminant(job.illuminant)).white();
  PreviewSettings preview;
  preview.curve = parse_tone_curve(lower(job.tonemap));
  preview.auto_exposure = !job.exposure_fixed;
  preview.exposure = job.exposure;
  if (preview.auto_exposure && job.png) preview.key_mask = key_mask;
  const RgbSpace* target = job.xyz ? nullptr : &space;
  const std::vector<float> pixels = transform_pixels(film, output_matrix(target, job.white_balance, white));
  const Chromaticities chroma =
      job.xyz ? xyz_chromaticities() : (space.id == RgbSpaceId::SRGB ? srgb_chromaticities() : wrgb_chromaticities());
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
            (job.xyz || space.id != RgbSpaceId::SRGB)
                ? transform_pixels(film, output_matrix(&rgb_space(RgbSpaceId::SRGB), job.white_balance, white))
                : pixels;
        png_bytes = encode_png(png_path_for(job.output), s.width, s.height, tonemap_preview(linear, preview), 0.0f,
                               &encode_srgb);
      } catch (...) {
        png_failed = std::current_exception();
      }
    });
  std::exception_ptr exr_failed;
  try {
    if (png_only(job)) {
      // -o OUT.png: the preview is the output.
    } else if (spectral || aov) {
      // One file: R, G, B (the preview the spectral layout asks for), the
      // S0.<λ>nm bins, the AOV layers.
      ExrOutput exr;
      exr.width = s.width, exr.height = s.height;
      exr.has_chromaticities = true;
      exr.chromaticities = chroma;
      exr.strings.push_back({"prism:spp", std::to_string(spp)});
      for (int c = 0; c < 3; ++c) exr.channels.push_back({std::string(1, "RGB"[c]), pixels.data() + c, 3, job.half});
      if (spectral) add_spectral_layout(exr, *spectral);
      if (aov) add_aov_layers(exr, *aov, job.half);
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
  parse_tone_curve(lower(job.tonemap));  // a bad --tonemap is refused before any work
  parse_light_selection(job.light_sampler);
  const std::string mode = lower(job.lighting_mode);
  if (mode != "photometric" && mode != "standard" && mode != "unitless" && mode != "raw")
    throw Error("--lighting-mode: '" + job.lighting_mode + "' is not one of photometric, standard, unitless, raw");
  if (job.look_from_set && job.camera >= 0) throw Error("--camera and --look-from exclude each other");
  if (job.look_at_set && !job.look_from_set) throw Error("--look-at needs --look-from");
  if (!(job.yfov >= 0 && job.yfov < 3.14159f)) throw Error("--yfov: must be in (0, pi) radians");
  if (!job.output.empty()) {
    const std::string ext = lower(std::filesystem::path(job.output).extension().string());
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
      const std::string u = lower(job.uplift);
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
    const std::string interp = lower(job.interp);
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

  const Camera camera(choose_camera(job, scene), s.width, s.height);
  auto t0 = Clock::now();
  // The pixels of the scene's geometry, the preview's exposure key.
  const std::vector<unsigned char> key_mask =
      job.png && !job.exposure_fixed ? camera_coverage(*L.tracer, camera, s.width, s.height)
                                                 : std::vector<unsigned char>{};
  const bool env = job.environment && (job.force_environment || L.env_map || scene.lights.empty());
  const LightSet lights(scene, L.ctx, env, job.env_strength, L.env_map, job.env_hidden, parse_light_selection(job.light_sampler));
  const PathIntegrator integrator(scene, *L.tracer, lights, L.ctx, s.max_depth);
  out.build_seconds = build_seconds + seconds_since(t0);
  if (spectral) out.spectral = SpectralFilm(s.width, s.height, L.bins);
  std::string written;
  // EXR (linear, unscaled) and PNG preview of a film of `spp` samples;
  // each file is replaced atomically, so a checkpoint is always readable.
  // with_layers: the spectral bins and AOVs too (the final write; checkpoints
  // hold the beauty pass only).
  auto write_outputs = [&](const Film& film, int spp, bool with_layers) {
    written = write_film_outputs(job, film, spp, with_layers && spectral ? &out.spectral : nullptr,
                                 with_layers && L.aovs.any() ? &out.aov : nullptr, key_mask);
  };

  PassControl control;
  control.time_limit = job.time_limit;
  control.checkpoint_interval = job.checkpoint;
  if (job.checkpoint > 0) control.checkpoint = [&](const std::vector<Film>& films, int spp) { write_outputs(films[0], spp, false); };
  std::unique_ptr<InterruptHandler> signals;
  if (job.handle_signals) {
    InterruptHandler::clear();
    signals = std::make_unique<InterruptHandler>();
    control.stop = &InterruptHandler::requested();
  }
  std::vector<SpectralFilm> spectral_films;
  if (spectral) {
    spectral_films.push_back(std::move(out.spectral));
    control.spectral = &spectral_films;
  }
  PassReport report;
  if (partial) {
    RenderSettings range = s;
    range.first_sample = job.sample_begin;
    range.spp = job.sample_end;
    std::vector<SampleSums> sums;
    control.sums = &sums;
    out.film = std::move(render_passes(integrator.multi(), camera, range, control, out.stats, report)[0]);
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
  out.film = std::move(render_passes(integrator.multi(), camera, s, control, out.stats, report)[0]);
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
  t0 = Clock::now();
  write_outputs(out.film, report.spp, true);
  out.write_seconds = seconds_since(t0);
  if (report.stopped)
    throw Error(std::string("interrupted by ") + InterruptHandler::signal_name() + " after " +
                std::to_string(report.spp) + " of " + std::to_string(s.spp) + " spp" +
                (written.empty() ? std::string() : "; wrote " + written));
  std::string extra;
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
  char line[1024];
  const double secs = std::max(out.stats.seconds, 1e-9);
  std::snprintf(line, sizeof line,
                "rendered %dx%d at %d spp%s in %.2f s: %.3g Msamples/s, %.3g Mrays/s, peak memory %.0f MB "
                "(textures %.0f MB + geometry %.1f MB)%s, load %.2f s, BVH %.2f s, %s, %s%s%s",
                s.width, s.height, report.spp, report.out_of_time ? " (time limit)" : "", out.stats.seconds, double(out.stats.samples) / secs / 1e6,
                double(out.stats.rays) / secs / 1e6, double(peak_memory_bytes()) / 1048576.0,
                double(out.texture_bytes) / 1048576.0, double(out.geometry_bytes) / 1048576.0, extra.c_str(), out.load_seconds,
                out.build_seconds, L.il->name.c_str(),
                L.up->describe().c_str(), written.empty() ? "" : " -> ", written.c_str());
  out.summary = line;
  return out;
}

}  // namespace

RenderOutcome run_render_sequence(const RenderJob& asked, const std::vector<FrameRequest>& frames,
                                  const std::function<void(size_t, const RenderOutcome&)>& done) {
  check_job(asked);
  RenderJob job = asked;  // + the scene's own settings, once it is loaded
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
  for (const FrameRequest& f : frames)
    if (std::isnan(f.time)) throw Error("a frame of the sequence has no time");

  // Colour set-up first: a bad cube or illuminant should not cost a scene load.
  const Illuminant il = illuminant(job.illuminant);
  const EmissionSpectrum emission(il);
  std::unique_ptr<Uplifter> owned;
  L.up = &choose_uplifter(job, owned);
  const RgbSpace& space = rgb_space(job.space);
  L.il = &il;
  L.ctx = SpectralContext{L.up, &emission};

  auto t0 = Clock::now();
  std::unique_ptr<EnvironmentMap> env_map;
  if (!job.env_map.empty() && job.environment) env_map = load_environment_map(job.env_map, job.env_strength, job.env_rotate);
  L.env_map = env_map.get();
  LoadOptions lo;
  lo.scene = job.scene;
  lo.allow_outside_uris = job.allow_outside_uris;
  lo.variant = job.variant;
  lo.space = &space;
  Scene scene = load_gltf(job.scene_path, lo);
  L.scene = &scene;
  // Blender's exporter (gltf2_blender_gather_lights.py) writes a lamp of P
  // watts as P/4π cd (sun: S W/m² as S lux), × 683 in its Standard mode,
  // and P itself in Raw mode; emission and the world stay in Blender's
  // radiance units, which prism reads as nits. Undo the lamp factor so the
  // lamps keep Cycles' balance with the environment. Posing re-places the
  // lights but keeps their intensity.
  const std::string mode = lower(job.lighting_mode);
  for (PunctualLight& light : scene.lights) {
    if (mode == "standard") light.intensity /= 683.0f;
    else if (mode == "raw" && light.type != LightType::Directional) light.intensity /= 4.0f * kPi;
  }
  // The frames to render: the job itself, or the sequence.
  std::vector<FrameRequest> todo = frames;
  if (todo.empty()) todo.push_back({job.frame_time, job.output});
  const bool animated = !std::isnan(todo[0].time);
  int animation = 0;
  if (animated) {
    if (scene.animations.empty()) throw Error(job.scene_path + ": --frame-time/--frame: the scene has no animations");
    animation = job.animation.empty() ? 0 : find_animation(scene, job.animation);
    pose_scene(scene, animation, todo[0].time);
  } else if (!job.animation.empty()) {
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
    double posed = 0, rebuilt = 0;
    if (i > 0) {
      // Only the pose changes: the meshes' BVHs are kept, the top level
      // is recommitted, lights and camera are rebuilt by render_frame.
      auto t = Clock::now();
      pose_scene(scene, animation, todo[i].time);
      posed = seconds_since(t);
      t = Clock::now();
      tracer.update_transforms();
      rebuilt = seconds_since(t);
    }
    RenderOutcome out = render_frame(frame_job, L, i == 0 ? load_seconds : posed, i == 0 ? build_seconds : rebuilt);
    if (done) done(i, out);
    last = std::move(out);  // a long sequence keeps one film, not all
  }
  return last;
}

RenderOutcome run_render_job(const RenderJob& job) { return run_render_sequence(job, {}, {}); }

}  // namespace prism::render
