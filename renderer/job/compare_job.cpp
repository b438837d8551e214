#include "renderer/job/compare_job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "renderer/film/image_io.h"
#include "renderer/film/spectral_exr.h"
#include "renderer/integrator/bdpt_integrator.h"
#include "renderer/job/blender_export.h"
#include "renderer/job/compare_html.h"
#include "renderer/job/compare_mismatch.h"
#include "renderer/job/compare_sheet.h"
#include "renderer/job/interrupt.h"
#include "renderer/film/tonemap.h"
#include "renderer/job/scene_settings.h"
#include "renderer/lights/environment_map.h"
#include "renderer/scene/measured_materials.h"
#include "uplift/colorimetry.h"
#include "common/error.h"
#include "uplift/evaluation.h"
#include "uplift/illuminant.h"
#include "uplift/rgb_space.h"
#include "uplift/spectra_csv.h"
#include "uplift/spectrum_plot.h"
#include "uplift/uplifter.h"

namespace prism::render {

// The observer of a compare ("" : CIE 1931 2°): a camera has no Lab, so
// no ΔE00, and is refused.
Observer compare_observer(const std::string& name) {
  if (name.empty()) return cie1931();
  Observer o = observer(name);
  if (o.camera)
    throw Error("--observer " + name + ": compare needs an observer (columns x,y,z); a camera's raw RGB has no CIELAB");
  return o;
}

// The scene, its BVH and the camera are built once, then every channel x
// illuminant is rendered in a single pass (see MultiChannelPathIntegrator).
CompareResult run_compare_job(const CompareJob& job) {
  RenderJob b = job.base;  // + the scene's own settings, once it is loaded
  const RenderSettings& s = b.settings;
  if (job.channels.empty()) throw Error("no channels to render");
  if (job.illuminants.empty()) throw Error("no illuminants to render");
  if (int(job.channels.size()) > MultiChannelPathIntegrator::kMaxChannels)
    throw Error("--channels: at most " + std::to_string(MultiChannelPathIntegrator::kMaxChannels) + " channels in one pass");
  if (int(job.illuminants.size()) > MultiChannelPathIntegrator::kMaxIlluminants)
    throw Error("--illuminant: at most " + std::to_string(MultiChannelPathIntegrator::kMaxIlluminants) + " illuminants in one pass");
  const RgbSpace& space = rgb_space(b.space);
  // Spectral films (one per channel x illuminant): memory checked first.
  SpectralBins bins;
  if (!b.spectral.empty()) {
    bins = SpectralBins::parse(b.spectral);
    const size_t n = job.channels.size() * job.illuminants.size();
    const size_t bytes = n * SpectralFilm::bytes_for(s.width, s.height, bins.count);
    if (!(b.max_film_mb > 0) || double(bytes) > b.max_film_mb * 1048576.0) {
      char msg[256];
      std::snprintf(msg, sizeof msg,
                    "--spectral %s: %zu spectral films of %dx%d pixels x %d bins need %.0f MB, above the limit of %.0f MB "
                    "(--max-film-memory)",
                    b.spectral.c_str(), n, s.width, s.height, bins.count, double(bytes) / 1048576.0, b.max_film_mb);
      throw Error(msg);
    }
  }

  // The lighting options of `prism render` (issue 14), checked before any work.
  if (!std::isfinite(b.env_strength) || b.env_strength < 0) throw Error("--env-strength: must be >= 0");
  if (!std::isfinite(b.env_rotate)) throw Error("--env-rotate: must be a finite angle in degrees");
  const LightSelection selection = parse_light_selection(b.light_sampler);
  if (b.integrator != "path" && b.integrator != "bdpt")
    throw Error("--integrator: '" + b.integrator + "' is not one of path, bdpt");
  const bool bidirectional = b.integrator == "bdpt";
  // Light tracing's splats land in other pixels than the sample's: spectral
  // bins for them would need a per-thread spectral splat film (docs/bdpt.md).
  if (bidirectional && !b.spectral.empty()) throw Error("compare --integrator bdpt: --spectral is not supported");

  // Colour set-up first: a bad cube or illuminant should not cost a load.
  std::vector<std::unique_ptr<Uplifter>> ups;
  for (const ChannelSpec& c : job.channels) {
    ups.push_back(load_uplifter(c.cube, Interpolation::Spectra));
    if (ups.back()->space() != space.id)
      throw Error(c.cube + ": the cube is for " + std::string(rgb_space(ups.back()->space()).name) +
                  " but the scene space is " + space.name + " (--space)");
  }
  // Issue 34: films, whites (so Lab and ΔE) under the chosen observer;
  // every job sets the film's table (a previous job's must not leak).
  const Observer obs = compare_observer(b.observer);
  CmfTable::use(obs);
  for (size_t c = 0; c < job.channels.size(); ++c)
    if (ups[c]->fitted_observer() != obs.name)
      std::fprintf(stderr, "prism: warning: channel %s: the cube is fitted for the %s observer, compare integrates %s\n",
                   job.channels[c].name.c_str(), ups[c]->fitted_observer().c_str(), obs.name.c_str());
  std::vector<Illuminant> ils;
  std::vector<std::unique_ptr<EmissionSpectrum>> emissions;
  CompareResult out;
  for (const std::string& n : job.illuminants) {
    ils.push_back(illuminant(n));
    emissions.push_back(std::make_unique<EmissionSpectrum>(ils.back()));
    out.illuminant_white.push_back(Colorimeter(ils.back(), obs).white());
  }

  LoadOptions lo;
  lo.scene = b.scene;
  lo.allow_outside_uris = b.allow_outside_uris;
  lo.variant = b.variant;
  lo.space = &space;
  lo.closed_transmission_solid = b.closed_transmission == "solid";
  Scene scene = load_gltf(b.scene_path, lo);
  // Blender's files: its lamp balance unless --lighting-mode says otherwise,
  // as render reads them (blender_export.h).
  for (const std::string& n : {lighting_mode_note(b.lighting_mode, scene), closed_glass_note(scene.info)})
    if (!n.empty()) std::fprintf(stderr, "prism: %s: %s\n", b.scene_path.c_str(), n.c_str());
  apply_lighting_mode(scene, resolve_lighting_mode(b.lighting_mode, scene.info));
  // The scene's own settings (extras "prism:render") for the options not
  // given, and the camera's aspect ratio without --res, as for render.
  const std::string scene_settings = apply_scene_settings(b, scene);
  fit_to_camera_aspect(b, scene);
  if (!scene_settings.empty())
    std::fprintf(stderr, "prism: %s: the scene's settings (prism:render): %s\n", b.scene_path.c_str(), scene_settings.c_str());
  bool any_truth = false;
  for (const ChannelSpec& c : job.channels) any_truth |= c.truth;
  const MeasuredMaterials measured =
      any_truth ? load_measured_materials(b.scene_path, b.allow_outside_uris) : MeasuredMaterials{};
  if (any_truth && measured.spectra.empty()) out.truth_unmeasured = true;

  std::unique_ptr<EnvironmentMap> env_map;
  if (!b.env_map.empty() && b.environment) env_map = load_environment_map(b.env_map, b.env_strength, b.env_rotate, &obs.y);
  const Camera camera(choose_camera(b, scene), s.width, s.height);
  const RayTracer tracer(scene);
  const bool env = b.environment && (b.force_environment || env_map || scene.lights.empty());

  const auto t0 = std::chrono::steady_clock::now();
  out.width = s.width;
  out.height = s.height;
  // One pass: channels share paths and random numbers, illuminants are
  // weights on the emission (MultiChannelPathIntegrator).
  std::vector<std::unique_ptr<LightSet>> lights;
  std::vector<MultiChannelPathIntegrator::Channel> chans;
  const Vec3f viewer = camera.origin();
  for (size_t c = 0; c < job.channels.size(); ++c) {
    const SpectralContext ctx{ups[c].get(), emissions[0].get(), job.channels[c].truth ? &measured : nullptr};
    lights.push_back(
        std::make_unique<LightSet>(scene, ctx, env, b.env_strength, env_map.get(), b.env_hidden, selection, &viewer));
    chans.push_back({ctx, lights.back().get()});
  }
  std::vector<const EmissionSpectrum*> ems;
  for (const auto& e : emissions) ems.push_back(e.get());
  MultiChannelPathIntegrator integrator(scene, tracer, chans, ems, s.max_depth, /*proxy_sampling=*/true);
  // Each illuminant below 360 nm, for fluorescent layers (docs/fluorescence.md).
  std::vector<UltravioletTail> uv;
  for (const Illuminant& il : ils) uv.emplace_back(il);
  integrator.set_ultraviolet(std::move(uv));
  if (!b.spectral.empty())
    out.spectral.assign(job.channels.size() * job.illuminants.size(), SpectralFilm(s.width, s.height, bins));
  // Passes as for render: a time limit and a stop request end the render
  // after a whole pass (the films hold what is done).
  PassControl control;
  control.time_limit = b.time_limit;
  control.stop = job.stop;
  control.spectral = b.spectral.empty() ? nullptr : &out.spectral;
  PassReport report;
  if (bidirectional) {
    const CameraImportance importance(choose_camera(b, scene), s.width, s.height);
    if (!importance.supported()) throw Error("--integrator bdpt: only perspective cameras (no orthographic camera)");
    if (integrator.fluorescent())
      throw Error(b.scene_path + ": --integrator bdpt does not render fluorescent materials (prism:fluorescence); use --integrator path");
    // Every channel and illuminant on one set of subpaths, proxy sampling
    // as for the path tracer (bdpt_lanes.h).
    std::vector<BdptLanes::Channel> bdpt_channels;
    for (const auto& c : chans) bdpt_channels.push_back({c.ctx, c.lights});
    const BdptIntegrator bdpt(scene, tracer, bdpt_channels, ems, env_map.get(), importance, s.max_depth,
                              /*proxy_sampling=*/true);
    out.films = render_passes(bdpt, camera, s, control, out.stats, report);
  } else {
    out.films = render_passes(integrator, camera, s, control, out.stats, report);
  }
  out.spp = report.spp;
  out.spp_mean = report.spp_mean, out.spp_min = report.spp_min;
  out.stopped = report.stopped;
  out.out_of_time = report.out_of_time;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.stats.seconds = out.seconds;
  return out;
}

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  for (;;) {
    const size_t c = s.find(',', start);
    std::string item = s.substr(start, c == std::string::npos ? std::string::npos : c - start);
    if (!item.empty()) out.push_back(item);
    if (c == std::string::npos) break;
    start = c + 1;
  }
  return out;
}

