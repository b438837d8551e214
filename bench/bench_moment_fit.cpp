// Benchmark for moment-cube fitting (issues 5 and 15, the paper's Table 2):
// the ColorChecker, CES-99 and a synthetic colour atlas of N spectra
// (default 1300: mixtures of pairs of CES-99 / ColorChecker reflectances,
// scaled, i.e. plausible measured shapes; we ship no 1300-entry atlas), in
// the adaptive and the uniform structure. Prints per cube the seeded count
// against the distinct in-cube constraints, the time split seeding /
// fitting / gamut mapping and the loaded size; with an output folder it
// also writes the atlas CSV and every cube there (for `prism eval`).
//   bench_moment_fit [N] [OUT_DIR] [RES] [srgb|wrgb|both]
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <random>
#include <string>

#include "uplift/builtin_data.h"
#include "uplift/moment_fit.h"

using namespace prism;

namespace {

void run(const char* label, MomentFitOptions o, const std::string& out, const std::string& file) {
  MomentFitReport r;
  const std::clock_t c0 = std::clock();
  const MomentCube cube = fit_moment_cube(o, &r);
  const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  const size_t inside = o.constraints.names.size() - r.outside.size();
  std::printf("%-26s %-9s %-5s %8zu %8zu %8zu %8zu %9.1f %9.1f %9.1f %9.1f %9.1f %10.2f\n", label,
              o.structure == CubeStructure::Adaptive ? "adaptive" : "uniform", rgb_space(o.space).name,
              o.constraints.names.size(), inside - r.metamers.size(), r.seeded_constraints, r.metamers.size(),
              r.seconds_seeding, r.seconds_fitting, r.seconds_gamut, r.seconds_total, cpu, cube.memory_bytes() / 1e6);
  std::fflush(stdout);
  if (!out.empty()) write_file_atomically(out + "/" + file, cube.encode());
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 1300;
  const std::string out = argc > 2 ? argv[2] : "";
  const int res = argc > 3 ? std::atoi(argv[3]) : 32;
  const std::string spaces = argc > 4 ? argv[4] : "srgb";
  const SpectraTable cc = parse_spectra_csv(*builtin::find_file("reflectances/colorchecker_n_ohta.csv"), "cc",
                                            SpectrumKind::Reflectance);
  const SpectraTable ces = parse_spectra_csv(*builtin::find_file("reflectances/cie_ces99.csv"), "ces",
                                             SpectrumKind::Reflectance);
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
  if (!out.empty()) write_spectra_csv(out + "/atlas.csv", atlas, "synthetic atlas: bench_moment_fit " + std::to_string(n));

  std::printf("%d^3, max ΔE 0.1; distinct: in-cube constraints that are not metamers (RGB within 1e-5)\n", res);
  std::printf("%-26s %-9s %-5s %8s %8s %8s %8s %9s %9s %9s %9s %9s %10s\n", "constraints", "structure", "space",
              "spectra", "distinct", "seeded", "metamers", "seeding", "fitting", "gamut", "total s", "CPU s",
              "MB loaded");
  char label[64];
  std::snprintf(label, sizeof label, "synthetic atlas of %d", n);
  for (const std::string sp : {"srgb", "wrgb"}) {
    if (spaces != "both" && spaces != sp) continue;
    MomentFitOptions o;
    o.res = res;
    o.space = sp == "srgb" ? RgbSpaceId::SRGB : RgbSpaceId::WRGB;
    for (CubeStructure s : {CubeStructure::Adaptive, CubeStructure::Uniform}) {
      o.structure = s;
      const std::string tag = (s == CubeStructure::Adaptive ? "-adaptive-" : "-uniform-") + sp + ".cube";
      // The uniform lattice only for the atlas (the comparison the issue
      // asks for); the machine is shared.
      if (s == CubeStructure::Adaptive) {
        o.constraints = cc;
        run("ColorChecker", o, out, "colorchecker" + tag);
        o.constraints = ces;
        run("CES-99", o, out, "ces99" + tag);
      }
      o.constraints = atlas;
      run(label, o, out, "atlas" + tag);
    }
  }
  return 0;
}
