#include "renderer/multi_render.h"

#include <chrono>
#include <memory>

#include "renderer/measured_materials.h"
#include "uplift/colorimetry.h"
#include "uplift/error.h"
#include "uplift/illuminant.h"
#include "uplift/uplifter.h"

namespace prism::render {

// The scene, its BVH and the camera are built once; each channel x
// illuminant is then rendered with the same seed, so every pixel draws the
// same random numbers in every image and sampling decisions that depend
// only on geometry and roughness repeat exactly. (A single pass carrying
// all channels through one path, as issue 7 asks, is not written yet: the
// cost here is one render per image.)
MultiRenderResult run_multi_render(const MultiRenderJob& job) {
  const RenderJob& b = job.base;
  const RenderSettings& s = b.settings;
  if (job.channels.empty()) throw Error("no channels to render");
  if (job.illuminants.empty()) throw Error("no illuminants to render");
  const RgbSpace& space = rgb_space(b.space);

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
  MultiRenderResult out;
  for (const std::string& n : job.illuminants) {
    ils.push_back(illuminant(n));
    emissions.push_back(std::make_unique<EmissionSpectrum>(ils.back()));
    out.illuminant_white.push_back(Colorimeter(ils.back()).white());
  }

  LoadOptions lo;
  lo.scene = b.scene;
  lo.allow_outside_uris = b.allow_outside_uris;
  lo.space = &space;
  const Scene scene = load_gltf(b.scene_path, lo);
  bool any_truth = false;
  for (const ChannelSpec& c : job.channels) any_truth |= c.truth;
  const MeasuredMaterials measured =
      any_truth ? load_measured_materials(b.scene_path, b.allow_outside_uris) : MeasuredMaterials{};

  const float aspect = float(s.width) / float(s.height);
  CameraDesc cam;
  if (b.camera >= 0) {
    if (size_t(b.camera) >= scene.cameras.size())
      throw Error(b.scene_path + ": --camera " + std::to_string(b.camera) + " does not exist (the scene has " +
                  std::to_string(scene.cameras.size()) + " cameras)");
    cam = scene.cameras[size_t(b.camera)];
  } else {
    cam = scene.cameras.empty() ? frame_bounds(scene.bounds, aspect) : scene.cameras[0];
  }
  const Camera camera(cam, s.width, s.height);
  const RayTracer tracer(scene);
  const bool env = b.environment && (b.force_environment || scene.lights.empty());

  const auto t0 = std::chrono::steady_clock::now();
  out.width = s.width;
  out.height = s.height;
  for (size_t c = 0; c < job.channels.size(); ++c) {
    for (size_t i = 0; i < ils.size(); ++i) {
      SpectralContext ctx{ups[c].get(), emissions[i].get(), job.channels[c].truth ? &measured : nullptr};
      const LightSet lights(scene, ctx, env, b.env_strength);
      const PathIntegrator integrator(scene, tracer, lights, ctx, s.max_depth);
      RenderStats st;
      out.films.push_back(render_image(integrator, camera, s, st));
      out.stats.samples += st.samples;
      out.stats.rays += st.rays;
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.stats.seconds = out.seconds;
  return out;
}

}  // namespace prism::render
