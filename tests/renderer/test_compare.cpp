// Comparison renders (issue 7): channels of one multi-render, measured
// materials, and the ColorChecker booth check of the moment cube against
// measured ground truth.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "renderer/scene/measured_materials.h"
#include "renderer/job/compare_job.h"
#include "uplift/colorimetry.h"
#include "common/error.h"

using namespace prism;
using namespace prism::render;

namespace {

const std::string kBooth = std::string(PRISM_SOURCE_DIR) + "/scenes/colorchecker-booth/";

CompareJob booth_job(const std::string& scene, std::vector<ChannelSpec> channels, int spp) {
  CompareJob job;
  job.base.scene_path = kBooth + scene;
  job.base.settings.width = 150;
  job.base.settings.height = 100;
  job.base.settings.spp = spp;
  job.base.settings.max_depth = 3;
  job.channels = std::move(channels);
  job.illuminants = {"FL11"};
  return job;
}

// Pixel of a patch centre: the booth camera (make_comparison_scenes.py) is
// a pinhole at (0, 0.62, 1.35) looking at (0, 0.52, -1), yfov 0.62.
std::pair<int, int> patch_pixel(int i, int w, int h) {
  const int r = i / 6, c = i % 6;
  const double cw = 0.9, ch = 0.6, pw = cw / 6, ph = ch / 4;
  const double p[3] = {-cw / 2 + (c + 0.5) * pw, 0.25 + (3 - r + 0.5) * ph, -1.0 + 0.007};
  const double eye[3] = {0, 0.62, 1.35}, at[3] = {0, 0.52, -1.0};
  double f[3] = {at[0] - eye[0], at[1] - eye[1], at[2] - eye[2]};
  const double fl = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  for (double& v : f) v /= fl;
  // right = f x up, up' = right x f
  double rt[3] = {-f[2], 0, f[0]};
  const double rl = std::sqrt(rt[0] * rt[0] + rt[2] * rt[2]);
  rt[0] /= rl, rt[2] /= rl;
  const double up[3] = {rt[1] * f[2] - rt[2] * f[1], rt[2] * f[0] - rt[0] * f[2], rt[0] * f[1] - rt[1] * f[0]};
  const double d[3] = {p[0] - eye[0], p[1] - eye[1], p[2] - eye[2]};
  const double z = d[0] * f[0] + d[1] * f[1] + d[2] * f[2];
  const double x = (d[0] * rt[0] + d[1] * rt[1] + d[2] * rt[2]) / z;
  const double y = (d[0] * up[0] + d[1] * up[1] + d[2] * up[2]) / z;
  const double t = std::tan(0.62 / 2), aspect = double(w) / h;
  return {int((x / (t * aspect) * 0.5 + 0.5) * w), int((0.5 - y / t * 0.5) * h)};
}

Vec3 window_mean(const Film& f, int px, int py) {
  Vec3 m{0, 0, 0};
  int n = 0;
  for (int y = py - 2; y <= py + 2; ++y)
    for (int x = px - 2; x <= px + 2; ++x) {
      const float* v = f.pixel(x, y);
      for (int k = 0; k < 3; ++k) m[k] += v[k];
      ++n;
    }
  for (double& v : m) v /= n;
  return m;
}

}  // namespace

TEST_CASE("two channels with the same uplifter give bitwise-identical images") {
  const CompareResult r = run_compare_job(booth_job("texture.gltf", {{"a", "builtin-sigmoid-srgb", false},
                                                                          {"b", "builtin-sigmoid-srgb", false}}, 2));
  REQUIRE(r.films.size() == 2);
  CHECK(r.films[0].xyz == r.films[1].xyz);
}

