#pragma once
// One pass, many channels, many illuminants (issue 7): every channel
// follows the same paths with the same random numbers — sampling decisions
// (lobe choice, roulette, light choice) use only quantities common to all
// channels — and each channel weights its own throughput by its own
// reflectances. Emission is linear in the illuminant, so K illuminants are
// K weights on the same paths.
#include <string>
#include <vector>

#include "renderer/film/film.h"
#include "renderer/film/spectral_film.h"
#include "renderer/job/render_job.h"

namespace prism::render {

struct ChannelSpec {
  std::string name;  // label: "truth", "moment", "sigmoid", a file name
  std::string cube;  // builtin name or cube file uplifting RGB in this channel
  // Measured-spectrum materials (glTF extras "prism:reflectance") use their
  // spectrum instead of uplifting their RGB in this channel.
  bool truth = false;
};

struct CompareJob {
  RenderJob base;  // scene, camera, resolution, spp, seed, depth, environment ...
  std::vector<ChannelSpec> channels;
  std::vector<std::string> illuminants;
};

struct CompareResult {
  int width = 0, height = 0;
  std::vector<Film> films;           // films[channel * illuminants.size() + illuminant]
  std::vector<SpectralFilm> spectral;  // parallel to films when base.spectral is set
  std::vector<Vec3> illuminant_white;  // XYZ of each illuminant's white (Y = 1)
  RenderStats stats;
  double seconds = 0;
};

// Throws prism::Error for bad input (scene, cube, illuminant, a measured
// spectrum that cannot be read) before rendering.
CompareResult run_compare_job(const CompareJob& job);

}  // namespace prism::render
