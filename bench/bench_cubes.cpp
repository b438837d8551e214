// Benchmark for cubes (issues 4 and 15): round-trip accuracy of 10,000
// random sRGB colours under D65 and nanoseconds per 4-wavelength lookup
// through the built-in cubes and any cube files given, compared in one run.
//   bench_cubes [CUBE ...] [--spectra FILE.csv ...]
// With --spectra, also the paper's Table 1 figures over every spectrum of
// each CSV whose RGB lies inside the cube (seeded or not, constraint or
// held out): 24-illuminant mean ΔE00 and share of round trips >= 1.
#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "uplift/colorimetry.h"
#include "uplift/cube_file.h"
#include "uplift/evaluation.h"
#include "uplift/illuminant.h"
#include "uplift/builtin_cubes.h"
#include "uplift/sigmoid_cube.h"
#include "uplift/spectra_csv.h"
#include "uplift/uplifter.h"

using namespace prism;

namespace {

double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// Mean ΔE00 and share >= 1 over every in-cube spectrum of `t`, 24 illuminants.
void table1(const Uplifter& cube, const CubeHeader& h, const SpectraTable& t, double& mean, double& share,
            size_t& used) {
  const SpectrumToRgb fit(rgb_space(h.space), illuminant(h.illuminant));
  std::vector<bool> inside(t.names.size());
  used = 0;
  for (size_t c = 0; c < t.names.size(); ++c) {
    GridSpectrum s = t.spectrum(c).on_grid();
    for (double& v : s) v = std::clamp(v, 0.0, 1.0);
    const Vec3 rgb = fit.rgb(s);
    const double e = 1e-9;
    inside[c] = rgb[0] >= -e && rgb[1] >= -e && rgb[2] >= -e && rgb[0] <= 1 + e && rgb[1] <= 1 + e && rgb[2] <= 1 + e;
    used += inside[c];
  }
  const std::vector<RoundTrip> rt = round_trips(cube, h, t, inside, split_illuminant_list("table1"));
  double sum = 0;
  size_t n = 0, ge1 = 0;
  for (const RoundTrip& r : rt) {
    if (!r.seeded) continue;
    sum += r.delta_e;
    ++n;
    ge1 += r.delta_e >= 1.0;
  }
  mean = n ? sum / n : 0;
  share = n ? double(ge1) / n : 0;
}

// Thread CPU time per 4-wavelength lookup, best of 5 passes of 20 rounds.
double ns_per_lookup(const Uplifter& cube, const std::vector<std::array<float, 3>>& f) {
  const float lambda[4] = {412.3f, 529.8f, 647.3f, 764.8f};
  volatile float sink = 0;
  double best = 1e30;
  for (int pass = 0; pass < 5; ++pass) {
    const double t0 = cpu_now();
    for (int rep = 0; rep < 20; ++rep)
      for (const auto& c : f) {
        float out[4];
        cube.reflectance(c.data(), lambda, out);
        sink = sink + out[0];
      }
    best = std::min(best, 1e9 * (cpu_now() - t0) / (20.0 * f.size()));
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> names = {"builtin-sigmoid-srgb", "builtin-moment-srgb"}, spectra;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--spectra") == 0 && i + 1 < argc) {
      spectra.push_back(argv[++i]);
    } else {
      names.push_back(argv[i]);
    }
  }
  std::vector<SpectraTable> tables;
  for (const std::string& s : spectra) tables.push_back(read_spectra_csv(s, SpectrumKind::Reflectance));
  const SpectrumToRgb to_rgb(rgb_space(RgbSpaceId::SRGB), illuminant("D65"));
  const Vec3& white = to_rgb.colorimeter().white();
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> colours(10000);
  for (Vec3& c : colours) c = {u(rng), u(rng), u(rng)};
  std::printf("%-44s %9s %9s %9s %9s", "cube / interpolation", "mean ΔE", "p99 ΔE", "max ΔE", "ns/lookup");
  if (!spectra.empty()) std::printf(" %10s", "ns@CSV1");
  for (const std::string& s : spectra) std::printf("  %-24s", (s.substr(s.find_last_of('/') + 1) + " T1 mean/≥1").c_str());
  std::printf("\n");
  for (const std::string& name : names) {
    std::string bytes;
    if (const auto* b = builtin_cube(name)) bytes.assign(b->data(), b->size());
    else bytes = read_text_file(name, size_t(4) << 30);
    const CubeHeader header = decode_cube(bytes, name).header;
    for (Interpolation mode : {Interpolation::Coefficients, Interpolation::Spectra}) {
      if (header.model == CubeModel::Moment && mode == Interpolation::Coefficients) continue;
      const auto cube = load_uplifter(name, mode);
      std::vector<double> de;
      if (header.space == RgbSpaceId::SRGB) {
        for (const Vec3& c : colours) {
          const GridSpectrum s = uplift_on_grid(*cube, c);
          de.push_back(ciede2000(xyz_to_lab(to_rgb.rgb_to_xyz(c), white), xyz_to_lab(to_rgb.colorimeter().xyz(s), white)));
        }
        std::sort(de.begin(), de.end());
      }
      double mean = 0;
      for (double d : de) mean += d / de.size();
      // Lookup speed: best of 5 passes over the colours, in thread CPU time
      // (steadier than wall time on the shared machine).
      std::vector<std::array<float, 3>> f(colours.size());
      for (size_t i = 0; i < colours.size(); ++i) f[i] = {float(colours[i][0]), float(colours[i][1]), float(colours[i][2])};
      const double best = ns_per_lookup(*cube, f);
      // The "painted with the constraints" case: lookups at the first CSV's
      // RGBs (in this cube's space), jittered by up to 0.002.
      double best_at = 0;
      if (!tables.empty()) {
        const SpectrumToRgb fit(rgb_space(header.space), illuminant(header.illuminant));
        std::vector<std::array<float, 3>> g;
        std::uniform_real_distribution<float> jitter(-0.002f, 0.002f);
        for (size_t k = 0; g.size() < 10000; k = (k + 1) % tables[0].names.size()) {
          GridSpectrum s = tables[0].spectrum(k).on_grid();
          for (double& v : s) v = std::clamp(v, 0.0, 1.0);
          const Vec3 c = fit.rgb(s);
          g.push_back({float(c[0]) + jitter(rng), float(c[1]) + jitter(rng), float(c[2]) + jitter(rng)});
        }
        best_at = ns_per_lookup(*cube, g);
      }
      const std::string label = name.substr(name.find_last_of('/') + 1) +
                                (mode == Interpolation::Coefficients ? " coeff" : " spectral");
      if (de.empty()) std::printf("%-44s %9s %9s %9s %9.1f", label.c_str(), "-", "-", "-", best);
      else std::printf("%-44s %9.4f %9.4f %9.4f %9.1f", label.c_str(), mean, de[de.size() * 99 / 100], de.back(), best);
      if (!tables.empty()) std::printf(" %10.1f", best_at);
      for (const SpectraTable& t : tables) {
        double m = 0, share = 0;
        size_t used = 0;
        table1(*cube, header, t, m, share, used);
        char cell[64];
        std::snprintf(cell, sizeof cell, "%.4f / %.3f%% (%zu)", m, 100 * share, used);
        std::printf("  %-24s", cell);
      }
      std::printf("\n");
      std::fflush(stdout);
    }
  }
  std::printf("\n10,000 uniform random linear sRGB colours, round trip under D65 (sRGB cubes only); ns per lookup "
              "over the same colours (thread CPU time, best of 5); T1: the 24 Table 1 illuminants over every spectrum of the CSV "
              "inside the cube (count in brackets), seeded or not; ns@CSV1: lookups at the first CSV's RGBs, jittered by 0.002.\n");
  return 0;
}