std::string file_label(const std::string& s) { return std::filesystem::path(s).filename().string(); }

std::string json_escape(const std::string& s) {
  std::string e;
  for (char ch : s) {
    if (ch == '"' || ch == '\\') e += '\\';
    if (static_cast<unsigned char>(ch) >= 0x20) {
      e += ch;
    } else {  // a control character in a file name: JSON allows it only escaped
      char u[8];
      std::snprintf(u, sizeof u, "\\u%04x", unsigned(static_cast<unsigned char>(ch)));
      e += u;
    }
  }
  return e;
}

// RFC 4180: a field holding a comma, a quote or a line break is quoted, its quotes doubled.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

XyzImage image_of(const Film& f) { return {f.width, f.height, f.xyz}; }

// The channels by name: truth (measured spectra where the scene has them,
// the built-in moment cube for the rest), moment, sigmoid (the built-in
// cubes of the scene's space), else a cube file or builtin name labelled
// by its file name.
std::vector<ChannelSpec> parse_channels(const std::vector<std::string>& names, const std::string& space) {
  const std::string sigmoid_cube = space == "wrgb" ? "builtin-sigmoid-wrgb" : "builtin-sigmoid-srgb";
  std::vector<ChannelSpec> channels;
  for (const std::string& n : names) {
    ChannelSpec c;
    c.name = n;
    if (n == "truth") {
      c.truth = true;
      c.cube = "builtin-moment-srgb";  // for RGB materials without a measured spectrum
    } else if (n == "moment") {
      if (space == "wrgb") throw Error("--channels: there is no built-in wRGB moment cube; give a cube file");
      c.cube = "builtin-moment-srgb";
    } else if (n == "sigmoid") {
      c.cube = sigmoid_cube;
    } else {
      c.cube = n;
      c.name = file_label(n);
    }
    // Names label the films and files (DIR/<channel>-<illuminant>.exr).
    for (const ChannelSpec& d : channels)
      if (d.name == c.name) throw Error("--channels: '" + c.name + "' is listed twice");
    channels.push_back(c);
  }
  return channels;
}

