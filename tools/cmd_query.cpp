// prism query --cube FILE|builtin-... --rgb IN.csv [--wavelengths 360:830:5]
// [--interp coeff|spectral]: the uplifted reflectance of each RGB row.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <cstdio>
#include <sstream>

#include "tools/commands.h"
#include "tools/rgb_csv.h"
#include "tools/wavelength_range.h"
#include "common/error.h"
#include "uplift/evaluation.h"
#include "uplift/spectra_csv.h"
#include "uplift/uplifter.h"
#include "uplift/wavelengths.h"

namespace prism::cli {
namespace {

// The input rows, each as its three cells exactly as given (echoed so) and
// their values.
struct RgbRow {
  std::array<std::string, 3> cells;
  std::array<float, 3> v{};
  size_t line = 0;
};

bool inline_triple(const std::string& text) {
  int commas = 0;
  for (char c : text) {
    if (c == ',') ++commas;
    else if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E' || c == ' '))
      return false;
  }
  return commas == 2;
}

// One data line "r,g,b" of `source`.
RgbRow parse_row(const std::string& line, const std::string& source, size_t line_no) {
  RgbRow row;
  row.line = line_no;
  row.v = parse_rgb_row(line, source + (line_no ? ":" + std::to_string(line_no) : ""), &row.cells);
  return row;
}

std::vector<RgbRow> parse_rgb_csv(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  size_t line_no = 0;
  bool header = false;
  std::vector<RgbRow> rows;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line != "r,g,b") throw Error(source + ":" + std::to_string(line_no) + ": header must be 'r,g,b'");
      header = true;
      continue;
    }
    rows.push_back(parse_row(line, source, line_no));
  }
  if (!header) throw Error(source + ": empty file (no header 'r,g,b')");
  return rows;
}

}  // namespace

void add_query_command(CLI::App& app) {
  struct Options {
    std::string cube = "builtin-moment-srgb", rgb, wavelengths = "360:830:5", interp = "spectral";
    bool spectra = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("query", "Uplift RGB rows (a CSV with header r,g,b, stdin, or R,G,B) with a cube");
  sub->add_option("--cube", opt->cube, "cube file or builtin-sigmoid-srgb|builtin-sigmoid-wrgb|builtin-moment-srgb")
      ->capture_default_str();
  sub->add_option("--rgb", opt->rgb,
                  "linear RGB of the cube's space: a CSV with header r,g,b, '-' for that CSV on stdin, or one "
                  "triple R,G,B")
      ->required();
  sub->add_option("--wavelengths", opt->wavelengths, "start:end:step in nm, end included")->capture_default_str();
  sub->add_option("--interp", opt->interp, "sigmoid cubes: coeff or spectral")
      ->check(CLI::IsMember({"coeff", "spectral"}))->capture_default_str();
  sub->add_flag("--spectra", opt->spectra,
                "write the spectra CSV layout (wavelength_nm,<r g b>,...: one column per input row) that "
                "`prism spectrum` reads, instead of one row per input (r,g,b,<nm>...)");
  sub->callback([opt] {
    const std::vector<float> lambdas = parse_wavelength_range(opt->wavelengths);
    std::vector<RgbRow> rows;
    std::string source = opt->rgb;
    std::error_code ec;
    if (opt->rgb == "-") {
      source = "stdin";
      std::ostringstream all;
      all << std::cin.rdbuf();
      rows = parse_rgb_csv(all.str(), source);
    } else if (inline_triple(opt->rgb) && !std::filesystem::exists(opt->rgb, ec)) {
      source = "--rgb";
      rows.push_back(parse_row(opt->rgb, source, 0));
    } else {
      rows = parse_rgb_csv(read_text_file(opt->rgb, 1u << 30), source);
    }
    const auto uplifter = load_uplifter(
        opt->cube, opt->interp == "coeff" ? Interpolation::Coefficients : Interpolation::Spectra);
    // The lookup clamps each component to [0, 1] (README, Conventions):
    // said once per row it changes, so an out-of-range input is not silent.
    size_t clamped = 0;
    for (const RgbRow& r : rows) {
      // The clamped triple, written with the input's own cells where unchanged.
      std::string as;
      bool changed = false;
      for (int k = 0; k < 3; ++k) {
        const float x = r.v[size_t(k)];
        const bool low = !(x >= 0.0f), high = x > 1.0f;
        changed |= low || high;
        as += (k ? "," : "") + (low ? std::string("0") : high ? std::string("1") : r.cells[k]);
      }
      if (!changed) continue;
      if (++clamped <= 10) {
        const char* b = as.c_str();
        std::fprintf(stderr, "prism: warning: %s%s: %s,%s,%s is outside [0, 1]: uplifted as %s (the lookup clamps)\n",
                     source.c_str(), r.line ? (":" + std::to_string(r.line)).c_str() : "", r.cells[0].c_str(),
                     r.cells[1].c_str(), r.cells[2].c_str(), b);
      }
    }
    if (clamped > 10) std::fprintf(stderr, "prism: warning: %s: %zu rows clamped in all\n", source.c_str(), clamped);
    std::vector<std::vector<float>> spectra;
    for (const RgbRow& r : rows) {
      std::vector<float> refl(lambdas.size());
      // The lookup loop prism.Cube.query shares (uplift/evaluation.h).
      uplift_at(*uplifter, r.v.data(), lambdas.data(), lambdas.size(), refl.data());
      spectra.push_back(std::move(refl));
    }
    std::string out;
    char buf[64];
    if (opt->spectra) {
      // Column names: the input triple as given, "#2"... for repeats.
      out = "wavelength_nm";
      std::vector<std::string> names;
      for (const RgbRow& r : rows) {
        std::string n = r.cells[0] + " " + r.cells[1] + " " + r.cells[2];
        int k = 1;
        std::string unique = n;
        while (std::find(names.begin(), names.end(), unique) != names.end()) unique = n + " #" + std::to_string(++k);
        names.push_back(unique);
        out += "," + unique;
      }
      out += '\n';
      for (size_t i = 0; i < lambdas.size(); ++i) {
        std::snprintf(buf, sizeof buf, "%g", lambdas[i]);
        out += buf;
        for (const auto& s : spectra) {
          std::snprintf(buf, sizeof buf, ",%.7g", s[i]);
          out += buf;
        }
        out += '\n';
      }
    } else {
      out = "r,g,b";
      for (float l : lambdas) {
        std::snprintf(buf, sizeof buf, ",%g", l);
        out += buf;
      }
      out += '\n';
      for (size_t k = 0; k < rows.size(); ++k) {
        out += rows[k].cells[0] + "," + rows[k].cells[1] + "," + rows[k].cells[2];
        for (float r : spectra[k]) {
          std::snprintf(buf, sizeof buf, ",%.7g", r);
          out += buf;
        }
        out += '\n';
      }
    }
    std::fwrite(out.data(), 1, out.size(), stdout);
  });
}

}  // namespace prism::cli
