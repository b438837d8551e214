// prism fit --model sigmoid|moment ... -o FILE: builds an uplift cube.
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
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
    std::unique_ptr<tbb::global_control> threads;
    if (opt->threads > 0)
      threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      opt->threads);
    if (opt->model == "sigmoid") {
      const SigmoidFitOptions o = sigmoid_fit_options(*opt);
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
    const MomentFitOptions o = moment_fit_options(*opt);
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
