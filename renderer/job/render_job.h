#pragma once
// One render from the command line's point of view: load the scene, pick
// the uplifter / illuminant / camera, render, write the outputs, report.
// `prism render` and the benchmark both go through here.
#include <atomic>
#include <cmath>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "renderer/integrator/aov.h"
#include "renderer/gltf/loader.h"
#include "renderer/integrator/render_loop.h"
#include "renderer/film/spectral_film.h"

namespace prism {
class Uplifter;
}

namespace prism::render {

struct RenderJob {
  std::string scene_path;
  std::string output;       // .exr; the PNG preview goes beside it
  int scene = -1;           // glTF scene
  int camera = -1;          // glTF camera index; -1: the first one, or automatic framing
  // A look-at camera instead of the scene's (when look_from is set).
  bool look_from_set = false, look_at_set = false;
  Vec3f look_from, look_at, up{0, 1, 0};
  float yfov = 0;  // > 0: vertical field of view of the look-at / automatic camera (radians)
  bool allow_outside_uris = false;
  std::string variant;      // KHR_materials_variants name ("" : default materials)
  RenderSettings settings;
  std::string illuminant = "D65";
  // The uniform environment of the illuminant: by default only for scenes
  // without punctual lights; `force_environment` (an explicit
  // --env-strength) turns it on regardless, `environment = false` off.
  bool environment = true;
  bool force_environment = false;
  float env_strength = 1.0f;
  std::string uplift = "moment";  // moment | sigmoid
  std::string cube;               // a cube file or builtin name; overrides `uplift`
  std::string interp = "spectral";  // coeff | spectral (sigmoid cubes)
  std::string space = "srgb";     // the scene's RGB space (srgb | wrgb)
  // Issue 34: the observer the film integrates against ("" : cie1931-2):
  // a built-in name or a CSV; a camera's CSV writes its raw RGB (as --xyz,
  // with the header attribute prism:camera_rgb).
  std::string observer;
  bool half = false, xyz = false, white_balance = false, png = true;
  // Issue 32 (docs/display-transforms.md): the EXR's colour space
  // (renderer/film/output_space.h; "" : the scene space, or XYZ with `xyz`)
  // and the illuminant whose white the white balance adapts from ("" : the
  // render's illuminant; only with white_balance).
  std::string output_space;
  std::string white_balance_from;
  // Depth of field (docs/depth-of-field.md): a thin lens of f-number
  // `f_number` (0: the camera's glTF extras, else a pinhole), focused at
  // `focus_distance` m along the view axis or at the depth of the first hit
  // through pixel (focus_x, focus_y) (0 and not focus_on: the extras, else
  // the scene's centre); `aperture_blades` (-1: the extras; < 3 a circle),
  // `aperture_rotation` degrees (NaN: the extras); the focal length from the
  // camera's yfov on a sensor `sensor_height` mm high (0: the extras, else 24).
  float f_number = 0, focus_distance = 0;
  bool focus_on = false;
  float focus_x = 0, focus_y = 0;
  int aperture_blades = -1;
  float aperture_rotation = NAN;
  float sensor_height = 0;
  // Film alpha (docs/compositing.md): coverage of camera rays, glass
  // transparent by its transmittance; the environment lights the scene but
  // is not seen; the EXR gets A (RGB premultiplied), the PNG is RGBA.
  bool transparent = false;
  // A shadow-catching ground plane (renderer/scene/ground.h) at
  // ground_height (NaN: under the scene's bounds). A scene with a shadow
  // catcher (this or glTF extras) renders with film alpha.
  bool ground = false;
  float ground_height = NAN;
  // Turntable (a frame of it): the chosen camera orbited by `orbit` radians
  // about the axis `orbit_axis` through the scene's bounds centre.
  float orbit = 0;
  Vec3f orbit_axis{0, 1, 0};
  // The PNG preview through an OpenColorIO config's display and view
  // (renderer/film/ocio_view.h) instead of --tonemap; "" : the defaults.
  std::string ocio_config, ocio_display, ocio_view;
  // PNG preview (renderer/film/tonemap.h): exposure in stops on top of
  // auto-exposure (unless exposure_fixed), tone curve clip | aces.
  float exposure = 0;
  bool exposure_fixed = false;
  std::string tonemap = "clip";
  // An equirectangular environment map (.exr | .hdr) instead of the
  // uniform environment: always on (unless environment = false), scaled by
  // env_strength, rotated by env_rotate degrees (Blender's Mapping node Z
  // rotation); env_hidden: black to camera rays.
  std::string env_map;
  float env_rotate = 0;
  bool env_hidden = false;
  std::string light_sampler = "bvh";  // bvh | power (many-light selection)
  std::string integrator = "path";    // path | bdpt (--integrator; docs/bdpt.md)
  // How KHR_lights_punctual intensities relate to emission and the
  // environment (docs/lighting.md, "Light units"): photometric (glTF's
  // units as they are) or the lighting mode of the Blender exporter that
  // wrote the file: standard (cd, lux × 683: lamps ÷ 683), unitless (× 1),
  // raw (Blender watts: point and spot ÷ 4π).
  // auto: standard for files Blender's glTF exporter wrote, else
  // photometric (renderer/job/blender_export.h); resolved after loading.
  std::string lighting_mode = "auto";
  // Transmissive materials without KHR_materials_volume on closed meshes:
  // thin (the spec's reading) or solid (glass bounded by the mesh, as
  // Cycles renders it; renderer/scene/closed_transmission.h).
  std::string closed_transmission = "thin";
  // Time budget in seconds (0: none): whole passes until it is spent, at
  // most settings.spp samples. checkpoint: seconds between atomic rewrites
  // of the EXR and PNG while rendering (0: none).
  double time_limit = 0, checkpoint = 0;
  // SIGINT / SIGTERM finish the current pass, write what is done and make
  // run_render_job throw an Error naming the spp (prism render only).
  bool handle_signals = false;
  // A stop request from the caller (the Python module: Ctrl-C, another
  // thread, a progress callback): the render finishes its current pass and
  // returns what it has (RenderOutcome::stopped, spp), written like a whole
  // render; a sequence ends after that frame. nullptr: none.
  const std::atomic<bool>* stop = nullptr;
  // When set, the fraction of the frame done so far (passes x tiles, or the
  // time spent of a time limit), for a caller watching from another thread.
  std::atomic<double>* progress = nullptr;
  // Issue 17: "LO:HI:STEP" bins written as spectral channels (the layout of
  // Fichet et al. 2021) into OUT.exr; "" : none. The film's memory is
  // checked against max_film_mb before anything is loaded.
  std::string spectral;
  double max_film_mb = 2048;
  // AOV layers of OUT.exr: "albedo,normal,depth,position,uv,material,instance".
  std::string aov;
  // Sample range (docs/split-renders.md): with sample_end > 0
  // only samples [sample_begin, sample_end) of settings.spp are rendered and
  // OUT.exr is a partial render (exact sums + merge metadata, no PNG).
  int sample_begin = 0, sample_end = 0;
  // Animation: pose the scene at frame_time seconds into `animations`
  // (names or indices, all on one timeline; empty: every animation of the
  // file, renderer/scene/animation.h); NaN: the rest pose.
  double frame_time = NAN;
  std::vector<std::string> animations;
  // The options the command line gave, by their scene-setting key
  // ("max_depth", "spp", "res", ...): the scene's "prism:render" extras
  // (job/scene_settings.h) fill only the others. Without "res" the height
  // follows the camera's aspectRatio (settings.width kept).
  std::set<std::string> given;
  // For tests: use this uplifter instead of loading one.
  const Uplifter* uplifter_override = nullptr;
};

struct RenderOutcome {
  RenderStats stats;
  double load_seconds = 0, build_seconds = 0, write_seconds = 0;  // scene load, BVH + lights, outputs
  size_t texture_bytes = 0, geometry_bytes = 0;  // decoded texel codes; vertex + index data
  Film film;
  int spp = 0;              // samples per pixel rendered (less than asked after a time limit or a signal)
  bool stopped = false;     // by RenderJob::stop before the samples asked for
  double last_pass_seconds = 0;  // of the last pass of samples (render_loop.h)
  SpectralFilm spectral;  // empty unless job.spectral
  AovImages aov;          // empty unless job.aov
  // The pixels whose camera ray hit geometry: the PNG preview's exposure
  // key (empty with --exposure-fixed or without a preview).
  std::vector<unsigned char> key_mask;
  std::vector<uint32_t> pixel_spp;  // adaptive renders: samples per pixel
  double aov_seconds = 0;
  std::string summary;  // the closing line
};

// Throws prism::Error for every user mistake, before rendering where it can.
RenderOutcome run_render_job(const RenderJob& job);

// A sequence (--frames): the scene, cube, environment and the meshes' BVHs
// are loaded once; each frame is posed at its time (job.animations), the
// skinned and morphed meshes are refit, the top-level BVH, lights and camera follow, and the frame is written to its
// output. `done` (may be empty) is called after every frame; the last
// frame's outcome is returned. `frames` empty: the job itself, once.
struct FrameRequest {
  double time = NAN;  // seconds into the animation (NaN: the rest pose)
  std::string output;
  float orbit = 0;    // turntable angle, radians (RenderJob::orbit)
};
RenderOutcome run_render_sequence(const RenderJob& job, const std::vector<FrameRequest>& frames,
                                  const std::function<void(size_t, const RenderOutcome&)>& done);

// The EXR (and PNG preview unless job.png is false) of a finished film of
// `spp` samples, as `prism render` writes them, with the spectral bins and
// AOV layers when given; returns the paths written. key_mask: the pixels
// the preview's auto-exposure keys on (integrator/coverage.h; empty: all).
// pixel_spp: an adaptive render's samples per pixel, written as the layer
// `spp` with prism:spp_mean / prism:spp_min in the header (prism:spp is
// then the most).
std::string write_film_outputs(const RenderJob& job, const Film& film, int spp, const SpectralFilm* spectral = nullptr,
                               const AovImages* aov = nullptr, const std::vector<unsigned char>& key_mask = {},
                               const std::vector<uint32_t>* pixel_spp = nullptr);

// The thin lens of a job's camera (pinhole: radius 0); throws prism::Error
// when --focus-on's pixel sees nothing or the camera is orthographic.
ThinLens choose_lens(const RenderJob& job, const CameraDesc& camera, const Scene& scene, const RayTracer& tracer);

// The camera a job asks for: --look-from/--look-at, --camera N, the scene's
// first camera, or automatic framing of the scene's bounds; --yfov applied.
CameraDesc choose_camera(const RenderJob& job, const Scene& scene);

// Without "res" in job.given: the height that gives the chosen camera's
// aspectRatio at settings.width (unchanged when the camera has none).
void fit_to_camera_aspect(RenderJob& job, const Scene& scene);

// Peak resident memory of this process in bytes (getrusage).
size_t peak_memory_bytes();

}  // namespace prism::render
