// prism: spectral path tracing of RGB glTF scenes with constrained moment
// uplifting. One executable, one subcommand per job.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "common/error.h"
#include "renderer/job/build_info.h"
#include "tools/cli_errors.h"
#include "tools/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"prism: spectral rendering of RGB glTF scenes under real illuminants"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print help for every subcommand");
  std::string version = prism::render::build_info(PRISM_VERSION);
  if (!version.empty() && version.back() == '\n') version.pop_back();
  app.set_version_flag("--version", version, "Print the version, the instruction set and the libraries' versions");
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
  prism::cli::add_mismatch_command(app);
  // Unknown commands and options first, with a "did you mean".
  const std::string bad = prism::cli::check_command_line(app, argc, argv);
  if (!bad.empty()) {
    std::fprintf(stderr, "%s\n", bad.c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s\n", prism::cli::reword_parse_error(e, argc, argv).c_str());
    return 2;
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
