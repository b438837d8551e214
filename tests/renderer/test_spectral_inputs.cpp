// Issue 34, spectral inputs (docs/spectral-inputs.md): a reflective spectral
// texture renders its measured spectra, a spectral environment map lights
// as the RGB one of the same colour, an emission spectrum on a glTF light
// gives the closed-form irradiance, per bin of the spectral film.
#include <doctest/doctest.h>
#include <stb_image_write.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "renderer/base/wavelength_distribution.h"
#include "renderer/film/image_read.h"
#include "renderer/film/spectral_exr.h"
#include "renderer/integrator/scene_wavelengths.h"
#include "renderer/lights/light_set.h"
#include "renderer/job/render_job.h"
#include "renderer/lights/environment_map.h"
#include "renderer/scene/spectral_inputs.h"
#include "test_support.h"
#include "common/error.h"
#include "uplift/colorimetry.h"
#include "uplift/illuminant.h"
#include "uplift/spectra_csv.h"
#include "uplift/uplifter.h"

using namespace prism;
using namespace prism::render;
namespace fs = std::filesystem;

namespace {

constexpr double kStep = 20;  // spectral film bins of the tests: 390:770:20

// A square of side 2 in y = 0 with TEXCOORD_0 u = (x + 1) / 2, v = (z + 1) / 2,
// seen by an orthographic camera from +y (image right = +x, top = −z), so
// pixel (px, py) of an N×N render looks at uv ((px + ½)/N, (py + ½)/N).
// light_height > 0: a node at (0, light_height, 0) holds KHR_lights_punctual light 0.
// second_light: another node at (0.5, 0.8, 0) holds light 1.
std::string top_view_quad(const std::string& material, const std::string& extra = "", double light_height = 0,
                          bool second_light = false) {
  const std::vector<float> pos = {-1, 0, -1, -1, 0, 1, 1, 0, 1, 1, 0, -1};
  const std::vector<float> nrm = {0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0};
  const std::vector<float> uv = {0, 0, 0, 1, 1, 1, 1, 0};
  const std::vector<uint32_t> idx = {0, 1, 2, 0, 2, 3};
  std::string bin;
  test::append(bin, idx);
  test::append(bin, pos);
  test::append(bin, nrm);
  test::append(bin, uv);
  const bool light = light_height > 0;
  std::string j = std::string(R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":)") +
                  (second_light ? "[0,1,2,3]" : light ? "[0,1,2]" : "[0,1]") + "}],";
  j += R"("nodes":[{"mesh":0},{"camera":0,"translation":[0,5,0],"rotation":[-0.70710678,0,0,0.70710678]})";
  if (light)
    j += R"(,{"extensions":{"KHR_lights_punctual":{"light":0}},"translation":[0,)" + std::to_string(light_height) + ",0]}";
  if (second_light) j += R"(,{"extensions":{"KHR_lights_punctual":{"light":1}},"translation":[0.5,0.8,0]})";
  j += "],";
  j += R"("cameras":[{"type":"orthographic","orthographic":{"xmag":1,"ymag":1,"znear":0.1,"zfar":100}}],)";
  j += R"("meshes":[{"primitives":[{"attributes":{"POSITION":1,"NORMAL":2,"TEXCOORD_0":3},"indices":0,"material":0}]}],)";
  j += "\"materials\":[" + material + "],";
  j += "\"buffers\":[{\"byteLength\":" + std::to_string(bin.size()) + ",\"uri\":\"data:application/octet-stream;base64," +
       test::base64(bin) + "\"}],";
  j += R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":24},{"buffer":0,"byteOffset":24,"byteLength":48},)"
       R"({"buffer":0,"byteOffset":72,"byteLength":48},{"buffer":0,"byteOffset":120,"byteLength":32}],)";
  j += R"("accessors":[{"bufferView":0,"componentType":5125,"count":6,"type":"SCALAR"},)"
       R"({"bufferView":1,"componentType":5126,"count":4,"type":"VEC3","min":[-1,0,-1],"max":[1,0,1]},)"
       R"({"bufferView":2,"componentType":5126,"count":4,"type":"VEC3"},)"
       R"({"bufferView":3,"componentType":5126,"count":4,"type":"VEC2"}])";
  if (!extra.empty()) j += "," + extra;
  return j + "}";
}

// A white Lambertian (KHR_materials_specular 0), double-sided material;
// pbr: more pbrMetallicRoughness members, more: more material members.
std::string lambert(const std::string& pbr, const std::string& more) {
  return R"({"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1],"metallicFactor":0,"roughnessFactor":1)" +
         (pbr.empty() ? "" : "," + pbr) + R"(},"doubleSided":true,"extensions":{"KHR_materials_specular":{"specularFactor":0}})" +
         (more.empty() ? "" : "," + more) + "}";
}

