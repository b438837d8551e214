// prism: spectral path tracing of RGB glTF scenes with constrained moment
// uplifting. One executable, one subcommand per job.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "tools/commands.h"
#include "common/error.h"

int main(int argc, char** argv) {
  CLI::App app{"prism: spectral rendering of RGB glTF scenes under real illuminants"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print help for every subcommand");
  prism::cli::add_spectrum_command(app);
  prism::cli::add_fit_command(app);
  prism::cli::add_cube_info_command(app);
  prism::cli::add_query_command(app);
  prism::cli::add_eval_command(app);
  prism::cli::add_render_command(app);
  prism::cli::add_compare_command(app);
  prism::cli::add_info_command(app);
  prism::cli::add_diff_command(app);
  prism::cli::add_merge_command(app);
  prism::cli::add_spectrum_at_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const prism::Error& e) {
    std::fprintf(stderr, "prism: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "prism: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "prism: internal error: %s\n", e.what());
    return 2;
  }
  return 0;
}