// Each channel of a pass weights the shared paths by its own cube: three
// different cubes in one pass, each channel's films must be those of a pass
// with that channel alone (same seed: the same paths and random numbers,
// since no sampling decision reads a channel's reflectances), under two
// illuminants. Two cubes wired to each other's channel, or a film written to
// the wrong slot, give another channel's image.
TEST_CASE("channels of different cubes: each channel's films equal its own single-channel pass") {
  const std::vector<ChannelSpec> chans = {{"moment", "builtin-moment-srgb", false},
                                          {"sigmoid", "builtin-sigmoid-srgb", false},
                                          {"coarse", std::string(PRISM_SOURCE_DIR) + "/tests/cli/hostile/cube/good_sigmoid_srgb.cube", false}};
  auto job = [&](std::vector<ChannelSpec> c) {
    CompareJob j = booth_job("texture.gltf", std::move(c), 4);
    j.base.settings.width = 60, j.base.settings.height = 40;
    j.illuminants = {"D65", "FL11"};
    return j;
  };
  const CompareResult all = run_compare_job(job(chans));
  REQUIRE(all.films.size() == 6);
  for (size_t c = 0; c < chans.size(); ++c) {
    const CompareResult one = run_compare_job(job({chans[c]}));
    REQUIRE(one.films.size() == 2);
    for (size_t i = 0; i < 2; ++i) {
      const std::vector<float>& a = all.films[c * 2 + i].xyz;
      const std::vector<float>& b = one.films[i].xyz;
      double worst = 0;
      for (size_t k = 0; k < a.size(); ++k) worst = std::max(worst, double(std::abs(a[k] - b[k])) / std::max(1e-6, double(std::abs(b[k]))));
      MESSAGE(chans[c].name, " illuminant ", i, ": worst relative difference ", worst);
      CHECK_MESSAGE(a == b, "channel ", chans[c].name, ", illuminant ", i);
    }
  }
  // The three cubes do give different images (else the check above could
  // not tell them apart).
  for (size_t c = 0; c < 3; ++c)
    for (size_t d = c + 1; d < 3; ++d) {
      double diff = 0, sum = 0;
      const std::vector<float>& a = all.films[c * 2 + 1].xyz;
      const std::vector<float>& b = all.films[d * 2 + 1].xyz;
      for (size_t k = 0; k < a.size(); ++k) diff += std::abs(double(a[k]) - double(b[k])), sum += std::abs(double(b[k]));
      MESSAGE("channels ", c, " and ", d, " under FL11: mean |difference| ", diff / sum, " of the mean");
      CHECK(diff > 0.002 * sum);  // 0.38-0.59% measured
    }
}

TEST_CASE("measured-spectrum materials: read from extras, refused outside the folder") {
  const MeasuredMaterials m = load_measured_materials(kBooth + "materials.gltf", false);
  CHECK(m.spectra.size() == 26);  // 24 patches + booth wall + chart surround
  CHECK(load_measured_materials(kBooth + "texture.gltf", false).spectra.size() == 2);
  const std::string dir = "/tmp/prism_measured_test";
  std::filesystem::create_directories(dir + "/scene");
  std::ofstream(dir + "/outside.csv") << "wavelength_nm,x\n400,0.5\n700,0.5\n";
  std::ofstream(dir + "/scene/s.gltf")
      << R"({"asset":{"version":"2.0"},"materials":[{"extras":{"prism:reflectance":{"csv":"../outside.csv","column":"x"}}}]})";
  CHECK_THROWS_WITH_AS(load_measured_materials(dir + "/scene/s.gltf", false), doctest::Contains("outside the scene's folder"),
                       Error);
  CHECK(load_measured_materials(dir + "/scene/s.gltf", true).spectra.size() == 1);
  std::ofstream(dir + "/scene/s.gltf")
      << R"({"asset":{"version":"2.0"},"materials":[{"extras":{"prism:reflectance":{"csv":"../outside.csv","column":"y"}}}]})";
  CHECK_THROWS_WITH_AS(load_measured_materials(dir + "/scene/s.gltf", true), doctest::Contains("no column named 'y'"), Error);
}

TEST_CASE("ColorChecker booth under FL11: moment texture matches measured truth, sigmoid does not") {
  const CompareResult truth = run_compare_job(booth_job("materials.gltf", {{"truth", "builtin-moment-srgb", true}}, 32));
  const CompareResult up = run_compare_job(
      booth_job("texture.gltf", {{"moment", "builtin-moment-srgb", false}, {"sigmoid", "builtin-sigmoid-srgb", false}}, 32));
  const Vec3 white = truth.illuminant_white[0];
  int moment_ok = 0, sigmoid_bad = 0, chromatic = 0;
  double worst_moment = 0;
  for (int i = 0; i < 24; ++i) {
    if (i == 17) continue;  // cyan lies outside sRGB: its texture is clipped
    const auto [px, py] = patch_pixel(i, 150, 100);
    const Vec3 t = window_mean(truth.films[0], px, py);
    const double dm = ciede2000(xyz_to_lab(t, white), xyz_to_lab(window_mean(up.films[0], px, py), white));
    const double ds = ciede2000(xyz_to_lab(t, white), xyz_to_lab(window_mean(up.films[1], px, py), white));
    worst_moment = std::max(worst_moment, dm);
    moment_ok += dm <= 1.0;
    if (i < 18) {
      ++chromatic;
      sigmoid_bad += ds > 1.0;
    }
  }
  MESSAGE("moment within 1.0: " << moment_ok << "/23 (worst " << worst_moment << "); sigmoid above 1.0 on "
                                << sigmoid_bad << "/" << chromatic << " chromatic patches");
  CHECK(moment_ok == 23);
  CHECK(sigmoid_bad * 2 >= chromatic);
}