// The ColorChecker (N. Ohta's measurements, uplift/data/reflectances).
SpectraTable colorchecker() {
  return read_spectra_csv(std::string(PRISM_SOURCE_DIR) + "/uplift/data/reflectances/colorchecker_n_ohta.csv",
                          SpectrumKind::Reflectance);
}

// A measured spectrum linear between its samples, its end values held.
double at(const SpectraTable& t, size_t col, double nm) {
  const auto& w = t.wavelengths;
  const auto& v = t.columns[col];
  if (nm <= w.front()) return v.front();
  if (nm >= w.back()) return v.back();
  const size_t i = size_t(std::upper_bound(w.begin(), w.end(), nm) - w.begin());
  const double a = (nm - w[i - 1]) / (w[i] - w[i - 1]);
  return v[i - 1] + a * (v[i] - v[i - 1]);
}

// The estimator's mean and σ for one film bin over n camera samples, when a
// sample's radiance is L(λ) and λ has density p (the furnace test of
// test_spectral_aov.cpp): X = L/(4 p STEP) for the lane in the bin.
struct BinStats {
  double mean = 0, ex2 = 0;
  double sigma(double n) const { return std::sqrt(std::max(0.0, ex2 - mean * mean) / n); }
};
template <class F>
BinStats bin_stats(F L, const WavelengthDistribution& p, double centre) {
  BinStats s;
  const int k = 2000;
  for (int i = 0; i < k; ++i) {
    const double l = centre - kStep / 2 + (i + 0.5) * kStep / k;
    const double v = L(l), pl = p.pdf(float(l));
    s.mean += v / k;
    if (pl > 0) s.ex2 += v * v / pl * (kStep / k) / (4 * kStep * kStep);
  }
  return s;
}

// A 24×24 texture of the 24 patches (6 × 4, 4 × 6 texels each); the patch
// of texel (x, y).
int patch_of(int x, int y) { return (y / 6) * 6 + x / 4; }
bool inner_texel(int x, int y) { return x % 4 >= 1 && x % 4 <= 2 && y % 6 >= 1 && y % 6 <= 4; }

void write_reflective(const std::string& path, int w, int h, const std::vector<double>& nm,
                      const std::vector<float>& values) {
  ExrOutput out;
  out.width = w, out.height = h;
  for (size_t b = 0; b < nm.size(); ++b) out.channels.push_back({reflective_channel_name(nm[b]), values.data() + b, nm.size()});
  out.strings.emplace_back("spectralLayoutVersion", "1.0");
  write_exr_channels(path, out);
}

RenderJob top_view_job(const test::TempDir& dir, const std::string& gltf, const Uplifter& up, int spp) {
  RenderJob job;
  job.scene_path = dir.write("scene.gltf", gltf);
  job.output = (dir.path / "out.exr").string();
  job.settings.width = 24, job.settings.height = 24, job.settings.spp = spp, job.settings.max_depth = 1;
  job.uplifter_override = &up;
  job.illuminant = "E";
  job.spectral = "390:770:20";
  job.png = false;
  return job;
}

}  // namespace

