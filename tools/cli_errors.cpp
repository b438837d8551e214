#include "tools/cli_errors.h"

#include <CLI/CLI.hpp>

#include "common/error.h"
#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <vector>

namespace prism::cli {
namespace {

// Names other renderers and tools use for prism's options (Blender, pbrt,
// Mitsuba, ImageMagick), suggested when the edit distance finds nothing.
const std::pair<const char*, const char*> kSynonyms[] = {
    {"--samples-per-pixel", "--spp"}, {"--samples-pixel", "--spp"}, {"--pixel-samples", "--spp"},
    {"--resolution", "--res"},        {"--width", "--res"},          {"--height", "--res"},
    {"--size", "--res"},              {"--depth", "--max-depth"},    {"--bounces", "--max-depth"},
    {"--max-bounces", "--max-depth"}, {"--maxdepth", "--max-depth"}, {"--envmap", "--env-map"},
    {"--hdri", "--env-map"},          {"--environment", "--env-map"}, {"--timeout", "--time-limit"},
    {"--time", "--time-limit"},       {"--out", "--output"},         {"--light", "--illuminant"},
    {"--threads-count", "--threads"}, {"--jobs", "--threads"},       {"--field-of-view", "--fov"},
};

std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_d = std::string::npos;
  for (const std::string& c : candidates) {
    const size_t d = edit_distance(word, c);
    if (d < best_d) best_d = d, best = c;
  }
  // Close enough to be a typo: at most a third of the word, at least 2.
  const size_t limit = std::max<size_t>(2, word.size() / 3);
  return best_d <= limit ? best : "";
}

std::string suggestion(const std::string& word, const std::vector<std::string>& candidates) {
  std::string s = closest(word, candidates);
  if (s.empty())
    for (const auto& [from, to] : kSynonyms)
      if (word == from && std::find(candidates.begin(), candidates.end(), to) != candidates.end()) s = to;
  return s.empty() ? "" : " (did you mean " + s + "?)";
}

bool is_number(const std::string& t) {
  char* end = nullptr;
  std::strtod(t.c_str(), &end);
  return end && *end == 0;
}

CLI::App* find_subcommand(CLI::App& app, const std::string& name) {
  for (CLI::App* s : app.get_subcommands({}))
    if (s->get_name() == name) return s;
  return nullptr;
}

}  // namespace

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string check_command_line(CLI::App& app, int argc, const char* const* argv) {
  if (argc < 2) return "prism: no command given (prism --help lists them)";
  const std::string first = argv[1];
  std::vector<std::string> commands;
  for (CLI::App* s : app.get_subcommands({})) commands.push_back(s->get_name());
  if (first.empty()) return "prism: empty command";
  if (first[0] == '-') {
    for (const char* known : {"--help", "-h", "--help-all", "--version"})
      if (first == known) return "";
    return "prism: unknown option '" + first + "' before the command" +
           suggestion(first, {"--help", "--help-all", "--version"}) + " (prism --help lists the commands)";
  }
  CLI::App* sub = find_subcommand(app, first);
  if (!sub) {
    const std::string hint = suggestion(first, commands);
    return "prism: unknown command '" + first + "'" + (hint.empty() ? " (prism --help lists them)" : hint);
  }
  std::vector<std::string> longs;
  std::string shorts;
  for (const CLI::Option* o : sub->get_options()) {
    for (const std::string& n : o->get_lnames()) longs.push_back("--" + n);
    for (const std::string& n : o->get_snames()) shorts += n;
  }
  longs.push_back("--help");
  shorts += 'h';
  std::vector<std::string> visible;  // hidden (deprecated) names are not suggested
  for (const CLI::Option* o : sub->get_options())
    if (!o->get_group().empty())
      for (const std::string& n : o->get_lnames()) visible.push_back("--" + n);
  const std::string prefix = "prism " + first + ": ";
  for (int i = 2; i < argc; ++i) {
    const std::string t = argv[i];
    if (t == "--") break;  // the rest are positional
    if (t.size() < 2 || t[0] != '-' || is_number(t) || std::isdigit(static_cast<unsigned char>(t[1])) || t[1] == '.')
      continue;
    if (t[1] == '-') {
      const std::string name = t.substr(0, t.find('='));
      if (std::find(longs.begin(), longs.end(), name) == longs.end()) {
        const std::string hint = suggestion(name, visible);
        return prefix + "unknown option '" + name + "'" + (hint.empty() ? " (prism " + first + " --help lists them)" : hint);
      }
    } else if (shorts.find(t[1]) == std::string::npos) {
      return prefix + "unknown option '" + t.substr(0, 2) + "'" + " (prism " + first + " --help lists them)";
    }
  }
  return "";
}

std::string reword_parse_error(const CLI::ParseError& e, int argc, const char* const* argv) {
  std::string prefix = "prism: ";
  if (argc >= 2 && argv[1][0] != '-') prefix = "prism " + std::string(argv[1]) + ": ";
  std::string what = e.what();
  const std::string extras = "The following argument";
  if (what.rfind(extras, 0) == 0) {
    const size_t colon = what.find(": ");
    what = "unexpected argument" + std::string(what.find("arguments were") != std::string::npos ? "s" : "") + " " +
           (colon == std::string::npos ? what : what.substr(colon + 2)) + " (one scene / input per command)";
  } else if (what.rfind("Could not convert: ", 0) == 0) {
    // "Could not convert: --spp = abc"
    const std::string rest = what.substr(19);
    const size_t eq = rest.find(" = ");
    what = eq == std::string::npos ? "cannot read " + rest
                                   : rest.substr(0, eq) + ": '" + rest.substr(eq + 3) + "' is not a valid value";
  } else if (!what.empty()) {
    what[0] = char(std::tolower(static_cast<unsigned char>(what[0])));
  }
  std::replace(what.begin(), what.end(), '\n', ' ');
  return prefix + what;
}

void parse_as_prism(CLI::App& app, const std::vector<std::string>& argv) {
  std::vector<const char*> args;
  for (const std::string& a : argv) args.push_back(a.c_str());
  const int argc = int(args.size());
  const std::string bad = check_command_line(app, argc, args.data());
  if (!bad.empty()) throw Error(bad);
  try {
    app.parse(argc, args.data());
  } catch (const CLI::ParseError& e) {
    throw Error(reword_parse_error(e, argc, args.data()));
  }
}

}  // namespace prism::cli
