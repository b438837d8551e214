#include "tools/fit_cli.h"

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <cstdio>

#include "common/error.h"
#include "uplift/colorimetry.h"
#include "uplift/moment_cube.h"
#include "uplift/sigmoid_cube.h"
#include "uplift/spectra_csv.h"

namespace prism::cli {

std::shared_ptr<FitCliOptions> add_fit_options(CLI::App* sub, bool output_required) {
  auto opt = std::make_shared<FitCliOptions>();
  sub->add_option("--model", opt->model, "sigmoid or moment")->check(CLI::IsMember({"sigmoid", "moment"}))
      ->capture_default_str();
  sub->add_option("--space", opt->space, "RGB space of the cube: srgb or wrgb")
      ->check(CLI::IsMember({"srgb", "wrgb"}))->capture_default_str();
  sub->add_option("--lattice", opt->res, "lattice points per axis, 2..256 (default 64 sigmoid, 32 moment)")
      ->check(CLI::Range(2, 256));
  // --res is the image size in render: kept here as a deprecated alias.
  sub->add_option("--res", opt->res_deprecated, "deprecated alias of --lattice")->check(CLI::Range(2, 256));
  sub->add_option("--illuminant", opt->illuminant, "fitting illuminant (default: the space's white)");
  sub->add_option("--observer", opt->observer,
                  "fit for this observer (cie1931-2 default, cie1964-10, cie2006-2, cie2006-10, or an x,y,z "
                  "CSV); the cube records it");
  sub->add_option("--constraints", opt->constraints, "moment model: spectra CSV of the measured constraints");
  sub->add_option("--max-storage-de", opt->max_de,
                  "moment model: max FL11 ΔE00 of moment storage (and of the learned fill's colour)")
      ->check(CLI::Range(1e-6, 100.0))->capture_default_str();
  // --max-de is the colour scale of compare: kept here as a deprecated alias.
  sub->add_option("--max-de", opt->max_de_deprecated, "deprecated alias of --max-storage-de")
      ->check(CLI::Range(1e-6, 100.0));
  sub->add_option("--fill", opt->fill,
                  "moment model: how unconstrained points are filled: learned (the default: spectra predicted "
                  "from the constraints, declined where leave-one-out says the recalculation is better; "
                  "uplift/MOMENT_CUBE.md) or recalc (the paper's coefficient recalculation, 3 moments)")
      ->check(CLI::IsMember({"recalc", "learned"}));
  sub->add_option("--learned-neighbours", opt->learned_neighbours,
                  "learned fill: constraints per prediction (k); 0: chosen by leave-one-out on the constraints")
      ->check(CLI::Range(0, 256))->capture_default_str();
  sub->add_option("--learned-bandwidth", opt->learned_bandwidth,
                  "learned fill: kernel width as a fraction of the k-th neighbour's distance; 0: chosen by "
                  "leave-one-out")
      ->check(CLI::Range(0.0, 100.0))->capture_default_str();
  sub->add_option("--learned-reach", opt->learned_reach,
                  "learned fill: ΔE*ab from the nearest constraint at which its confidence is exp(-1/2); 0: chosen "
                  "by leave-one-out, which may decline (the recalculation fill)")
      ->check(CLI::Range(0.0, 1000.0))->capture_default_str();
  sub->add_option("--learned-moments", opt->learned_moments,
                  "learned fill: 0 stores every point in the cube's learned basis (8 binary16 coefficients); "
                  "3..64: moments per learned point")
      ->check(CLI::Range(0, 64) & !CLI::Range(1, 2))->capture_default_str();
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
  sub->add_option("-o,--output", opt->output, "cube file to write")->required(output_required);
  return opt;
}

namespace {

// The lattice size and storage tolerance after the deprecated spellings.
int lattice_of(const FitCliOptions& opt) {
  if (opt.res_deprecated > 0) {
    std::fprintf(stderr, "prism: warning: --res is deprecated for fit; use --lattice\n");
    if (opt.res == 0) return opt.res_deprecated;
  }
  return opt.res;
}

double storage_de_of(const FitCliOptions& opt) {
  if (opt.max_de_deprecated >= 0) {
    std::fprintf(stderr, "prism: warning: --max-de is deprecated for fit; use --max-storage-de\n");
    if (opt.max_de == 0.1) return opt.max_de_deprecated;
  }
  return opt.max_de;
}

}  // namespace

SigmoidFitOptions sigmoid_fit_options(const FitCliOptions& opt) {
  if (!opt.constraints.empty()) throw Error("--constraints: only the moment model takes constraints");
  if (!opt.keep.empty()) throw Error("--keep: only the moment model takes constraints");
  if (!opt.fill.empty()) throw Error("--fill: only the moment model has a fill");
  SigmoidFitOptions o;
  o.space = rgb_space(opt.space).id;
  const int res = lattice_of(opt);
  o.res = res ? res : 64;
  o.illuminant = opt.illuminant;
  o.observer = opt.observer;
  return o;
}

MomentFitOptions moment_fit_options(const FitCliOptions& opt, const SpectraTable* constraints) {
  if (opt.constraints.empty() && !constraints) throw Error("--constraints: the moment model needs a constraint CSV");
  MomentFitOptions o;
  o.observer = opt.observer;
  o.space = rgb_space(opt.space).id;
  const int res = lattice_of(opt);
  o.res = res ? res : 32;
  o.illuminant = opt.illuminant;
  o.max_delta_e = storage_de_of(opt);
  o.max_coefficients = opt.max_coefficients;
  o.max_sample_error = opt.max_sample_error;
  if (constraints) {
    o.constraints = *constraints;
  } else {
    o.constraints = read_spectra_csv(opt.constraints, SpectrumKind::Reflectance);
    o.constraints_source = opt.constraints;
  }
  o.structure = opt.structure == "uniform" ? CubeStructure::Uniform : CubeStructure::Adaptive;
  o.metamer_tolerance = opt.metamer_tolerance;
  o.keep = opt.keep;
  // The CLI's default is the learned fill (issue 35: it wins the 2-fold
  // cross-validation on every shipped atlas, MOMENT_CUBE.md); the library's
  // stays the recalculation, so the built-in cubes (make_builtin_cubes)
  // and every reference render keep their bytes.
  o.fill = opt.fill == "recalc" ? FillMethod::Recalculation : FillMethod::Learned;
  o.learned.neighbours = opt.learned_neighbours;
  o.learned.bandwidth = opt.learned_bandwidth;
  o.learned.reach = opt.learned_reach;
  o.learned_moments = opt.learned_moments;
  return o;
}

namespace {

std::unique_ptr<tbb::global_control> thread_limit(int threads) {
  if (threads <= 0) return nullptr;
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(threads));
}

}  // namespace