TEST_CASE("spectral inputs: reflective channels T.<nm> parse and spectrum-at's reader reads them") {
  int stokes = 0;
  double nm = 0;
  REQUIRE(parse_spectral_channel("T.550,000000nm", stokes, nm));
  CHECK((stokes == -1 && nm == 550));
  CHECK(reflective_channel_name(382.5) == "T.382,500000nm");
  CHECK(!parse_spectral_channel("T.5x0nm", stokes, nm));
  test::TempDir dir("spectral_inputs_read");
  const std::string path = (dir.path / "t.exr").string();
  write_reflective(path, 2, 1, {400, 700, 550}, {0.1f, 0.7f, 0.5f, 0.2f, 0.8f, 0.6f});
  const SpectralImage im = read_spectral_exr(path);
  CHECK(im.reflective);
  REQUIRE(im.wavelengths == std::vector<double>{400, 550, 700});  // sorted by wavelength
  CHECK(im.pixel(1, 0)[1] == 0.6f);
  SpectralReadOptions o;
  o.kind = SpectralKind::Emissive;
  CHECK_THROWS_WITH_AS(read_spectral_exr(path, o), doctest::Contains("no emissive S0.<wavelength> channels"), Error);
}

// The texture holds the measured spectra at their 5 nm samples; a white
// Lambertian surface under the uniform environment of the equal-energy
// illuminant (radiance E) at depth 1 reflects R(λ)·E exactly, so each bin
// of the film is (1/STEP) ∫_bin R E dλ with only the wavelength sampling's
// noise, whose σ is computed from the distribution the render draws with.
// The same patches as an RGB texture give the uplift of their RGB instead,
// which lies many σ from the measured spectra.
TEST_CASE("spectral inputs: a spectral ColorChecker texture renders the measured spectra per bin") {
  test::TempDir dir("spectral_inputs_cc");
  test::SmoothUplifter up;
  const SpectraTable cc = colorchecker();
  REQUIRE(cc.columns.size() == 24);
  const int T = 24;
  std::vector<float> tex(size_t(T) * T * cc.wavelengths.size());
  for (int y = 0; y < T; ++y)
    for (int x = 0; x < T; ++x)
      for (size_t b = 0; b < cc.wavelengths.size(); ++b)
        tex[(size_t(y) * T + size_t(x)) * cc.wavelengths.size() + b] = float(cc.columns[size_t(patch_of(x, y))][b]);
  write_reflective((dir.path / "cc.exr").string(), T, T, cc.wavelengths, tex);
  const int spp = 1024;
  RenderJob job = top_view_job(dir, top_view_quad(lambert("", R"("extras":{"prism:spectral_texture":"cc.exr"})")), up, spp);
  run_render_job(job);
  const SpectralImage im = read_spectral_exr(job.output);
  REQUIRE(im.wavelengths.size() == 20);
  const EmissionSpectrum E(illuminant("E"));
  const WavelengthDistribution p({&E});
  const size_t nb = im.wavelengths.size();
  // Per patch: the mean of its 8 inner pixels.
  auto patch_mean = [&](const SpectralImage& img, int patch, size_t b) {
    double s = 0;
    int n = 0;
    for (int y = 0; y < T; ++y)
      for (int x = 0; x < T; ++x)
        if (patch_of(x, y) == patch && inner_texel(x, y)) s += img.pixel(x, y)[b], ++n;
    return s / n;
  };
  const double n = 8.0 * spp;
  int far_from_uplift = 0, checked = 0;
  for (int patch = 0; patch < 24; ++patch)
    for (size_t b = 0; b < nb; ++b) {
      const BinStats want = bin_stats([&](double l) { return at(cc, size_t(patch), l) * E.at(float(l)); }, p, im.wavelengths[b]);
      const double got = patch_mean(im, patch, b), sigma = want.sigma(n);
      CHECK_MESSAGE(std::abs(got - want.mean) <= 4 * sigma, "patch ", cc.names[size_t(patch)], " bin ", im.wavelengths[b],
                    " nm: ", got, " vs measured ", want.mean, " (sigma ", sigma, ")");
      ++checked;
    }
  // The same patches as an 8-bit sRGB texture: their linear RGB (the mean
  // reflectance under the test uplifter's three bands) is uplifted.
  std::vector<unsigned char> png_rgb(size_t(T) * T * 3);
  std::vector<std::array<float, 3>> lin(24);
  auto band = [](int c, double l) {
    const double s490 = 1 / (1 + std::exp(-(l - 490) / 20)), s590 = 1 / (1 + std::exp(-(l - 590) / 20));
    return c == 0 ? s590 : c == 1 ? s490 - s590 : 1 - s490;
  };
  for (int patch = 0; patch < 24; ++patch)
    for (int c = 0; c < 3; ++c) {
      double num = 0, den = 0;
      for (int l = 380; l <= 780; ++l) num += band(c, l) * at(cc, size_t(patch), l), den += band(c, l);
      const double v = num / den;
      const double enc = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
      const int code = int(std::lround(std::clamp(enc, 0.0, 1.0) * 255));
      const double e = code / 255.0;
      lin[size_t(patch)][size_t(c)] = float(e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4));
      for (int y = 0; y < T; ++y)
        for (int x = 0; x < T; ++x)
          if (patch_of(x, y) == patch) png_rgb[(size_t(y) * T + size_t(x)) * 3 + size_t(c)] = (unsigned char)code;
    }
  std::string png;
  stbi_write_png_to_func([](void* ctx, void* data, int size) { static_cast<std::string*>(ctx)->append((char*)data, size_t(size)); },
                         &png, T, T, 3, png_rgb.data(), T * 3);
  std::ofstream(dir.path / "cc.png", std::ios::binary) << png;
  RenderJob rgb_job = top_view_job(
      dir,
      top_view_quad(lambert(R"("baseColorTexture":{"index":0})", ""),
                    R"("textures":[{"source":0,"sampler":0}],"samplers":[{"magFilter":9728,"minFilter":9728}],"images":[{"uri":"cc.png"}])"),
      up, spp);
  run_render_job(rgb_job);
  const SpectralImage rgb_im = read_spectral_exr(rgb_job.output);
  for (int patch = 0; patch < 24; ++patch)
    for (size_t b = 0; b < nb; ++b) {
      const float* c = lin[size_t(patch)].data();
      auto uplifted = [&](double l) {
        const float lam[4] = {float(l), float(l), float(l), float(l)};
        float r[4];
        up.reflectance(c, lam, r);
        return double(r[0]) * E.at(float(l));
      };
      const BinStats want = bin_stats(uplifted, p, im.wavelengths[b]);
      const BinStats measured = bin_stats([&](double l) { return at(cc, size_t(patch), l) * E.at(float(l)); }, p, im.wavelengths[b]);
      const double got = patch_mean(rgb_im, patch, b), sigma = want.sigma(n);
      CHECK_MESSAGE(std::abs(got - want.mean) <= 4 * sigma, "RGB patch ", cc.names[size_t(patch)], " bin ",
                    im.wavelengths[b], " nm: ", got, " vs uplift ", want.mean, " (sigma ", sigma, ")");
      far_from_uplift += std::abs(measured.mean - want.mean) > 8 * sigma;
    }
  // The check has the power to tell the two apart: the uplift is more than
  // 8σ from the measured spectrum in a large share of the bins.
  MESSAGE(far_from_uplift, " of ", checked, " bins: uplift more than 8 sigma from the measured spectrum");
  CHECK(far_from_uplift > checked / 3);
  // With a base-colour texture, the spectral texture takes its coordinates:
  // KHR_texture_transform u' = 1 − u mirrors the chart (patch column c shows
  // column 5 − c), and the RGB texture itself is not read.
  RenderJob mirrored = top_view_job(
      dir,
      top_view_quad(lambert(R"("baseColorTexture":{"index":0,"extensions":{"KHR_texture_transform":{"offset":[1,0],"scale":[-1,1]}}})",
                            R"("extras":{"prism:spectral_texture":"cc.exr"})"),
                    R"("extensionsUsed":["KHR_texture_transform"],"textures":[{"source":0,"sampler":0}],)"
                    R"("samplers":[{"magFilter":9728,"minFilter":9728}],"images":[{"uri":"cc.png"}])"),
      up, 256);
  run_render_job(mirrored);
  const SpectralImage mir = read_spectral_exr(mirrored.output);
  for (int patch = 0; patch < 24; ++patch) {
    const int shown = (patch / 6) * 6 + 5 - patch % 6;
    for (size_t b = 0; b < nb; b += 3) {
      const BinStats want = bin_stats([&](double l) { return at(cc, size_t(shown), l) * E.at(float(l)); }, p, im.wavelengths[b]);
      const double got = patch_mean(mir, patch, b), sigma = want.sigma(8.0 * 256);
      CHECK_MESSAGE(std::abs(got - want.mean) <= 4 * sigma, "mirrored patch ", patch, " bin ", im.wavelengths[b], " nm: ", got,
                    " vs measured ", cc.names[size_t(shown)], " ", want.mean, " (sigma ", sigma, ")");
    }
  }
}