// The spectra panel of the HTML report: per measured material of `scene`
// (glTF extras "prism:reflectance"), its measured reflectance against each
// uplift channel's uplift of the material's base colour factor (the data of
// `prism eval --plot`). Empty when the scene has no measured materials.
std::string spectra_svg(const std::string& scene_path, bool allow_outside, const std::string& space_name,
                        const std::vector<ChannelSpec>& channels) {
  const MeasuredMaterials mm = load_measured_materials(scene_path, allow_outside);
  if (mm.spectra.empty()) return "";
  LoadOptions lo;
  lo.allow_outside_uris = allow_outside;
  lo.space = &rgb_space(space_name);
  const Scene scene = load_gltf(scene_path, lo);
  static const char* colours[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  std::vector<PlotCurve> legend = {{"measured", "#000000", false}};
  std::vector<std::unique_ptr<Uplifter>> ups;
  for (const auto& c : channels) {
    if (c.truth) continue;
    ups.push_back(load_uplifter(c.cube, Interpolation::Spectra));
    legend.push_back({"uplift: " + c.name, colours[(legend.size() - 1) % 6], false});
  }
  std::vector<PlotPanel> panels;
  for (size_t m = 0; m < mm.spectrum_of_material.size() && m < scene.materials.size(); ++m) {
    const int k = mm.spectrum_of_material[m];
    if (k < 0) continue;
    PlotPanel p;
    p.title = scene.materials[m].name.empty() ? "material " + std::to_string(m) : scene.materials[m].name;
    GridSpectrum measured{};
    for (int i = 0; i < kGridCount; ++i) measured[size_t(i)] = mm.spectra[size_t(k)][size_t(i)];
    p.curves.push_back(measured);
    const float* bc = scene.materials[m].base_color;
    for (const auto& up : ups) p.curves.push_back(uplift_on_grid(*up, Vec3{bc[0], bc[1], bc[2]}));
    panels.push_back(std::move(p));
  }
  return spectrum_sheet_svg(legend, panels);
}

// One EXR per channel x illuminant: linear sRGB primaries, not white
// balanced, half float; the binned spectral radiance when rendered.
void write_channel_exrs(const CompareOptions& o, const std::vector<ChannelSpec>& channels,
                        const std::vector<std::string>& ils, const std::vector<Film>& films,
                        const std::vector<SpectralFilm>& spectra) {
  const int w = films[0].width, h = films[0].height;
  using prism::operator*;  // Mat3 x Vec3 (uplift/vec3.h), hidden by renderer's Vec3f operators
  const Mat3 to_srgb = rgb_space(RgbSpaceId::SRGB).xyz_to_rgb;
  for (size_t c = 0; c < channels.size(); ++c)
    for (size_t i = 0; i < ils.size(); ++i) {
      const Film& f = films[c * ils.size() + i];
      std::vector<float> rgb(f.xyz.size());
      for (size_t p = 0; p < f.xyz.size(); p += 3) {
        const Vec3 v = to_srgb * Vec3{f.xyz[p], f.xyz[p + 1], f.xyz[p + 2]};
        for (int k = 0; k < 3; ++k) rgb[p + k] = static_cast<float>(v[k]);
      }
      const std::string exr = o.output + "/" + channels[c].name + "-" + file_label(ils[i]) + ".exr";
      if (spectra.empty()) {
        write_exr(exr, w, h, rgb, srgb_chromaticities(), /*half=*/true);
      } else {
        ExrOutput out;
        out.width = w, out.height = h;
        out.has_chromaticities = true;
        out.chromaticities = srgb_chromaticities();
        for (int k = 0; k < 3; ++k) out.channels.push_back({std::string(1, "RGB"[k]), rgb.data() + k, 3, true});
        add_spectral_layout(out, spectra[c * ils.size() + i]);
        write_exr_channels(exr, out);
      }
    }
}

// Adaptive sampling in compare (docs/adaptive-sampling.md): one pass of
// every channel and illuminant, so they keep the same paths; a pixel stops
// on the largest error of any film. A --truth scene is a second pass whose
// pixels would stop elsewhere (other paths): refused, as spectral films are
// (rendered at a fixed --spp, as by render).
void check_adaptive_compare(const CompareOptions& o, const std::vector<ChannelSpec>& channels) {
  const RenderSettings& s = o.base.settings;
  if (s.noise_threshold == 0) return;
  if (!(s.noise_threshold > 0) || !std::isfinite(s.noise_threshold))
    throw Error("--noise-threshold: must be a positive relative error (e.g. 0.01)");
  if (s.min_spp < 1) throw Error("--min-spp: must be at least 1");
  if (!o.base.spectral.empty()) throw Error("--noise-threshold: spectral films are rendered at a fixed --spp");
  for (const auto& c : channels)
    if (c.truth && !o.truth_scene.empty())
      throw Error("--noise-threshold: the --truth scene renders in a second pass, whose pixels would stop after other "
                  "samples than the first pass's (not the same paths); put the measured materials in SCENE or drop "
                  "--noise-threshold");
}

}  // namespace

