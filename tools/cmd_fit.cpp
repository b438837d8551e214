// prism fit --model sigmoid|moment ... -o FILE: builds an uplift cube.
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <cstdio>

#include "tools/commands.h"
#include "common/progress.h"
#include "common/error.h"
#include "uplift/moment_fit.h"
#include "uplift/sigmoid_fit.h"
#include "uplift/spectra_csv.h"

namespace prism::cli {

void add_fit_command(CLI::App& app) {
  struct Options {
    std::string model = "sigmoid", space = "srgb", illuminant, output, constraints, structure = "adaptive";
    std::vector<std::string> keep;
    double metamer_tolerance = 1e-5;
    int res = 0, res_deprecated = 0;
    double max_de = 0.1, max_de_deprecated = 0.1;
    std::string fill = "recalc";
    int learned_neighbours = 8, learned_moments = 8;
    double learned_reach = 10;
    int threads = 0;
    int max_coefficients = 64;
    double max_sample_error = 0.01;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("fit", "Fit an uplift cube (sigmoid, or constrained moment) and write it");
  sub->add_option("--model", opt->model, "sigmoid or moment")->check(CLI::IsMember({"sigmoid", "moment"}))
      ->capture_default_str();
  sub->add_option("--space", opt->space, "RGB space of the cube: srgb or wrgb")
      ->check(CLI::IsMember({"srgb", "wrgb"}))->capture_default_str();
  sub->add_option("--lattice", opt->res, "lattice points per axis, 2..256 (default 64 sigmoid, 32 moment)")
      ->check(CLI::Range(2, 256));
  // --res is the image size in render: kept here as a deprecated alias.
  auto* res_alias = sub->add_option("--res", opt->res_deprecated, "deprecated alias of --lattice")
                        ->check(CLI::Range(2, 256));
  sub->add_option("--illuminant", opt->illuminant, "fitting illuminant (default: the space's white)");
  sub->add_option("--constraints", opt->constraints, "moment model: spectra CSV of the measured constraints");
  sub->add_option("--max-storage-de", opt->max_de,
                  "moment model: max FL11 ΔE00 of moment storage (and of the learned fill's colour)")
      ->check(CLI::Range(1e-6, 100.0))->capture_default_str();
  // --max-de is the colour scale of compare: kept here as a deprecated alias.
  auto* max_de_alias = sub->add_option("--max-de", opt->max_de_deprecated, "deprecated alias of --max-storage-de")
                           ->check(CLI::Range(1e-6, 100.0));
  sub->add_option("--fill", opt->fill,
                  "moment model: how unconstrained points are filled: recalc (the paper's coefficient "
                  "recalculation, 3 moments) or learned (spectra predicted from the constraints; "
                  "uplift/MOMENT_CUBE.md)")
      ->check(CLI::IsMember({"recalc", "learned"}))->capture_default_str();
  sub->add_option("--learned-neighbours", opt->learned_neighbours, "learned fill: constraints per prediction (k)")
      ->check(CLI::Range(1, 256))->capture_default_str();
  sub->add_option("--learned-reach", opt->learned_reach,
                  "learned fill: ΔE*ab from the nearest constraint at which its confidence is exp(-1/2)")
      ->check(CLI::Range(0.1, 1000.0))->capture_default_str();
  sub->add_option("--learned-moments", opt->learned_moments, "learned fill: moments per learned point")
      ->check(CLI::Range(3, 64))->capture_default_str();
  sub->add_option("--max-coefficients", opt->max_coefficients,
                  "moment model: largest |c| the coefficient-count rule may use (the paper: 21)")
      ->check(CLI::Range(4, 64))->capture_default_str();
  sub->add_option("--max-sample-error", opt->max_sample_error,
                  "moment model: largest deviation of a constraint's stored spectrum from the measured one at "
                  "any 5 nm sample (the rule's second criterion; 1 turns it off)")
      ->check(CLI::Range(1e-4, 1.0))->capture_default_str();
  sub->add_option("--structure", opt->structure,
                  "moment model: adaptive (refine voxels holding several constraints until each owns a cell) "
                  "or uniform (the paper's lattice; constraints sharing a voxel are dropped)")
      ->check(CLI::IsMember({"adaptive", "uniform"}))->capture_default_str();
  sub->add_option("--metamer-tolerance", opt->metamer_tolerance,
                  "moment model: constraints whose RGBs differ by at most this in every component are metamers; "
                  "only one is seeded")
      ->check(CLI::Range(1e-7, 0.1))->capture_default_str();
  sub->add_option("--keep", opt->keep,
                  "moment model: of metamers (uniform: of constraints sharing a voxel) keep this one "
                  "(repeatable; default: the first in the file)");
  sub->add_option("--threads", opt->threads, "worker threads (0, the default: all cores)")->check(CLI::Range(0, 1024));
  sub->add_option("-o,--output", opt->output, "cube file to write")->required();
  sub->callback([opt, sub, res_alias, max_de_alias] {
    if (res_alias->count() > 0) {
      std::fprintf(stderr, "prism: warning: --res is deprecated for fit; use --lattice\n");
      if (sub->count("--lattice") == 0) opt->res = opt->res_deprecated;
    }
    if (max_de_alias->count() > 0) {
      std::fprintf(stderr, "prism: warning: --max-de is deprecated for fit; use --max-storage-de\n");
      if (sub->count("--max-storage-de") == 0) opt->max_de = opt->max_de_deprecated;
    }
    std::unique_ptr<tbb::global_control> threads;
    if (opt->threads > 0)
      threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      opt->threads);
    const RgbSpaceId space = rgb_space(opt->space).id;
    if (opt->model == "sigmoid") {
      if (!opt->constraints.empty()) throw Error("--constraints: only the moment model takes constraints");
      if (!opt->keep.empty()) throw Error("--keep: only the moment model takes constraints");
      if (sub->count("--fill") > 0) throw Error("--fill: only the moment model has a fill");
      SigmoidFitOptions o;
      o.space = space;
      o.res = opt->res ? opt->res : 64;
      o.illuminant = opt->illuminant;
      SigmoidFitStats st;
      ProgressBar bar("fitting sigmoid cube");
      const SigmoidCube cube = fit_sigmoid_cube(o, &st, [&](size_t d, size_t t) { bar.update(d, t); });
      bar.finish();
      write_file_atomically(opt->output, cube.encode());
      std::printf("sigmoid %s %d^3 under %s: %zu points in %.2f s wall, %.2f s CPU, %.2f us CPU per point\n",
                  opt->space.c_str(), o.res, cube.header().illuminant.c_str(), st.points, st.seconds,
                  st.cpu_seconds, 1e6 * st.cpu_seconds / st.points);
      std::printf("gamut-mapped points: %zu (%.2f%%); worst in-gamut fit ΔE00 %.4g; wrote %s\n",
                  st.gamut_mapped, 100.0 * st.gamut_mapped / st.points, st.worst_delta_e,
                  opt->output.c_str());
      return;
    }
    if (opt->constraints.empty()) throw Error("--constraints: the moment model needs a constraint CSV");
    MomentFitOptions o;
    o.space = space;
    o.res = opt->res ? opt->res : 32;
    o.illuminant = opt->illuminant;
    o.max_delta_e = opt->max_de;
    o.max_coefficients = opt->max_coefficients;
    o.max_sample_error = opt->max_sample_error;
    o.constraints = read_spectra_csv(opt->constraints, SpectrumKind::Reflectance);
    o.constraints_source = opt->constraints;
    o.structure = opt->structure == "uniform" ? CubeStructure::Uniform : CubeStructure::Adaptive;
    o.metamer_tolerance = opt->metamer_tolerance;
    o.keep = opt->keep;
    o.fill = opt->fill == "learned" ? FillMethod::Learned : FillMethod::Recalculation;
    o.learned.neighbours = opt->learned_neighbours;
    o.learned.reach = opt->learned_reach;
    o.learned_moments = opt->learned_moments;
    MomentFitReport rep;
    ProgressBar bar("fitting moment cube");
    const MomentCube cube = fit_moment_cube(o, &rep, [&](size_t d, size_t t) { bar.update(d, t); });
    bar.finish();
    write_file_atomically(opt->output, cube.encode());
    std::fputs(rep.summary().c_str(), stdout);
    std::printf("wrote %s (%zu bytes; %zu bytes loaded)\n", opt->output.c_str(), cube.encode().size(),
                cube.memory_bytes());
  });
}

}  // namespace prism::cli