// A constant spectrum c over 360–830 nm is what the uniform environment of
// the equal-energy illuminant emits (E(λ) = 1/Σȳ): a white Lambertian
// sphere renders the same XYZ, and its furnace value Y = c Σȳ.
TEST_CASE("spectral inputs: a constant spectral environment map equals the uniform environment (furnace)") {
  test::TempDir dir("spectral_inputs_env");
  test::SmoothUplifter up;
  double ysum = 0;
  for (int i = 0; i < kGridCount; ++i) ysum += cie1931().y[size_t(i)];
  const float c = float(0.8 / ysum);  // Y = 0.8
  ExrOutput env;
  env.width = 16, env.height = 8;
  const std::vector<float> texels(16 * 8 * 2, c);
  for (int b = 0; b < 2; ++b) env.channels.push_back({spectral_channel_name(b ? 830 : 360), texels.data() + b, 2});
  env.strings = {{"spectralLayoutVersion", "1.0"}, {"emissiveUnits", "W.m^-2.sr^-1"}};
  write_exr_channels((dir.path / "env.exr").string(), env);
  auto job_for = [&](bool spectral) {
    RenderJob job;
    job.scene_path = dir.write("furnace.gltf",
                               test::gltf_json(test::uv_sphere(1, 48, 24),
                                               R"({"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1],"metallicFactor":0,"roughnessFactor":1},)"
                                               R"("extensions":{"KHR_materials_specular":{"specularFactor":0}}})"));
    job.output = (dir.path / (spectral ? "spectral.exr" : "uniform.exr")).string();
    job.settings.width = 16, job.settings.height = 16, job.settings.spp = 256, job.settings.max_depth = 4;
    job.uplifter_override = &up;
    job.illuminant = "E";
    job.xyz = true;
    job.png = false;
    if (spectral) job.env_map = (dir.path / "env.exr").string();
    else job.env_strength = 0.8f;
    run_render_job(job);
    return read_linear_image(job.output);
  };
  const auto a = job_for(true), b = job_for(false);
  REQUIRE(a.rgb.size() == b.rgb.size());
  // XYZ of the unit-luminance equal-energy white, × 0.8.
  double xs = 0, zs = 0;
  for (int i = 0; i < kGridCount; ++i) xs += cie1931().x[size_t(i)], zs += cie1931().z[size_t(i)];
  const double want[3] = {0.8 * xs / ysum, 0.8, 0.8 * zs / ysum};
  for (int ch = 0; ch < 3; ++ch) {
    double sa = 0, sb = 0;
    const size_t np = a.rgb.size() / 3;
    for (size_t i = 0; i < np; ++i) sa += a.rgb[i * 3 + size_t(ch)], sb += b.rgb[i * 3 + size_t(ch)];
    sa /= double(np), sb /= double(np);
    MESSAGE("XYZ[", ch, "]: spectral map ", sa, ", uniform ", sb, ", furnace ", want[ch]);
    CHECK(sa == doctest::Approx(want[ch]).epsilon(0.003));
    CHECK(sb == doctest::Approx(want[ch]).epsilon(0.003));
  }
}