CompareRenders render_compare(const CompareOptions& options) {
  CompareOptions o = options;
  // Without --space, a cube file's own space is the scene's (as for render).
  if (!o.base.given.count("space"))
    for (const std::string& n : split(o.channels))
      if (n != "truth" && n != "moment" && n != "sigmoid") {
        o.base.space = rgb_space(load_uplifter(n, Interpolation::Spectra)->space()).name;
        break;
      }
  int w = 0, h = 0;  // the size the first pass renders at (the camera's aspect without --res)
  const std::vector<std::string> ils = split_illuminant_list(o.illuminants);
  const std::vector<std::string> names = split(o.channels);
  if (ils.empty()) throw Error("--illuminant: empty list");
  if (names.empty()) throw Error("--channels: empty list");
  for (const std::string& n : ils) illuminant(n);  // fail early on a bad name
  compare_observer(o.base.observer);               // and on a bad --observer
  if (const std::string e = lighting_options_error(o.base.lighting_mode, o.base.closed_transmission); !e.empty())
    throw Error(e);
  parse_tone_curve(o.base.tonemap);                 // and on a bad --tonemap
  if (!(o.base.time_limit >= 0) || !std::isfinite(o.base.time_limit)) throw Error("--time-limit: must be >= 0 seconds");
  const std::vector<ChannelSpec> channels = parse_channels(names, o.base.space);
  check_adaptive_compare(o, channels);
  std::string reference = o.reference;
  if (reference.empty()) reference = std::find(names.begin(), names.end(), "truth") != names.end() ? "truth" : channels[0].name;
  size_t ref = channels.size();
  for (size_t i = 0; i < channels.size(); ++i)
    if (channels[i].name == reference) ref = i;
  if (ref == channels.size()) throw Error("--reference: '" + reference + "' is not one of the channels");
  if (o.base.integrator == "bdpt" && !o.base.spectral.empty())  // before the folder is made
    throw Error("compare --integrator bdpt: --spectral is not supported");

  // A truth channel is only truth where the scene has measured materials
  // (extras "prism:reflectance"); elsewhere it is the moment channel and
  // its ΔE 0 says nothing. Checked before any render.
  bool wants_truth = false;
  for (const auto& c : channels) wants_truth |= c.truth;
  if (wants_truth) {
    const std::string truth_path = o.truth_scene.empty() ? o.base.scene_path : o.truth_scene;
    if (load_measured_materials(truth_path, o.base.allow_outside_uris).spectra.empty()) {
      const std::string why = truth_path + ": no material has a measured spectrum (glTF extras \"prism:reflectance\"), so "
                              "the truth channel would be the moment channel (ΔE 0 by construction)";
      if (o.channels_given) throw Error(why + "; give --truth MATERIAL-SCENE or leave truth out of --channels");
      std::fprintf(stderr, "prism: warning: %s; truth left out of the channels\n", why.c_str());
      std::vector<std::string> kept;
      for (const auto& n : names)
        if (n != "truth") kept.push_back(n);
      if (kept.empty()) throw Error(why);
      return render_compare([&] {
        CompareOptions without = o;
        without.channels.clear();
        for (const auto& n : kept) without.channels += (without.channels.empty() ? "" : ",") + n;
        without.channels_given = true;
        if (without.reference == "truth") without.reference.clear();
        return without;
      }());
    }
  }

  if (!o.output.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.output, ec);
    if (ec) throw Error(o.output + ": cannot create the folder (" + ec.message() + ")");
  }

  CompareJob job;
  job.base = o.base;
  // SIGINT / SIGTERM: the pass under way finishes, the folder is written
  // with what is done, then an Error names the spp (as render does).
  std::unique_ptr<InterruptHandler> signals;
  if (o.base.handle_signals) {
    InterruptHandler::clear();
    signals = std::make_unique<InterruptHandler>();
    job.stop = &InterruptHandler::requested();
  }
  if (!o.base.spectral.empty()) SpectralBins::parse(o.base.spectral);  // fail before rendering
  job.illuminants = ils;
  // The truth channel may come from its own scene (same geometry and
  // camera, same seed: the same paths, so differences show uplift).
  std::vector<ChannelSpec> main_channels, truth_channels;
  for (const auto& c : channels) (c.truth && !o.truth_scene.empty() ? truth_channels : main_channels).push_back(c);
  std::vector<Film> films(channels.size() * ils.size());
  std::vector<SpectralFilm> spectra(o.base.spectral.empty() ? 0 : films.size());
  bool first_pass = true;
  std::vector<Vec3> whites;
  double seconds = 0;
  auto place = [&](const CompareResult& r, const std::vector<ChannelSpec>& subset) {
    for (size_t s = 0; s < subset.size(); ++s) {
      size_t c = 0;
      while (channels[c].name != subset[s].name) ++c;
      for (size_t i = 0; i < ils.size(); ++i) {
        films[c * ils.size() + i] = r.films[s * ils.size() + i];
        if (!spectra.empty()) spectra[c * ils.size() + i] = r.spectral[s * ils.size() + i];
      }
    }
    if (first_pass) w = r.width, h = r.height, first_pass = false;
    if (r.width != w || r.height != h) throw Error(o.truth_scene + ": renders at a different size");
    whites = r.illuminant_white;
    seconds += r.seconds;
  };
  int spp = 0, spp_min = 0;
  double spp_mean = 0;
  bool stopped = false, out_of_time = false;
  if (!main_channels.empty()) {
    job.channels = main_channels;
    const CompareResult r = run_compare_job(job);
    spp = r.spp, stopped = r.stopped, out_of_time = r.out_of_time;
    spp_mean = r.spp_mean, spp_min = r.spp_min;
    place(r, main_channels);
  }
  if (!truth_channels.empty()) {
    // The same paths: the spp the first pass reached, without a budget of
    // its own (and, after a stop request, without stopping again).
    job.base.scene_path = o.truth_scene;
    job.channels = truth_channels;
    if (spp > 0) job.base.settings.spp = spp, job.base.given.insert("spp"), job.base.time_limit = 0;
    if (stopped) job.stop = nullptr;
    const CompareResult r = run_compare_job(job);
    if (spp == 0) spp = r.spp, stopped = r.stopped, out_of_time = r.out_of_time;
    place(r, truth_channels);
  }
  signals.reset();
  CompareRenders r;
  r.options = o;
  r.channels = channels;
  r.illuminants = ils;
  r.reference = ref;
  r.films = std::move(films);
  r.spectra = std::move(spectra);
  r.whites = whites;
  r.width = w, r.height = h, r.spp = spp;
  r.spp_mean = spp_mean, r.spp_min = spp_min;
  r.stopped = stopped, r.out_of_time = out_of_time;
  r.seconds = seconds;
  return r;
}

