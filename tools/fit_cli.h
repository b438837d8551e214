#pragma once
// The options of `prism fit`: their definitions on a CLI11 app and their
// conversion to the fitters' options, in one unit shared by the `prism`
// executable (cmd_fit.cpp) and the Python module (python/fitting.cpp), so
// both take the same options with the same checks and messages.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "uplift/moment_fit.h"
#include "uplift/sigmoid_fit.h"

namespace CLI {
class App;
}

namespace prism::cli {

struct FitCliOptions {
  std::string model = "sigmoid", space = "srgb", illuminant, output, constraints, structure = "adaptive";
  std::string observer;  // --observer (issue 34; sigmoid only so far; "" : CIE 1931 2°)
  std::vector<std::string> keep;
  double metamer_tolerance = 1e-5;
  int res = 0;             // --lattice (0: the model's default)
  int res_deprecated = 0;  // --res, the old spelling (0: not given)
  double max_de = 0.1;     // --max-storage-de
  double max_de_deprecated = -1;  // --max-de, the old spelling (< 0: not given)
  std::string fill;  // --fill recalc|learned ("": not given, learned)
  int learned_neighbours = 0, learned_moments = 0;
  double learned_bandwidth = 0;
  double learned_reach = 0;
  int threads = 0;  // 0: all cores
  int max_coefficients = 64;
  double max_sample_error = 0.01;
};

// Defines every option of `prism fit` on `sub` (-o required unless
// output_required is false); the values land in the returned options.
std::shared_ptr<FitCliOptions> add_fit_options(CLI::App* sub, bool output_required = true);

// The parsed options as the fitters' options (throws prism::Error). The
// deprecated spellings (--res, --max-de) print one warning each and apply
// when the new ones are not given.
// `constraints`: the constraint spectra when the caller has them (the
// Python module); nullptr: read the --constraints CSV.
SigmoidFitOptions sigmoid_fit_options(const FitCliOptions& opt);
MomentFitOptions moment_fit_options(const FitCliOptions& opt, const SpectraTable* constraints = nullptr);

// A fitted cube as `prism fit` reports it: the file's bytes, the bytes it
// takes loaded, and the report (sigmoid: its two lines without the final
// newline, to which the CLI adds "; wrote FILE"; moment: the fit report).
struct FitResult {
  std::string bytes, report;
  size_t loaded_bytes = 0;
};
using FitProgress = std::function<void(size_t done, size_t total)>;

// Fits on at most opt.threads threads (0: all cores), the executable and the
// Python module alike.
FitResult run_sigmoid_fit(const FitCliOptions& opt, const SigmoidFitOptions& o, const FitProgress& progress);
FitResult run_moment_fit(const FitCliOptions& opt, const MomentFitOptions& o, const FitProgress& progress);

}  // namespace prism::cli