// Importance sampling reads each texel's luminance ∫ S ȳ dλ: two halves
// whose spectra have the same sum over bands but put it at 450 nm and at
// 555 nm are drawn in the ratio of ȳ(450) to ȳ(555).
TEST_CASE("spectral inputs: a spectral environment map is sampled by luminance and looked up per wavelength") {
  test::TempDir dir("spectral_inputs_env_pdf");
  ExrOutput env;
  env.width = 8, env.height = 4;
  const std::vector<double> nm = {440, 450, 460, 545, 555, 565};
  std::vector<float> v(8 * 4 * nm.size(), 0.0f);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) v[(size_t(y) * 8 + size_t(x)) * nm.size() + (x < 4 ? 1 : 4)] = 2.0f;
  for (size_t b = 0; b < nm.size(); ++b) env.channels.push_back({spectral_channel_name(nm[b]), v.data() + b, nm.size()});
  env.strings = {{"spectralLayoutVersion", "1.0"}, {"emissiveUnits", "W.m^-2.sr^-1"}};
  const std::string path = (dir.path / "two.exr").string();
  write_exr_channels(path, env);
  const auto map = load_environment_map(path, 1.5f, 0);
  REQUIRE(map->spectral());
  // Texel centres u = 3/16 (left half: 450 nm) and u = 11/16 (555 nm), v = 1/2 - 1/8 (row 1).
  const Vec3f left = map->direction(3.0f / 16, 0.375f), right = map->direction(11.0f / 16, 0.375f);
  // Triangle-filtered luminance of a 10 nm-wide hat at 450 / 555 on the 1 nm grid.
  auto hat = [&](double c) {
    double s = 0;
    for (int g = 0; g < kGridCount; ++g) s += std::max(0.0, 1 - std::abs(grid_lambda(g) - c) / 10) * cie1931().y[size_t(g)];
    return s;
  };
  CHECK(map->pdf(right) / map->pdf(left) == doctest::Approx(hat(555) / hat(450)).epsilon(0.02));
  Wavelengths wl;
  const float lam[4] = {450, 455, 555, 600};
  for (int j = 0; j < 4; ++j) wl.lambda[j] = lam[j], wl.pdf[j] = 1;
  const Spectral l = map->spectral_radiance(left, wl), r = map->spectral_radiance(right, wl);
  CHECK(l[0] == doctest::Approx(3.0));  // 2 × strength 1.5 at the band
  CHECK(l[1] == doctest::Approx(1.5));  // halfway to the next band
  CHECK(l[2] == doctest::Approx(0.0));
  CHECK(r[2] == doctest::Approx(3.0));
  CHECK(r[3] == doctest::Approx(0.0));  // outside the bands: zero
}