TEST_CASE("a channel of a multi-channel pass agrees with its single-channel render within noise") {
  // Different sampling (proxy vs the channel's own BSDF), so the images
  // differ by noise only: a z-test on the mean difference of Y, with the
  // standard error from the per-pixel differences. Powered to see a 2%
  // radiance bias: 4 standard errors are under 1% of the mean Y (checked),
  // and the single-channel image × 1.02 and × 0.98 must fail the same test.
  // D65 at 16 spp: under FL11 (its mercury lines) the standard error at 8 spp
  // was 1.2% of Y, at D65 and 32 spp 0.09%.
  CompareJob job =
      booth_job("texture.gltf", {{"moment", "builtin-moment-srgb", false}, {"sigmoid", "builtin-sigmoid-srgb", false}}, 16);
  job.illuminants = {"D65"};
  const CompareResult multi = run_compare_job(job);
  RenderJob single = booth_job("texture.gltf", {}, 16).base;
  single.illuminant = "D65";
  single.output.clear();
  single.uplift = "moment";
  single.settings.seed = 12345;  // independent noise
  const RenderOutcome one = run_render_job(single);
  const Film& a = multi.films[0];
  const Film& b = one.film;
  REQUIRE(a.xyz.size() == b.xyz.size());
  const size_t n = a.xyz.size() / 3;
  struct Z {
    double mean_y, diff, se;
  };
  auto z_test = [&](double scale_b) {
    double sum = 0, sum2 = 0, y = 0;
    for (size_t i = 0; i < n; ++i) {
      const double d = double(a.xyz[3 * i + 1]) - scale_b * double(b.xyz[3 * i + 1]);
      sum += d, sum2 += d * d, y += double(a.xyz[3 * i + 1]);
    }
    const double mean = sum / double(n);
    return Z{y / double(n), mean, std::sqrt((sum2 / double(n) - mean * mean) / double(n))};
  };
  const Z z = z_test(1.0);
  MESSAGE("mean Y " << z.mean_y << ", mean Y difference " << z.diff << ", standard error " << z.se << " ("
                    << 100 * z.se / z.mean_y << "% of Y)");
  CHECK(std::abs(z.diff) < 4 * z.se);
  CHECK(4 * z.se < 0.01 * z.mean_y);
  for (const double bias : {1.02, 0.98}) {
    const Z zb = z_test(bias);
    INFO("single-channel image x " << bias << ": difference " << zb.diff << ", " << std::abs(zb.diff) / zb.se << " se");
    CHECK(std::abs(zb.diff) >= 4 * zb.se);
  }
}

TEST_CASE("correlated channels: moment-minus-truth noise is far below that of independent renders") {
  // Std of the Y difference over a flat patch (neutral 5, patch 21), same
  // seed (the compare set-up) against different seeds.
  auto run = [&](const std::string& scene, ChannelSpec ch, uint64_t seed) {
    CompareJob j = booth_job(scene, {ch}, 8);
    j.base.settings.seed = seed;
    return run_compare_job(j).films[0];
  };
  const Film truth = run("materials.gltf", {"truth", "builtin-moment-srgb", true}, 1);
  const Film same = run("texture.gltf", {"moment", "builtin-moment-srgb", false}, 1);
  const Film other = run("texture.gltf", {"moment", "builtin-moment-srgb", false}, 2);
  const std::pair<int, int> patch = patch_pixel(21, 150, 100);
  const int px = patch.first, py = patch.second;
  auto diff_std = [&](const Film& a) {
    double s = 0, s2 = 0;
    int n = 0;
    for (int y = py - 3; y <= py + 3; ++y)
      for (int x = px - 3; x <= px + 3; ++x) {
        const double d = double(a.pixel(x, y)[1]) - double(truth.pixel(x, y)[1]);
        s += d, s2 += d * d, ++n;
      }
    return std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
  };
  const double correlated = diff_std(same), independent = diff_std(other);
  MESSAGE("std of Y(moment) - Y(truth) over a flat patch: same seed " << correlated << ", independent "
                                                                       << independent << " (ratio "
                                                                       << independent / correlated << ")");
  CHECK(independent >= 4 * correlated);
}

