#include "renderer/job/compare_job.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "renderer/lights/environment_map.h"
#include "renderer/scene/measured_materials.h"
#include "uplift/colorimetry.h"
#include "common/error.h"
#include "uplift/illuminant.h"
#include "uplift/uplifter.h"

namespace prism::render {

// The scene, its BVH and the camera are built once, then every channel x
// illuminant is rendered in a single pass (see MultiChannelPathIntegrator).
CompareResult run_compare_job(const CompareJob& job) {
  const RenderJob& b = job.base;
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

  // Colour set-up first: a bad cube or illuminant should not cost a load.
  std::vector<std::unique_ptr<Uplifter>> ups;
  for (const ChannelSpec& c : job.channels) {
    ups.push_back(load_uplifter(c.cube, Interpolation::Spectra));
    if (ups.back()->space() != space.id)
      throw Error(c.cube + ": the cube is for " + std::string(rgb_space(ups.back()->space()).name) +
                  " but the scene space is " + space.name + " (--space)");
  }
  std::vector<Illuminant> ils;
  std::vector<std::unique_ptr<EmissionSpectrum>> emissions;
  CompareResult out;
  for (const std::string& n : job.illuminants) {
    ils.push_back(illuminant(n));
    emissions.push_back(std::make_unique<EmissionSpectrum>(ils.back()));
    out.illuminant_white.push_back(Colorimeter(ils.back()).white());
  }

  LoadOptions lo;
  lo.scene = b.scene;
  lo.allow_outside_uris = b.allow_outside_uris;
  lo.variant = b.variant;
  lo.space = &space;
  const Scene scene = load_gltf(b.scene_path, lo);
  bool any_truth = false;
  for (const ChannelSpec& c : job.channels) any_truth |= c.truth;
  const MeasuredMaterials measured =
      any_truth ? load_measured_materials(b.scene_path, b.allow_outside_uris) : MeasuredMaterials{};

  std::unique_ptr<EnvironmentMap> env_map;
  if (!b.env_map.empty() && b.environment) env_map = load_environment_map(b.env_map, b.env_strength, b.env_rotate);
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
  for (size_t c = 0; c < job.channels.size(); ++c) {
    const SpectralContext ctx{ups[c].get(), emissions[0].get(), job.channels[c].truth ? &measured : nullptr};
    lights.push_back(
        std::make_unique<LightSet>(scene, ctx, env, b.env_strength, env_map.get(), b.env_hidden, selection));
    chans.push_back({ctx, lights.back().get()});
  }
  std::vector<const EmissionSpectrum*> ems;
  for (const auto& e : emissions) ems.push_back(e.get());
  const MultiChannelPathIntegrator integrator(scene, tracer, chans, ems, s.max_depth, /*proxy_sampling=*/true);
  if (!b.spectral.empty())
    out.spectral.assign(job.channels.size() * job.illuminants.size(), SpectralFilm(s.width, s.height, bins));
  out.films = render_images(integrator, camera, s, out.stats, b.spectral.empty() ? nullptr : &out.spectral);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.stats.seconds = out.seconds;
  return out;
}

}  // namespace prism::render