// A point light of I cd with its own SPD S above a white Lambertian square:
// the radiance at distance d and incidence θ is (1/π) I Ŝ(λ) cos θ / d²,
// Ŝ = S / Σ S ȳ (unit luminance, the illuminant's normalisation). Each
// bin of the film against that closed form, σ from the wavelength
// distribution the render draws with (the light's own spectrum).
namespace {
void closed_form_lights(bool with_fill) {
  test::TempDir dir(with_fill ? "spectral_inputs_two_lights" : "spectral_inputs_light");
  test::SmoothUplifter up;
  // A lamp spectrum with a step at 550 nm (a red-heavy key light).
  std::ostringstream csv;
  csv << "wavelength_nm,lamp\n";
  auto S = [](double l) { return l < 540 ? 1.0 : l > 560 ? 4.0 : 1.0 + 3.0 * (l - 540) / 20; };
  for (int l = 360; l <= 830; l += 10) csv << l << "," << S(l) << "\n";
  dir.write("lamp.csv", csv.str());
  const double I = 3, h = 0.5;
  const std::string lights =
      R"("extensionsUsed":["KHR_lights_punctual"],"extensions":{"KHR_lights_punctual":{"lights":[)"
      R"({"type":"point","color":[1,1,1],"intensity":3,"extras":{"prism:emission_spectrum":"lamp.csv"}})" +
      std::string(with_fill ? R"(,{"type":"point","color":[1,1,1],"intensity":2})" : "") + "]}}";
  // The fill (light 1) has no spectrum: the illuminant's (E, flat).
  const double I_fill = 2, fx = 0.5, fy = 0.8;
  const std::string gltf = top_view_quad(lambert("", ""), lights, h, with_fill);
  const int spp = 512;
  RenderJob job = top_view_job(dir, gltf, up, spp);
  run_render_job(job);
  const SpectralImage im = read_spectral_exr(job.output);
  double norm = 0;
  for (int g = 0; g < kGridCount; ++g) norm += S(grid_lambda(g)) * cie1931().y[size_t(g)];
  const EmissionSpectrum lamp(illuminant((dir.path / "lamp.csv").string()));
  const EmissionSpectrum E(illuminant("E"));
  const WavelengthDistribution p = with_fill ? WavelengthDistribution({&E, &lamp}, WavelengthDistribution::kVisualShare, true)
                                             : WavelengthDistribution({&lamp}, WavelengthDistribution::kVisualShare, true);
  const int N = 24;
  for (size_t b = 0; b < im.wavelengths.size(); ++b) {
    double got = 0, want = 0, var = 0;
    for (int py = 0; py < N; ++py)
      for (int px = 0; px < N; ++px) {
        const double x = -1 + 2 * (px + 0.5) / N, z = -1 + 2 * (py + 0.5) / N;
        const double d2 = x * x + z * z + h * h, geo = I * h / (M_PI * d2 * std::sqrt(d2));
        const double f2 = (x - fx) * (x - fx) + z * z + fy * fy, fill = with_fill ? I_fill * fy / (M_PI * f2 * std::sqrt(f2)) : 0;
        const BinStats s = bin_stats([&](double l) { return geo * S(l) / norm + fill * E.at(float(l)); }, p, im.wavelengths[b]);
        got += im.pixel(px, py)[b], want += s.mean, var += s.sigma(spp) * s.sigma(spp);
      }
    const double sigma = std::sqrt(var);
    MESSAGE("bin ", im.wavelengths[b], " nm: ", got / want - 1, " rel. error, sigma ", sigma / want);
    // The closed form at pixel centres stands for the pixel's mean: the
    // curvature of cos θ / d² over a pixel adds well under 0.5%.
    CHECK_MESSAGE(std::abs(got - want) <= 4 * sigma + 0.005 * want, "bin ", im.wavelengths[b], " nm: ", got, " vs ", want,
                  " (sigma ", sigma, ")");
  }
}
}  // namespace

