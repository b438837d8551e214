#pragma once
// The cross-validation options of `prism eval` (--cross-validate K and the
// fit options of its candidates): their definitions on a CLI11 app and
// their conversion to cross-validation candidates, in one unit shared by the
// `prism` executable (cmd_eval.cpp) and the Python module
// (python/fitting.cpp, prism.cross_validate), so both take the same options
// with the same checks and messages.
#include <cstdint>
#include <string>
#include <vector>

#include "uplift/cross_validation.h"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace prism::cli {

struct EvalCvCliOptions {
  int folds = 0;  // --cross-validate K (0: not given)
  uint64_t seed = 1;
  std::string fills = "recalc,learned", space = "srgb", structure = "adaptive";
  int lattice = 32, learned_neighbours = 0, learned_moments = 0;
  double learned_bandwidth = 0;
  double max_storage_de = 0.1, learned_reach = 0;
};

// Defines --cross-validate and the options that go with it on `sub`;
// returns the --cross-validate option.
CLI::Option* add_eval_cv_options(CLI::App* sub, EvalCvCliOptions& opt);

// The options that only apply with --cross-validate.
const std::vector<const char*>& eval_cv_only_options();

// One moment-fit candidate per --fill method (throws prism::Error for an
// unknown method); `constraints_source` is recorded in the fitted cubes'
// settings.
std::vector<CvCandidate> eval_cv_fit_candidates(const EvalCvCliOptions& opt, const std::string& constraints_source);

}  // namespace prism::cli
