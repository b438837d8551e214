// prism query --cube FILE|builtin-... --rgb IN.csv [--wavelengths 360:830:5]
// [--interp coeff|spectral]: the uplifted reflectance of each RGB row.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "tools/commands.h"
#include "tools/wavelength_range.h"
#include "uplift/evaluation.h"
#include "common/error.h"
#include "uplift/spectra_csv.h"
#include "uplift/uplifter.h"
#include "uplift/wavelengths.h"

namespace prism::cli {

void add_query_command(CLI::App& app) {
  struct Options {
    std::string cube = "builtin-moment-srgb", rgb, wavelengths = "360:830:5", interp = "spectral";
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("query", "Uplift RGB rows of a CSV (header r,g,b) with a cube");
  sub->add_option("--cube", opt->cube, "cube file or builtin-sigmoid-srgb|builtin-sigmoid-wrgb|builtin-moment-srgb")
      ->capture_default_str();
  sub->add_option("--rgb", opt->rgb, "CSV with header r,g,b: linear RGB of the cube's space")->required();
  sub->add_option("--wavelengths", opt->wavelengths, "start:end:step in nm, end included")->capture_default_str();
  sub->add_option("--interp", opt->interp, "sigmoid cubes: coeff or spectral")
      ->check(CLI::IsMember({"coeff", "spectral"}))->capture_default_str();
  sub->callback([opt] {
    const std::vector<float> lambdas = parse_wavelength_range(opt->wavelengths);
    const std::string text = read_text_file(opt->rgb, 1u << 30);
    const auto uplifter = load_uplifter(
        opt->cube, opt->interp == "coeff" ? Interpolation::Coefficients : Interpolation::Spectra);
    std::istringstream in(text);
    std::string line;
    size_t line_no = 0;
    bool header = false;
    std::vector<std::array<float, 3>> rows;
    while (std::getline(in, line)) {
      ++line_no;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty() || line[0] == '#') continue;
      if (!header) {
        if (line != "r,g,b") throw Error(opt->rgb + ":" + std::to_string(line_no) + ": header must be 'r,g,b'");
        header = true;
        continue;
      }
      std::array<float, 3> v{};
      std::istringstream cells(line);
      std::string cell;
      int n = 0;
      while (std::getline(cells, cell, ',')) {
        if (n >= 3) throw Error(opt->rgb + ":" + std::to_string(line_no) + ": more than 3 cells");
        char* end = nullptr;
        const double d = std::strtod(cell.c_str(), &end);
        if (cell.empty() || *end != '\0')
          throw Error(opt->rgb + ":" + std::to_string(line_no) + ": '" + cell + "' is not a number");
        if (!std::isfinite(d)) throw Error(opt->rgb + ":" + std::to_string(line_no) + ": '" + cell + "' is not finite");
        v[n++] = static_cast<float>(d);
      }
      if (n != 3) throw Error(opt->rgb + ":" + std::to_string(line_no) + ": expected 3 cells, found " + std::to_string(n));
      rows.push_back(v);
    }
    if (!header) throw Error(opt->rgb + ": empty file (no header 'r,g,b')");
    std::string out = "r,g,b";
    char buf[64];
    for (float l : lambdas) {
      std::snprintf(buf, sizeof buf, ",%g", l);
      out += buf;
    }
    out += '\n';
    std::vector<float> refl(lambdas.size());
    for (const auto& v : rows) {
      uplift_at(*uplifter, v.data(), lambdas.data(), lambdas.size(), refl.data());
      std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g", v[0], v[1], v[2]);
      out += buf;
      for (float r : refl) {
        std::snprintf(buf, sizeof buf, ",%.7g", r);
        out += buf;
      }
      out += '\n';
    }
    std::fwrite(out.data(), 1, out.size(), stdout);
  });
}

}  // namespace prism::cli
