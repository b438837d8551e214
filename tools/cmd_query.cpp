// prism query --cube FILE|builtin-... --rgb IN.csv [--wavelengths 360:830:5]
// [--interp coeff|spectral]: the uplifted reflectance of each RGB row.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "tools/commands.h"
#include "common/error.h"
#include "uplift/spectra_csv.h"
#include "uplift/uplifter.h"
#include "uplift/wavelengths.h"

namespace prism::cli {
namespace {

std::vector<float> parse_wavelengths(const std::string& spec) {
  double a, b, s;
  char c1, c2;
  std::istringstream in(spec);
  if (!(in >> a >> c1 >> b >> c2 >> s) || c1 != ':' || c2 != ':' || !in.eof() ||
      !std::isfinite(a) || !std::isfinite(b) || !std::isfinite(s))
    throw Error("--wavelengths: '" + spec + "' is not start:end:step");
  if (s <= 0 || b < a) throw Error("--wavelengths: need step > 0 and end >= start");
  if (a < kLambdaMin || b > kLambdaMax)
    throw Error("--wavelengths: range must lie inside 360..830 nm");
  if ((b - a) / s > 100000) throw Error("--wavelengths: more than 100000 wavelengths");
  std::vector<float> out;
  for (int i = 0;; ++i) {
    const double l = a + i * s;
    if (l > b + 1e-9) break;
    out.push_back(static_cast<float>(l));
  }
  return out;
}

}  // namespace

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
    const std::vector<float> lambdas = parse_wavelengths(opt->wavelengths);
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
      for (size_t i = 0; i < lambdas.size(); i += 4) {
        float l4[4], o4[4];
        for (int j = 0; j < 4; ++j) l4[j] = lambdas[std::min(i + j, lambdas.size() - 1)];
        uplifter->reflectance(v.data(), l4, o4);
        for (size_t j = 0; j < 4 && i + j < lambdas.size(); ++j) refl[i + j] = o4[j];
      }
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
