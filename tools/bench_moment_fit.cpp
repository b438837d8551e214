// Benchmark for moment-cube fitting (issue 5, the paper's Table 2): the
// ColorChecker-seeded 32^3 sRGB cube and a synthetic colour atlas of N
// spectra (default 1300: mixtures of pairs of CES-99 / ColorChecker
// reflectances, scaled, i.e. plausible measured shapes; we ship no 1300-entry
// atlas). Prints the time split seeding / fitting / gamut mapping.
#include <cstdio>
#include <cstdlib>
#include <random>

#include "uplift/builtin_data.h"
#include "uplift/moment_fit.h"

using namespace prism;

namespace {

void run(const char* label, MomentFitOptions o) {
  MomentFitReport r;
  const MomentCube cube = fit_moment_cube(o, &r);
  std::printf("%-34s %8zu %8zu %10.1f %10.1f %10.1f %10.1f %10.2f\n", label, o.constraints.names.size(),
              r.seeded_constraints, r.seconds_seeding, r.seconds_fitting, r.seconds_gamut, r.seconds_total,
              cube.memory_bytes() / 1e6);
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 1300;
  const SpectraTable cc = parse_spectra_csv(*builtin::find_file("reflectances/colorchecker_n_ohta.csv"), "cc",
                                            SpectrumKind::Reflectance);
  const SpectraTable ces = parse_spectra_csv(*builtin::find_file("reflectances/cie_ces99.csv"), "ces",
                                             SpectrumKind::Reflectance);
  std::printf("%-34s %8s %8s %10s %10s %10s %10s %10s\n", "cube (sRGB 32^3, max ΔE 0.1)", "spectra", "seeded",
              "seeding s", "fitting s", "gamut s", "total s", "MB loaded");
  MomentFitOptions o;
  o.res = 32;
  o.constraints = cc;
  run("ColorChecker", o);

  SpectraTable atlas;
  atlas.wavelengths = ces.wavelengths;  // both sets are 380..780 nm, 5 nm
  std::mt19937 rng(5);
  std::uniform_int_distribution<size_t> pick(0, ces.names.size() + cc.names.size() - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto column = [&](size_t i) -> const std::vector<double>& {
    return i < ces.names.size() ? ces.columns[i] : cc.columns[i - ces.names.size()];
  };
  for (int k = 0; k < n; ++k) {
    const auto& a = column(pick(rng));
    const auto& b = column(pick(rng));
    const double t = u(rng), scale = 0.35 + 0.65 * u(rng);
    std::vector<double> s(a.size());
    for (size_t i = 0; i < s.size(); ++i) s[i] = scale * (t * a[i] + (1 - t) * b[i]);
    atlas.columns.push_back(std::move(s));
    atlas.names.push_back("synthetic" + std::to_string(k));
  }
  o.constraints = atlas;
  char label[64];
  std::snprintf(label, sizeof label, "synthetic atlas of %d", n);
  run(label, o);
  return 0;
}
