// Benchmark for the constraint representation (issue 5): per shipped
// reflectance set, the paper's exact-moment rule against represent_constraint
// (exact moments, else fitted multipliers), at max ΔE 0.1 under FL11.
// Columns: mean |c|, constraints meeting the rule, and the round trip of the
// representation alone (no cube) over the 24 Table 1 illuminants: mean ΔE00,
// share >= 1, max; and the worst 5 nm sample deviation. Also the time.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "uplift/builtin_data.h"
#include "uplift/colorimetry.h"
#include "uplift/constraint_moments.h"
#include "uplift/illuminant.h"
#include "uplift/moments.h"
#include "uplift/spectra_csv.h"

using namespace prism;

int main(int argc, char** argv) {
  const double tol = argc > 1 ? std::atof(argv[1]) : 0.01;
  const int last = argc > 2 ? std::atoi(argv[2]) : 21;
  std::vector<Colorimeter> cms;
  for (const auto& n : table1_illuminant_names()) cms.emplace_back(illuminant(n));
  std::printf("max ΔE 0.1 (FL11), sample tolerance %.3f, |c| <= %d\n", tol, last);
  std::printf("%-14s %-8s %6s %8s %8s %9s %7s %9s %8s\n", "set", "rule", "mean|c|", "meets", "meanΔE",
              "share>=1", "maxΔE", "maxsample", "ms/spec");
  for (const char* file : {"reflectances/colorchecker_n_ohta.csv", "reflectances/cie_ces99.csv"}) {
    const SpectraTable t = parse_spectra_csv(*builtin::find_file(file), file, SpectrumKind::Reflectance);
    for (int rule = 0; rule < 2; ++rule) {
      double sum_n = 0, sum_de = 0, max_de = 0, max_s = 0;
      int meets = 0, ge1 = 0, count = 0;
      const auto t0 = std::chrono::steady_clock::now();
      for (size_t c = 0; c < t.names.size(); ++c) {
        GridSpectrum g = t.spectrum(c).on_grid();
        for (double& v : g) v = std::clamp(v, 0.0, 1.0);
        std::vector<double> lagrange;
        int n;
        bool ok;
        if (rule == 0) {
          CoefficientChoice ch = choose_coefficient_count(g, 0.1, 4, last);
          lagrange = prepare_lagrange(ch.moments.data(), ch.count);
          n = ch.count;
          ok = ch.sufficient;
        } else {
          ConstraintMomentOptions o;
          o.max_sample_error = tol;
          o.last = last;
          ConstraintMoments cm = represent_constraint(g, o);
          lagrange = cm.lagrange;
          n = cm.count;
          ok = cm.sufficient;
        }
        const GridSpectrum r = reconstruct_on_grid(lagrange);
        sum_n += n;
        meets += ok;
        for (int i = 0; i < kGridCount; i += 5) max_s = std::max(max_s, std::abs(r[i] - g[i]));
        for (const Colorimeter& cm : cms) {
          const double de = ciede2000(xyz_to_lab(cm.xyz(g), cm.white()), xyz_to_lab(cm.xyz(r), cm.white()));
          sum_de += de;
          max_de = std::max(max_de, de);
          ge1 += de >= 1;
          ++count;
        }
      }
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      std::printf("%-14.14s %-8s %6.1f %4d/%-3zu %8.4f %8.2f%% %7.3f %9.4f %8.2f\n", file + 13,
                  rule ? "fitted" : "exact", sum_n / t.names.size(), meets, t.names.size(), sum_de / count,
                  100.0 * ge1 / count, max_de, max_s, ms / t.names.size());
    }
  }
}