// compare --integrator bdpt (bdpt_lanes.h): every lane (channel ×
// illuminant) on one set of camera and light subpaths. Without Russian
// roulette (max depth 3: no subpath reaches its 4th scattering) a lane's
// values depend on its own channel and illuminant only, so each channel's
// films equal its own single-channel pass bit for bit, and listing the
// illuminants the other way round swaps the films bit for bit. A lane
// reading another channel's reflectances or another illuminant's SPD on
// either subpath, or splatting into another lane's film, fails it.
TEST_CASE("bdpt: compare's channels and illuminants each equal their own pass, bit for bit") {
  const std::vector<ChannelSpec> chans = {{"moment", "builtin-moment-srgb", false},
                                          {"sigmoid", "builtin-sigmoid-srgb", false}};
  auto job = [&](std::vector<ChannelSpec> c, std::vector<std::string> ils, int threads = 0) {
    CompareJob j = booth_job("texture.gltf", std::move(c), 4);
    j.base.settings.width = 48, j.base.settings.height = 32;
    j.base.settings.threads = threads;
    j.base.integrator = "bdpt";
    j.illuminants = std::move(ils);
    return j;
  };
  const CompareResult all = run_compare_job(job(chans, {"D65", "FL11"}));
  REQUIRE(all.films.size() == 4);
  for (size_t c = 0; c < chans.size(); ++c) {
    const CompareResult one = run_compare_job(job({chans[c]}, {"D65", "FL11"}));
    REQUIRE(one.films.size() == 2);
    for (size_t i = 0; i < 2; ++i) CHECK_MESSAGE(all.films[c * 2 + i].xyz == one.films[i].xyz, chans[c].name, " ", i);
  }
  const CompareResult swapped = run_compare_job(job(chans, {"FL11", "D65"}, 1));
  for (size_t c = 0; c < chans.size(); ++c)
    for (size_t i = 0; i < 2; ++i)
      CHECK_MESSAGE(all.films[c * 2 + i].xyz == swapped.films[c * 2 + 1 - i].xyz, chans[c].name, " ", i);
  // 1 and 2 threads (the swapped pass ran on 1): the same integers.
  const CompareResult two = run_compare_job(job(chans, {"FL11", "D65"}, 2));
  for (size_t f = 0; f < 4; ++f) CHECK(two.films[f].xyz == swapped.films[f].xyz);
  // The lanes do differ (else the checks above could not tell them apart).
  auto differ = [](const Film& a, const Film& b) {
    double diff = 0, sum = 0;
    for (size_t k = 0; k < a.xyz.size(); ++k) diff += std::abs(double(a.xyz[k]) - b.xyz[k]), sum += std::abs(double(b.xyz[k]));
    return diff / sum;
  };
  MESSAGE("moment vs sigmoid under FL11: ", differ(all.films[1], all.films[3]), "; D65 vs FL11: ",
          differ(all.films[0], all.films[1]));
  CHECK(differ(all.films[1], all.films[3]) > 0.002);
  CHECK(differ(all.films[0], all.films[1]) > 0.01);
}

// With roulette (max depth 8) the lanes share its decisions through the
// largest throughput; two channels of one cube still give the
// single-channel pass's image bit for bit.
TEST_CASE("bdpt: compare with a channel listed twice gives its single-channel image bit for bit") {
  auto job = [&](std::vector<ChannelSpec> c) {
    CompareJob j = booth_job("texture.gltf", std::move(c), 4);
    j.base.settings.width = 48, j.base.settings.height = 32;
    j.base.settings.max_depth = 8;
    j.base.integrator = "bdpt";
    return j;
  };
  const CompareResult twice = run_compare_job(job({{"a", "builtin-sigmoid-srgb", false}, {"b", "builtin-sigmoid-srgb", false}}));
  const CompareResult one = run_compare_job(job({{"a", "builtin-sigmoid-srgb", false}}));
  REQUIRE(twice.films.size() == 2);
  CHECK(twice.films[0].xyz == one.films[0].xyz);
  CHECK(twice.films[1].xyz == one.films[0].xyz);
}
