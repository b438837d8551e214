#pragma once
// Each subcommand of `prism` lives in its own cmd_<name>.cpp and registers
// itself on the CLI11 app here. Commands report bad input by throwing
// prism::Error; main() prints its one line and exits non-zero.
namespace CLI {
class App;
}

namespace prism::cli {

void add_spectrum_command(CLI::App& app);
void add_fit_command(CLI::App& app);
void add_cube_info_command(CLI::App& app);
void add_query_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_info_command(CLI::App& app);
void add_diff_command(CLI::App& app);
void add_merge_command(CLI::App& app);
void add_spectrum_at_command(CLI::App& app);
void add_mismatch_command(CLI::App& app);

}  // namespace prism::cli
