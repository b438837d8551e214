#pragma once
// The options of `prism fit`: their definitions on a CLI11 app and their
// conversion to the fitters' options, in one unit shared by the `prism`
// executable (cmd_fit.cpp) and the Python module (python/fitting.cpp), so
// both take the same options with the same checks and messages.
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
  std::vector<std::string> keep;
  double metamer_tolerance = 1e-5;
  int res = 0;
  double max_de = 0.1;
  int threads = 0;
  int max_coefficients = 64;
  double max_sample_error = 0.01;
};

// Defines every option of `prism fit` on `sub` (-o required unless
// output_required is false); the values land in the returned options.
std::shared_ptr<FitCliOptions> add_fit_options(CLI::App* sub, bool output_required = true);

// The parsed options as the fitters' options (throws prism::Error).
// `constraints`: the constraint spectra when the caller has them (the
// Python module); nullptr: read the --constraints CSV.
SigmoidFitOptions sigmoid_fit_options(const FitCliOptions& opt);
MomentFitOptions moment_fit_options(const FitCliOptions& opt, const SpectraTable* constraints = nullptr);

}  // namespace prism::cli
