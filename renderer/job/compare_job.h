#pragma once
// One pass, many channels, many illuminants (issue 7): every channel
// follows the same paths with the same random numbers — sampling decisions
// (lobe choice, roulette, light choice) use only quantities common to all
// channels — and each channel weights its own throughput by its own
// reflectances. Emission is linear in the illuminant, so K illuminants are
// K weights on the same paths.
#include <atomic>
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
  const std::atomic<bool>* stop = nullptr;  // stop after the current pass when set (base.time_limit: a budget)
};

struct CompareResult {
  int width = 0, height = 0;
  std::vector<Film> films;           // films[channel * illuminants.size() + illuminant]
  std::vector<SpectralFilm> spectral;  // parallel to films when base.spectral is set
  std::vector<Vec3> illuminant_white;  // XYZ of each illuminant's white (Y = 1)
  RenderStats stats;
  double seconds = 0;
  int spp = 0;                      // rendered (fewer than asked after a time limit or a stop)
  double spp_mean = 0;              // adaptive sampling: the mean and least per pixel (spp: the most)
  int spp_min = 0;
  bool stopped = false, out_of_time = false;
  bool truth_unmeasured = false;    // a truth channel, but no measured material in the scene
};

// Throws prism::Error for bad input (scene, cube, illuminant, a measured
// spectrum that cannot be read) before rendering.
CompareResult run_compare_job(const CompareJob& job);

// `prism compare` as a whole (README, Command line): the channels and
// illuminants by name, the reference, the optional truth scene (a second
// pass with the same seed and sampling: the same paths), and the folder it
// writes: one half-float EXR per channel x illuminant (linear sRGB, not
// white balanced), sheet.png, table.csv, table.json and, with `html`,
// index.html.
struct CompareOptions {
  RenderJob base;  // scene, camera, resolution, spp, seed, depth, space, environment, spectral ...
  std::string channels = "truth,moment,sigmoid";  // truth | moment | sigmoid | cube file / builtin name, comma-separated
  std::string illuminants = "D65,FL11,HP2";       // comma-separated (split_illuminant_list)
  std::string truth_scene;  // "" : the truth channel renders from base.scene_path
  std::string reference;    // "" : truth if a channel, else the first
  std::string output;       // the folder
  double max_de = 3.0;      // ΔE00 at the top of the colour scale (--de-scale)
  // base.exposure (stops) and base.tonemap shape the sheet's and page's
  // images; base.time_limit and base.handle_signals end the passes early
  // (the folder is written with what is done; after a signal run_compare
  // then throws an Error naming the spp, as render does).
  // A truth channel on a scene (or --truth scene) without measured
  // materials: refused when the channels were given, else left out with a
  // warning.
  bool channels_given = false;
  bool white_balance = true;  // the sheet's images Bradford-adapted to D65 per illuminant
  bool html = false;
};

// What run_compare renders before it writes anything (also what
// prism.compare returns): the channels as parsed, the reference channel's
// index, one film per channel × illuminant, each illuminant's white.
struct CompareRenders {
  CompareOptions options;  // as rendered: the cube space applied, an unmeasured truth channel left out
  std::vector<ChannelSpec> channels;
  std::vector<std::string> illuminants;
  size_t reference = 0;
  std::vector<Film> films;            // films[channel * illuminants.size() + illuminant]
  std::vector<SpectralFilm> spectra;  // parallel to films when options.base.spectral is set
  std::vector<Vec3> whites;           // XYZ of each illuminant's white (Y = 1)
  int width = 0, height = 0, spp = 0;
  double spp_mean = 0;  // adaptive sampling (base.settings.noise_threshold): mean and least per pixel; spp the most
  int spp_min = 0;
  bool stopped = false, out_of_time = false;
  double seconds = 0;
};

// Checks the options, then renders every channel under every illuminant
// (the truth scene as a second pass with the same paths). options.output,
// when set, is created after the checks and before the first render.
CompareRenders render_compare(const CompareOptions& options);

struct CompareOutcome {
  int spp = 0;
  std::string table;    // the ΔE table as printed (one line per channel x illuminant, with a header)
  std::string summary;  // the closing lines ("wrote ...", "rendered ...")
  double seconds = 0;
};

// Checks the options before any work, renders, writes the folder. Throws
// prism::Error for bad input.
CompareOutcome run_compare(const CompareOptions& options);

}  // namespace prism::render
