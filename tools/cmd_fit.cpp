// prism fit --model sigmoid|moment ... -o FILE: builds an uplift cube.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "tools/commands.h"
#include "tools/fit_cli.h"
#include "common/progress.h"
#include "common/error.h"
#include "uplift/moment_fit.h"
#include "uplift/sigmoid_fit.h"
#include "uplift/spectra_csv.h"

namespace prism::cli {

void add_fit_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("fit", "Fit an uplift cube (sigmoid, or constrained moment) and write it");
  // The options and their conversion to fitter options: tools/fit_cli.cpp.
  auto opt = add_fit_options(sub);
  sub->callback([opt] {
    if (opt->model == "sigmoid") {
      const SigmoidFitOptions o = sigmoid_fit_options(*opt);
      ProgressBar bar("fitting sigmoid cube");
      const FitResult r = run_sigmoid_fit(*opt, o, [&](size_t d, size_t t) { bar.update(d, t); });
      bar.finish();
      write_file_atomically(opt->output, r.bytes);
      std::printf("%s; wrote %s\n", r.report.c_str(), opt->output.c_str());
      return;
    }
    const MomentFitOptions o = moment_fit_options(*opt);
    ProgressBar bar("fitting moment cube");
    const FitResult r = run_moment_fit(*opt, o, [&](size_t d, size_t t) { bar.update(d, t); });
    bar.finish();
    write_file_atomically(opt->output, r.bytes);
    std::fputs(r.report.c_str(), stdout);
    std::printf("wrote %s (%zu bytes; %zu bytes loaded)\n", opt->output.c_str(), r.bytes.size(), r.loaded_bytes);
  });
}

}  // namespace prism::cli