TEST_CASE("spectral inputs: an emission spectrum on a glTF light gives the closed-form radiance per bin") {
  closed_form_lights(false);
}

// A key with its own SPD and a fill with the illuminant's light one scene:
// the film is the sum of the two closed forms, each under its own spectrum.
TEST_CASE("spectral inputs: a lamp with its own SPD and one with the illuminant's add per bin") {
  closed_form_lights(true);
}

// An unlit white square (KHR_materials_unlit) with its own SPD, seen
// from above: its radiance is the uplifted white (exactly 1 for the test
// uplifter) times Ŝ(λ), per bin, instead of the illuminant's.
TEST_CASE("spectral inputs: an unlit material with an emission spectrum emits it per bin") {
  test::TempDir dir("spectral_inputs_unlit");
  test::SmoothUplifter up;
  auto S = [](double l) { return l < 540 ? 1.0 : l > 560 ? 4.0 : 1.0 + 3.0 * (l - 540) / 20; };
  std::ostringstream csv;
  csv << "wavelength_nm,screen\n";
  for (int l = 360; l <= 830; l += 10) csv << l << "," << S(l) << "\n";
  dir.write("screen.csv", csv.str());
  const std::string unlit = R"({"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1]},"doubleSided":true,)"
                            R"("extensions":{"KHR_materials_unlit":{}},"extras":{"prism:emission_spectrum":"screen.csv"}})";
  const std::string gltf = top_view_quad(unlit, R"("extensionsUsed":["KHR_materials_unlit"])");
  const int spp = 64;
  RenderJob job = top_view_job(dir, gltf, up, spp);
  run_render_job(job);
  const SpectralImage im = read_spectral_exr(job.output);
  double norm = 0;
  for (int g = 0; g < kGridCount; ++g) norm += S(grid_lambda(g)) * cie1931().y[size_t(g)];
  const EmissionSpectrum screen(illuminant((dir.path / "screen.csv").string()));
  const WavelengthDistribution p({&screen}, WavelengthDistribution::kVisualShare, true);
  const int N = 24;
  for (size_t b = 0; b < im.wavelengths.size(); ++b) {
    const BinStats s = bin_stats([&](double l) { return S(l) / norm; }, p, im.wavelengths[b]);
    double got = 0;
    for (int py = 0; py < N; ++py)
      for (int px = 0; px < N; ++px) got += im.pixel(px, py)[b] / (N * N);
    const double sigma = s.sigma(spp) / N;
    CHECK_MESSAGE(std::abs(got - s.mean) <= 4 * sigma + 0.002 * s.mean, "bin ", im.wavelengths[b], " nm: ", got, " vs ",
                  s.mean, " (sigma ", sigma, ")");
  }
}