FitResult run_sigmoid_fit(const FitCliOptions& opt, const SigmoidFitOptions& o, const FitProgress& progress) {
  const auto limit = thread_limit(opt.threads);
  SigmoidFitStats st;
  const SigmoidCube cube = fit_sigmoid_cube(o, &st, progress);
  FitResult r;
  r.bytes = cube.encode();
  r.loaded_bytes = cube.memory_bytes();
  char line[512];
  std::snprintf(line, sizeof line,
                "sigmoid %s %d^3 under %s: %zu points in %.2f s wall, %.2f s CPU, %.2f us CPU per point\n"
                "gamut-mapped points: %zu (%.2f%%); worst in-gamut fit ΔE00 %.4g",
                opt.space.c_str(), o.res, cube.header().illuminant.c_str(), st.points, st.seconds, st.cpu_seconds,
                1e6 * st.cpu_seconds / st.points, st.gamut_mapped, 100.0 * st.gamut_mapped / st.points,
                st.worst_delta_e);
  r.report = line;
  return r;
}

FitResult run_moment_fit(const FitCliOptions& opt, const MomentFitOptions& o, const FitProgress& progress) {
  const auto limit = thread_limit(opt.threads);
  MomentFitReport rep;
  const MomentCube cube = fit_moment_cube(o, &rep, progress);
  FitResult r;
  r.bytes = cube.encode();
  r.loaded_bytes = cube.memory_bytes();
  r.report = rep.summary();
  return r;
}

}  // namespace prism::cli
