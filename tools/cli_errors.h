#pragma once
// The command line's own mistakes in prism's one-line style (issue 29):
// `prism: unknown command 'rendr' (did you mean render?)`,
// `prism render: unknown option '--samples-per-pixel' (did you mean --spp?)`.
// Unknown commands and options are caught before CLI11 parses (its
// messages name neither the subcommand nor a likely fix); CLI11's other
// errors are re-worded with the same prefix.
#include <string>
#include <vector>

namespace CLI {
class App;
class ParseError;
}  // namespace CLI

namespace prism::cli {

// "" when every command and option of argv is known to `app`, else the
// line to print (without a trailing newline).
std::string check_command_line(CLI::App& app, int argc, const char* const* argv);

// A CLI11 parse error as one prism line.
std::string reword_parse_error(const CLI::ParseError& e, int argc, const char* const* argv);

// Parses argv (program name, subcommand, its arguments) on `app` as `prism`
// does, for callers other than main() (the Python module): unknown commands
// and options and CLI11's errors throw prism::Error with the line `prism`
// prints.
void parse_as_prism(CLI::App& app, const std::vector<std::string>& argv);

// Levenshtein distance (the "did you mean" measure).
size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace prism::cli