TEST_CASE("spectral inputs: bad files give one line naming the file") {
  test::TempDir dir("spectral_inputs_bad");
  std::vector<std::string> warnings;
  const std::string neg = (dir.path / "neg.exr").string();
  write_reflective(neg, 1, 1, {400, 500}, {0.5f, -0.2f});
  CHECK_THROWS_WITH_AS(load_spectral_texture(neg, warnings), doctest::Contains("neg.exr: not a spectral OpenEXR"), Error);
  CHECK_THROWS_WITH_AS(load_spectral_texture(neg, warnings), doctest::Contains("is negative"), Error);
  CHECK_THROWS_WITH_AS(load_spectral_texture((dir.path / "none.exr").string(), warnings), doctest::Contains("none.exr: no such file"), Error);
  dir.write("uv.csv", "wavelength_nm,uv\n300,1\n350,1\n359,1\n");
  CHECK_THROWS_AS(load_emission_spectrum((dir.path / "uv.csv").string()), Error);
  dir.write("down.csv", "wavelength_nm,lamp\n400,1\n390,1\n");
  CHECK_THROWS_WITH_AS(load_emission_spectrum((dir.path / "down.csv").string()), doctest::Contains("down.csv"), Error);
}

// Wavelength sampling follows the spectra that light the image: a lamp with
// its own SPD replaces the illuminant's share; a second lamp without one
// brings the illuminant back; a lamp that is hidden contributes nothing.
TEST_CASE("spectral inputs: the wavelength distribution mixes the emitters' own spectra") {
  test::TempDir dir("spectral_inputs_wl");
  dir.write("lamp.csv", "wavelength_nm,lamp\n360,0\n600,0\n610,1\n830,1\n");
  Scene scene;
  auto inputs = std::make_shared<SpectralInputs>();
  inputs->spectra.push_back(load_emission_spectrum((dir.path / "lamp.csv").string()));
  scene.spectral = inputs;
  PunctualLight key;
  key.emission_spectrum = 0;
  scene.lights.push_back(key);
  test::SmoothUplifter up;
  const EmissionSpectrum d65(illuminant("D65"));
  SpectralContext ctx;
  ctx.uplifter = &up, ctx.emission = &d65;
  {
    const LightSet lights(scene, ctx, false, 0);
    const auto s = scene_emission_spectra(scene, {&d65}, &lights);
    REQUIRE(s.size() == 1);
    CHECK(s[0] == &inputs->spectra[0]);
    // The lamp emits above 600 nm only: all but the visual floor draws there.
    const WavelengthDistribution p = scene_wavelengths(scene, {&d65}, &lights);
    double below = 0;
    for (float l = 360.5f; l < 600; l += 1) below += p.pdf(l);
    CHECK(below < 0.1);
    CHECK(below > 0.02);
  }
  PunctualLight fill;
  scene.lights.push_back(fill);
  {
    const LightSet lights(scene, ctx, false, 0);
    const auto s = scene_emission_spectra(scene, {&d65}, &lights);
    REQUIRE(s.size() == 2);
    CHECK(s[0] == &d65);
    CHECK(s[1] == &inputs->spectra[0]);
  }
  scene.lights[0].visible = false;
  {
    const LightSet lights(scene, ctx, false, 0);
    CHECK(scene_emission_spectra(scene, {&d65}, &lights) == std::vector<const EmissionSpectrum*>{&d65});
  }
  // A compare pass of several illuminants keeps the fixed distribution.
  const EmissionSpectrum a(illuminant("A"));
  CHECK(scene_emission_spectra(scene, {&d65, &a}, nullptr).size() == 2);
}