CompareOutcome run_compare(const CompareOptions& options) {
  const CompareRenders rendered = render_compare(options);
  const CompareOptions& o = rendered.options;
  const std::vector<ChannelSpec>& channels = rendered.channels;
  const std::vector<std::string>& ils = rendered.illuminants;
  const std::vector<Film>& films = rendered.films;
  const std::vector<Vec3>& whites = rendered.whites;
  const size_t ref = rendered.reference;
  const std::string& reference = channels[ref].name;
  const int w = rendered.width, h = rendered.height, spp = rendered.spp;
  const bool stopped = rendered.stopped, out_of_time = rendered.out_of_time;
  const double seconds = rendered.seconds;

  // Outputs: the EXRs, the table, the sheet, the page.
  write_channel_exrs(o, channels, ils, films, rendered.spectra);
  // The observer is named where it is not the default (old sheets and tables keep their bytes).
  const std::string observer_name = compare_observer(o.base.observer).name;
  const bool other_observer = observer_name != "cie1931-2";
  const std::string title = file_label(o.base.scene_path) + (o.white_balance ? " (white balanced per illuminant)" : "") +
                            (other_observer ? ", observer " + file_label(observer_name) : "");
  HtmlReport report;
  report.title = title;
  report.reference = reference;
  report.width = w, report.height = h, report.max_de = o.max_de;
  for (const auto& c : channels) report.channels.push_back(c.name);
  for (const auto& n : ils) report.illuminants.push_back(file_label(n));
  report.srgb.resize(channels.size() * ils.size());
  report.de.resize(channels.size() * ils.size());
  std::vector<std::vector<SheetCell>> rows;
  std::vector<std::string> row_labels;
  std::string csv = "channel,illuminant,mean_de00,p95_de00,max_de00\n";
  std::string json = "{\"reference\": \"" + json_escape(reference) + "\", \"max_de\": " + std::to_string(o.max_de) +
                     (other_observer ? ", \"observer\": \"" + json_escape(observer_name) + "\"" : "") + ", \"rows\": [\n";
  bool first = true;
  CompareOutcome out;
  char line[4200];  // a name is at most a path (PATH_MAX)
  std::snprintf(line, sizeof line, "%-24s %-12s %10s %10s %10s   (ΔE00 against %s%s%s)\n", "channel", "illuminant", "mean",
                "p95", "max", reference.c_str(), other_observer ? ", observer " : "", other_observer ? observer_name.c_str() : "");
  out.table = line;
  const double scale = std::pow(2.0, o.base.exposure);
  const ToneCurve curve = parse_tone_curve(o.base.tonemap);
  for (size_t i = 0; i < ils.size(); ++i) {
    const Vec3& white = whites[i];
    std::vector<SheetCell> row;
    for (size_t c = 0; c < channels.size(); ++c) {
      row.push_back({display_srgb(image_of(films[c * ils.size() + i]), white, o.white_balance, scale, curve), channels[c].name});
      if (o.html) report.srgb[i * channels.size() + c] = row.back().rgb;
    }
    for (size_t c = 0; c < channels.size(); ++c) {
      if (c == ref) continue;
      const std::vector<float> de = delta_e_map(image_of(films[ref * ils.size() + i]), image_of(films[c * ils.size() + i]), white);
      const DeltaEStats s = delta_e_stats(de);
      if (o.html) {
        report.de[i * channels.size() + c] = de;
        report.rows.push_back({channels[c].name, file_label(ils[i]), s.mean, s.p95, s.max});
      }
      row.push_back({colour_map(de, o.max_de), "dE " + channels[c].name});
      std::snprintf(line, sizeof line, "%s,%s,%.6f,%.6f,%.6f\n", csv_field(channels[c].name).c_str(),
                    csv_field(ils[i]).c_str(), s.mean, s.p95, s.max);
      csv += line;
      std::snprintf(line, sizeof line,
                    "%s  {\"channel\": \"%s\", \"illuminant\": \"%s\", \"mean_de00\": %.6f, \"p95_de00\": %.6f, "
                    "\"max_de00\": %.6f}",
                    first ? "" : ",\n", json_escape(channels[c].name).c_str(), json_escape(ils[i]).c_str(), s.mean, s.p95,
                    s.max);
      json += line;
      first = false;
      std::snprintf(line, sizeof line, "%-24s %-12s %10.4f %10.4f %10.4f\n", channels[c].name.c_str(), ils[i].c_str(),
                    s.mean, s.p95, s.max);
      out.table += line;
    }
    rows.push_back(std::move(row));
    row_labels.push_back(file_label(ils[i]));
  }
  json += "\n]}\n";
  write_file_atomically(o.output + "/table.csv", csv);
  write_file_atomically(o.output + "/table.json", json);
  write_sheet_png(o.output + "/sheet.png", w, h, rows, row_labels, title, o.max_de);
  if (o.html) {
    report.spectra_svg = spectra_svg(o.truth_scene.empty() ? o.base.scene_path : o.truth_scene,
                                     o.base.allow_outside_uris, o.base.space, channels);
    std::vector<MismatchChannel> mc;
    for (const ChannelSpec& c : channels)
      if (!c.truth) mc.push_back({c.name, c.cube});
    report.mismatch_html = compare_mismatch_html(o.truth_scene.empty() ? o.base.scene_path : o.truth_scene,
                                                 o.base.allow_outside_uris, o.base.space, mc, ils, o.base.observer);
    const std::string page = compare_html(report);
    write_file_atomically(o.output + "/index.html", page);
    std::snprintf(line, sizeof line, "wrote %s/index.html (%.2f MB)\n", o.output.c_str(), double(page.size()) / 1048576.0);
    out.summary += line;
  }
  std::string adaptive;
  if (o.base.settings.noise_threshold > 0) {
    char b[200];
    std::snprintf(b, sizeof b, " (adaptive, noise threshold %g: mean %.1f, min %d, max %d spp)",
                  o.base.settings.noise_threshold, rendered.spp_mean, rendered.spp_min, spp);
    adaptive = b;
  }
  std::snprintf(line, sizeof line,
                "rendered %zu channels x %zu illuminants at %d spp%s in %.2f s -> %s/sheet.png, table.csv, table.json\n",
                channels.size(), ils.size(), spp, adaptive.c_str(), seconds, o.output.c_str());
  out.summary += line;
  out.spp = spp;
  if (stopped)
    throw Error(std::string("interrupted by ") + InterruptHandler::signal_name() + " after " + std::to_string(spp) +
                " of " + std::to_string(o.base.settings.spp) + " spp; wrote " + o.output + "/ (sheet.png, table.csv, "
                "table.json, EXRs)");
  if (out_of_time) {
    std::snprintf(line, sizeof line, "time limit: %d spp\n", spp);
    out.summary = line + out.summary;
  }
  out.seconds = seconds;
  return out;
}

}  // namespace prism::render
