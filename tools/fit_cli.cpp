#include "tools/fit_cli.h"

#include <CLI/CLI.hpp>

#include "common/error.h"
#include "uplift/spectra_csv.h"

namespace prism::cli {

std::shared_ptr<FitCliOptions> add_fit_options(CLI::App* sub, bool output_required) {
  auto opt = std::make_shared<FitCliOptions>();
  sub->add_option("--model", opt->model, "sigmoid or moment")->check(CLI::IsMember({"sigmoid", "moment"}))
      ->capture_default_str();
  sub->add_option("--space", opt->space, "RGB space of the cube: srgb or wrgb")
      ->check(CLI::IsMember({"srgb", "wrgb"}))->capture_default_str();
  sub->add_option("--res", opt->res, "lattice points per axis, 2..256 (default 64 sigmoid, 32 moment)")
      ->check(CLI::Range(2, 256));
  sub->add_option("--illuminant", opt->illuminant, "fitting illuminant (default: the space's white)");
  sub->add_option("--constraints", opt->constraints, "moment model: spectra CSV of the measured constraints");
  sub->add_option("--max-de", opt->max_de, "moment model: max FL11 ΔE00 of moment storage")
      ->check(CLI::Range(1e-6, 100.0))->capture_default_str();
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
  sub->add_option("--threads", opt->threads, "worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  sub->add_option("-o,--output", opt->output, "cube file to write")->required(output_required);
  return opt;
}

SigmoidFitOptions sigmoid_fit_options(const FitCliOptions& opt) {
  if (!opt.constraints.empty()) throw Error("--constraints: only the moment model takes constraints");
  if (!opt.keep.empty()) throw Error("--keep: only the moment model takes constraints");
  SigmoidFitOptions o;
  o.space = rgb_space(opt.space).id;
  o.res = opt.res ? opt.res : 64;
  o.illuminant = opt.illuminant;
  return o;
}

MomentFitOptions moment_fit_options(const FitCliOptions& opt, const SpectraTable* constraints) {
  if (opt.constraints.empty() && !constraints) throw Error("--constraints: the moment model needs a constraint CSV");
  MomentFitOptions o;
  o.space = rgb_space(opt.space).id;
  o.res = opt.res ? opt.res : 32;
  o.illuminant = opt.illuminant;
  o.max_delta_e = opt.max_de;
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
  return o;
}

}  // namespace prism::cli
