#include "tools/eval_cli.h"

#include <CLI/CLI.hpp>

#include "common/error.h"
#include "uplift/illuminant.h"
#include "uplift/rgb_space.h"

namespace prism::cli {

CLI::Option* add_eval_cv_options(CLI::App* sub, EvalCvCliOptions& opt) {
  auto* cv = sub->add_option("--cross-validate", opt.folds,
                             "K folds: fit a moment cube per --fill on K-1 folds, score the held-out fold")
                 ->check(CLI::Range(2, 1 << 20));
  sub->add_option("--seed", opt.seed, "cross-validation: seed of the fold assignment")->capture_default_str();
  sub->add_option("--fill", opt.fills, "cross-validation: comma-separated fill methods, one cube each")
      ->capture_default_str();
  sub->add_option("--lattice", opt.lattice, "cross-validation: lattice points per axis of the fitted cubes")
      ->check(CLI::Range(2, 256))->capture_default_str();
  sub->add_option("--space", opt.space, "cross-validation: RGB space of the fitted cubes")
      ->check(CLI::IsMember({"srgb", "wrgb"}))->capture_default_str();
  sub->add_option("--structure", opt.structure, "cross-validation: adaptive or uniform")
      ->check(CLI::IsMember({"adaptive", "uniform"}))->capture_default_str();
  sub->add_option("--max-storage-de", opt.max_storage_de, "cross-validation: as prism fit")
      ->check(CLI::Range(1e-6, 100.0))->capture_default_str();
  sub->add_option("--learned-neighbours", opt.learned_neighbours, "cross-validation: as prism fit")
      ->check(CLI::Range(0, 256))->capture_default_str();
  sub->add_option("--learned-bandwidth", opt.learned_bandwidth, "cross-validation: as prism fit")
      ->check(CLI::Range(0.0, 100.0))->capture_default_str();
  sub->add_option("--learned-reach", opt.learned_reach, "cross-validation: as prism fit")
      ->check(CLI::Range(0.0, 1000.0))->capture_default_str();
  sub->add_option("--learned-moments", opt.learned_moments, "cross-validation: as prism fit")
      ->check(CLI::Range(0, 64) & !CLI::Range(1, 2))->capture_default_str();
  return cv;
}

const std::vector<const char*>& eval_cv_only_options() {
  static const std::vector<const char*> names = {"--seed",           "--fill",
                                                 "--lattice",        "--space",
                                                 "--structure",      "--max-storage-de",
                                                 "--learned-neighbours", "--learned-bandwidth",
                                                 "--learned-reach",  "--learned-moments"};
  return names;
}

std::vector<CvCandidate> eval_cv_fit_candidates(const EvalCvCliOptions& opt, const std::string& constraints_source) {
  std::vector<CvCandidate> cands;
  for (const std::string& f : split_illuminant_list(opt.fills)) {  // the same comma rule
    if (f != "recalc" && f != "learned") throw Error("--fill: '" + f + "' is not recalc or learned");
    MomentFitOptions o;
    o.space = rgb_space(opt.space).id;
    o.res = opt.lattice;
    o.max_delta_e = opt.max_storage_de;
    o.structure = opt.structure == "uniform" ? CubeStructure::Uniform : CubeStructure::Adaptive;
    o.fill = f == "learned" ? FillMethod::Learned : FillMethod::Recalculation;
    o.learned.neighbours = opt.learned_neighbours;
    o.learned.bandwidth = opt.learned_bandwidth;
    o.learned.reach = opt.learned_reach;
    o.learned_moments = opt.learned_moments;
    o.constraints_source = constraints_source;
    cands.push_back({"moment " + opt.space + " " + std::to_string(opt.lattice) + "^3 fill=" + f, o, nullptr, {}});
  }
  return cands;
}

}  // namespace prism::cli
