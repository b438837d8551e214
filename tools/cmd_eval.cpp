// prism eval --constraints FILE.csv --cube A [--cube B ...] [--illuminants
// table1|LIST] [--csv|--json]: round-trip ΔE00 of every constraint under
// each illuminant, as the paper's Table 1.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <map>

#include "tools/commands.h"
#include "uplift/spectrum_plot.h"
#include "uplift/constraint_moments.h"
#include "uplift/moments.h"
#include "uplift/rgb_space.h"
#include "uplift/cube_file.h"
#include "common/error.h"
#include "uplift/evaluation.h"
#include "uplift/moment_cube.h"
#include "uplift/builtin_cubes.h"
#include "uplift/spectra_csv.h"

namespace prism::cli {
namespace {

struct Stats {
  double sum = 0, max = 0;
  size_t n = 0, ge1 = 0;
  void add(double d) {
    sum += d;
    max = std::max(max, d);
    ++n;
    ge1 += d >= 1.0;
  }
  double mean() const { return n ? sum / n : 0; }
  double share() const { return n ? double(ge1) / n : 0; }
};

}  // namespace

void add_eval_command(CLI::App& app) {
  struct Options {
    std::string constraints, illuminants = "table1", interp = "spectral", plot;
    std::vector<std::string> cubes;
    bool csv = false, json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("eval", "Round-trip ΔE00 of measured spectra through cubes (Table 1)");
  sub->add_option("--constraints", opt->constraints, "spectra CSV")->required();
  sub->add_option("--cube", opt->cubes, "cube file or builtin name (repeatable)")->required();
  sub->add_option("--illuminants", opt->illuminants, "table1 (the 24 non-LED CIE illuminants) or a list")
      ->capture_default_str();
  sub->add_option("--plot", opt->plot,
                  "write an SVG sheet (paper Fig. 5): per constraint the measured spectrum, its moment "
                  "round trip and every cube's uplift");
  sub->add_option("--interp", opt->interp, "sigmoid cubes: coeff or spectral")
      ->check(CLI::IsMember({"coeff", "spectral"}))->capture_default_str();
  auto* csv = sub->add_flag("--csv", opt->csv, "CSV: cube,constraint,seeded,illuminant,delta_e00");
  sub->add_flag("--json", opt->json, "JSON summary and round trips")->excludes(csv);
  sub->callback([opt] {
    const SpectraTable table = read_spectra_csv(opt->constraints, SpectrumKind::Reflectance);
    const std::vector<std::string> ils = split_illuminant_list(opt->illuminants);
    if (ils.empty()) throw Error("--illuminants: empty list");
    for (const auto& n : ils) illuminant(n);  // fail early on a bad name
    if (opt->csv) std::printf("cube,constraint,seeded,illuminant,delta_e00\n");
    // The plot: measured spectrum and its moment round trip (the first
    // moment cube's stored representation), then one uplift curve per cube.
    std::vector<PlotCurve> legend = {{"measured", "black", false}, {"moment round trip", "#1f77b4", true}};
    std::vector<PlotPanel> panels(table.names.size());
    const char* colours[] = {"#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};
    double plot_max_de = 0;
    std::map<std::string, GridSpectrum> plot_seeds;
    if (opt->json) std::printf("{\"cubes\": [\n");
    for (size_t ci = 0; ci < opt->cubes.size(); ++ci) {
      const std::string& name = opt->cubes[ci];
      const auto up = load_uplifter(name, opt->interp == "coeff" ? Interpolation::Coefficients : Interpolation::Spectra);
      std::string bytes;
      if (const auto* b = builtin_cube(name)) bytes.assign(b->data(), b->size());
      else bytes = read_text_file(name, size_t(4) << 30);
      const DecodedCube d = decode_cube(bytes, name);
      // Constraints a moment cube did not seed are listed and excluded.
      std::vector<bool> seeded(table.names.size(), true);
      std::vector<std::string> unseeded;
      if (d.header.model == CubeModel::Moment) {
        const MomentCube mc = MomentCube::decode(bytes, name);
        std::map<std::string, ConstraintStatus> st;
        for (size_t i = 0; i < mc.constraint_names().size(); ++i) {
          st[mc.constraint_names()[i]] = mc.constraint_status()[i];
          // The plot's round trip: the first moment cube's stored seeds.
          const SeedRep* sd = mc.seed(i);
          if (sd && !plot_seeds.count(mc.constraint_names()[i])) {
            const float* a = mc.seed_lagrange(*sd);
            plot_seeds[mc.constraint_names()[i]] = reconstruct_on_grid(std::vector<double>(a, a + sd->count));
          }
        }
        for (size_t c = 0; c < table.names.size(); ++c) {
          auto it = st.find(table.names[c]);
          seeded[c] = it != st.end() && it->second == ConstraintStatus::Seeded;
          if (!seeded[c]) unseeded.push_back(table.names[c]);
        }
      }
      const std::vector<RoundTrip> rt = round_trips(*up, d.header, table, seeded, ils);
      if (!opt->plot.empty()) {
        if (d.header.model == CubeModel::Moment && plot_max_de == 0) plot_max_de = d.header.max_delta_e;
        legend.push_back({"uplift: " + name, colours[ci % 5], false});
        const SpectrumToRgb to_rgb(rgb_space(d.header.space), illuminant(d.header.illuminant));
        for (size_t c = 0; c < table.names.size(); ++c) {
          GridSpectrum s = table.spectrum(c).on_grid();
          for (double& v : s) v = std::clamp(v, 0.0, 1.0);
          panels[c].title = table.names[c] + (seeded[c] ? "" : " (not seeded)");
          panels[c].curves.resize(2);
          panels[c].curves.push_back(uplift_on_grid(*up, to_rgb.rgb(s)));
        }
      }
      std::map<std::string, Stats> per;
      Stats all;
      for (const RoundTrip& r : rt) {
        if (opt->csv)
          std::printf("%s,%s,%d,%s,%.6f\n", name.c_str(), r.constraint.c_str(), r.seeded ? 1 : 0,
                      r.illuminant.c_str(), r.delta_e);
        if (!r.seeded) continue;
        per[r.illuminant].add(r.delta_e);
        all.add(r.delta_e);
      }
      if (opt->csv) continue;
      if (opt->json) {
        std::printf("  {\"cube\": \"%s\", \"description\": \"%s\", \"unseeded\": [", name.c_str(), up->describe().c_str());
        for (size_t i = 0; i < unseeded.size(); ++i) std::printf("%s\"%s\"", i ? ", " : "", unseeded[i].c_str());
        std::printf("],\n   \"per_illuminant\": {");
        bool first = true;
        for (const auto& n : ils) {
          const Stats& s = per[n];
          std::printf("%s\"%s\": {\"mean\": %.6f, \"share_ge_1\": %.6f, \"max\": %.6f}", first ? "" : ", ",
                      n.c_str(), s.mean(), s.share(), s.max);
          first = false;
        }
        std::printf("},\n   \"overall\": {\"mean\": %.6f, \"share_ge_1\": %.6f, \"max\": %.6f, \"round_trips\": %zu}}%s\n",
                    all.mean(), all.share(), all.max, all.n, ci + 1 < opt->cubes.size() ? "," : "");
        continue;
      }
      std::printf("%s: %s\n", name.c_str(), up->describe().c_str());
      std::printf("  %zu of %zu constraints evaluated", table.names.size() - unseeded.size(), table.names.size());
      if (!unseeded.empty()) {
        std::printf("; %zu unseeded, excluded:", unseeded.size());
        for (const auto& u : unseeded) std::printf(" %s;", u.c_str());
      }
      std::printf("\n  %-10s %10s %10s %10s\n", "illuminant", "mean ΔE", "ΔE>=1", "max ΔE");
      for (const auto& n : ils) {
        const Stats& s = per[n];
        std::printf("  %-10s %10.4f %9.2f%% %10.4f\n", n.c_str(), s.mean(), 100 * s.share(), s.max);
      }
      std::printf("  %-10s %10.4f %9.3f%% %10.4f   (%zu round trips)\n\n", "overall", all.mean(), 100 * all.share(),
                  all.max, all.n);
    }
    if (opt->json) std::printf("]}\n");
    if (!opt->plot.empty()) {
      for (size_t c = 0; c < table.names.size(); ++c) {
        GridSpectrum s = table.spectrum(c).on_grid();
        for (double& v : s) v = std::clamp(v, 0.0, 1.0);
        panels[c].curves[0] = s;
        if (auto it = plot_seeds.find(table.names[c]); it != plot_seeds.end()) {
          panels[c].curves[1] = it->second;
        } else {
          // Not seeded by a moment cube: what the coefficient-count rule
          // would store (defaults of prism fit, at the cube's max ΔE).
          ConstraintMomentOptions co;
          co.max_delta_e = plot_max_de > 0 ? plot_max_de : 0.1;
          panels[c].curves[1] = reconstruct_on_grid(represent_constraint(s, co).lagrange);
        }
      }
      write_file_atomically(opt->plot, spectrum_sheet_svg(legend, panels));
      std::fprintf(stderr, "wrote %s\n", opt->plot.c_str());
    }
  });
}

}  // namespace prism::cli
