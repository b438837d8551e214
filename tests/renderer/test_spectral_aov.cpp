// Issue 17: the spectral film and its OpenEXR layout, and the AOV layers.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

#include "renderer/film/image_io.h"
#include "renderer/film/image_read.h"
#include "renderer/job/compare_job.h"
#include "renderer/job/render_job.h"
#include "renderer/film/spectral_exr.h"
#include "renderer/base/wavelength_distribution.h"
#include "test_support.h"
#include "uplift/colorimetry.h"
#include "common/error.h"
#include "uplift/illuminant.h"
#include "uplift/rgb_space.h"
#include "uplift/uplifter.h"

using namespace prism;
using namespace prism::render;
namespace fs = std::filesystem;

namespace {

const std::string kWhiteLambert =
    R"({"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1],"metallicFactor":0,"roughnessFactor":1},)"
    R"("extensions":{"KHR_materials_specular":{"specularFactor":0}}})";
const std::string kOrange =
    R"({"pbrMetallicRoughness":{"baseColorFactor":[0.8,0.35,0.1,1],"metallicFactor":0,"roughnessFactor":0.6}})";

// (1/width) ∫_bin E(λ) dλ of the unit-luminance illuminant, by 0.01 nm steps.
double bin_mean(const EmissionSpectrum& e, double lo, double hi) {
  double s = 0;
  const int n = int(std::lround((hi - lo) / 0.01));
  for (int i = 0; i < n; ++i) s += e.at(float(lo + (i + 0.5) * 0.01));
  return s / n;
}

RenderJob furnace_job(const test::TempDir& dir, const std::string& material, const test::SmoothUplifter& up) {
  RenderJob job;
  job.scene_path = dir.write("furnace.gltf", test::gltf_json(test::uv_sphere(1, 64, 32), material));
  job.output = (dir.path / "out.exr").string();
  job.settings.width = 32, job.settings.height = 32, job.settings.spp = 16, job.settings.max_depth = 5;
  job.uplifter_override = &up;
  job.png = false;
  return job;
}

}  // namespace

TEST_CASE("spectral film: bins, channel names and parsing follow the layout") {
  const SpectralBins b = SpectralBins::parse("380:780:5");
  CHECK(b.count == 81);
  CHECK(b.centre(80) == 780);
  CHECK(SpectralFilm::bytes_for(1920, 1080, b.count) == size_t(1920) * 1080 * 81 * 4);  // 641 MiB
  CHECK_THROWS_AS(SpectralBins::parse("380:780"), Error);
  CHECK_THROWS_AS(SpectralBins::parse("380:781:5"), Error);  // not a whole number of steps
  CHECK_THROWS_AS(SpectralBins::parse("300:780:5"), Error);  // outside 360-830
  CHECK_THROWS_AS(SpectralBins::parse("400:700:-5"), Error);
  CHECK(spectral_channel_name(550) == "S0.550,000000nm");
  CHECK(spectral_channel_name(382.5) == "S0.382,500000nm");
  int stokes = -1;
  double nm = 0;
  REQUIRE(parse_spectral_channel("S0.550,000000nm", stokes, nm));
  CHECK((stokes == 0 && nm == 550));
  REQUIRE(parse_spectral_channel("S0.0,00000055m", stokes, nm));
  CHECK(nm == doctest::Approx(550));
  REQUIRE(parse_spectral_channel("S1.5,5e2nm", stokes, nm));
  CHECK((stokes == 1 && nm == doctest::Approx(550)));
  CHECK(!parse_spectral_channel("S0.550.5nm", stokes, nm));
  CHECK(!parse_spectral_channel("R", stokes, nm));
  CHECK(!parse_spectral_channel("S0.550", stokes, nm));
}

// The white furnace returns the illuminant E(λ) on every path, so a bin's
// noise is the wavelength sampling's alone, and it has a closed form from the
// distribution the renderer draws with (p = WavelengthDistribution({E})): a
// camera sample adds X = E(λ)/(4 p(λ) STEP) for the one lane that falls in
// the bin (the 4 lanes are a quarter of the CDF apart and no bin holds a
// quarter of the probability, so at most one does), hence
//   E[X] = (1/STEP) ∫_bin E dλ,  E[X²] = (1/(4 STEP²)) ∫_bin E²/p dλ,
// and the image mean over N camera samples has σ² = (E[X²] − E[X]²) / N.
// That σ, not the image's own scatter, sets the window, so a change that adds
// noise cannot widen it; the image's scatter is checked against it too.
TEST_CASE("white furnace: each bin of the spectral EXR is the illuminant's unit-luminance SPD over the bin") {
  test::TempDir dir("spectral_furnace");
  test::SmoothUplifter up;
  RenderJob job = furnace_job(dir, kWhiteLambert, up);
  job.illuminant = "FL11";  // narrow lines: a bin shifted by one would miss them
  job.spectral = "380:780:10";
  job.settings.width = 16, job.settings.height = 16, job.settings.spp = 16384;  // 4.2M camera samples
  const RenderOutcome out = run_render_job(job);
  CHECK(out.summary.find("spectral film 41 bins 380-780 nm") != std::string::npos);
  const SpectralImage im = read_spectral_exr(job.output);
  REQUIRE(im.wavelengths.size() == 41);
  for (size_t i = 0; i < 41; ++i) CHECK(im.wavelengths[i] == 380.0 + 10.0 * double(i));  // S0.380,000000nm ...
  CHECK(im.version == "1.0");
  CHECK(im.units == "W.m^-2.sr^-1");
  // Written then read: the same floats.
  REQUIRE(im.values.size() == out.spectral.data().size());
  CHECK(std::equal(im.values.begin(), im.values.end(), out.spectral.data().begin()));
  const EmissionSpectrum e(illuminant("FL11"));
  const WavelengthDistribution dist({&e});
  const size_t np = size_t(im.width) * size_t(im.height), nb = im.wavelengths.size();
  const double n = double(np) * double(job.settings.spp);
  int powered = 0;
  double powered_light = 0, light = 0;
  for (size_t b = 0; b < nb; ++b) {
    double sum = 0, sq = 0;
    for (size_t p = 0; p < np; ++p) {
      const double v = im.values[p * nb + b];
      sum += v, sq += v * v;
    }
    const double mean = sum / double(np), se = std::sqrt(std::max(0.0, sq / double(np) - mean * mean) / double(np));
    // E[X] and E[X²] above by 0.01 nm steps over the bin.
    double ex2 = 0;
    for (int i = 0; i < 1000; ++i) {
      const float l = float(im.wavelengths[b] - 5 + (i + 0.5) * 0.01);
      const double el = e.at(l), pl = dist.pdf(l);
      if (pl > 0) ex2 += el * el / pl * 0.01 / (4 * 10.0 * 10.0);
    }
    const double want = bin_mean(e, im.wavelengths[b] - 5, im.wavelengths[b] + 5);
    const double sigma = std::sqrt(std::max(0.0, ex2 - want * want) / n);
    // 4σ per bin (41 bins: a 0.26% false-alarm rate for the family; the seed
    // is fixed, so the verdict is too). A bias B fails with ≥ 95% odds
    // where B > (4 + 1.645)σ; that is "powered for 2%".
    const bool p2 = (4 + 1.645) * sigma <= 0.02 * want;
    powered += p2;
    powered_light += p2 ? want : 0, light += want;
    MESSAGE("bin ", im.wavelengths[b], " nm: ", mean / want - 1, " rel. error, sigma ", sigma / want, " (image scatter ", se / want,
            ")", std::string(p2 ? ", powered for 2%" : ""));
    CHECK_MESSAGE(std::abs(mean - want) <= 4 * sigma, "bin ", im.wavelengths[b], " nm: ", mean, " vs ", want, " (sigma ", sigma, ")");
    // σ is that of independent wavelengths; the render stratifies the hero
    // wavelength over a pixel's samples (base/wavelength_sequence.h), which
    // can only lower the variance (measured: 20-40x below σ), so the image's
    // own scatter is bounded by it (256 pixels: +33%) and the 4σ window above
    // is conservative: its power for 2% holds.
    CHECK_MESSAGE(se < 1.33 * sigma, "bin ", im.wavelengths[b], " nm: scatter ", se, " vs sigma ", sigma);
  }
  // Powered for 2%: the 23 bins 420-640 nm, most of the light; the others
  // (little light, few samples: σ 0.4-1.6%) to 4σ = 1.6-6.3%.
  MESSAGE(powered, " bins powered for 2%, holding ", powered_light / light, " of the light");
  CHECK(powered >= 23);
  CHECK(powered_light >= 0.85 * light);  // 90.4%
}

TEST_CASE("spectral EXR: integrating the bins with the CIE 1931 CMFs gives the RGB EXR's XYZ") {
  test::TempDir dir("spectral_xyz");
  test::SmoothUplifter up;
  for (const char* il : {"D65", "FL11"}) {
    for (const char* bins : {"380:780:5", "380:780:10"}) {
      RenderJob job = furnace_job(dir, kOrange, up);
      job.illuminant = il;
      job.spectral = bins;
      run_render_job(job);
      const SpectralImage sp = read_spectral_exr(job.output);
      const LinearImage rgb = read_linear_image(job.output);
      const Observer& o = cie1931();
      const double step = sp.wavelengths[1] - sp.wavelengths[0];
      // Weights: the CMFs integrated over each bin (1 nm grid, linear
      // interpolation at 0.1 nm), and the centre rule x̄(λ_i)·STEP.
      auto cmf = [&](int k, double l) {
        const double x = l - kLambdaMin;
        const int i = std::clamp(int(x), 0, kGridCount - 2);
        const double t = x - i;
        const GridSpectrum& c = k == 0 ? o.x : k == 1 ? o.y : o.z;
        return c[size_t(i)] * (1 - t) + c[size_t(i + 1)] * t;
      };
      Vec3 box{0, 0, 0}, centre{0, 0, 0}, film{0, 0, 0};
      const size_t nb = sp.wavelengths.size(), np = size_t(sp.width) * size_t(sp.height);
      for (size_t b = 0; b < nb; ++b) {
        double wsum[3] = {0, 0, 0};
        for (int s = 0; s < 100; ++s)
          for (int k = 0; k < 3; ++k) wsum[k] += cmf(k, sp.wavelengths[b] - step / 2 + (s + 0.5) * step / 100) * step / 100;
        double mean = 0;
        for (size_t p = 0; p < np; ++p) mean += sp.values[p * nb + b];
        mean /= double(np);
        for (int k = 0; k < 3; ++k) box[k] += mean * wsum[k], centre[k] += mean * cmf(k, sp.wavelengths[b]) * step;
      }
      for (size_t p = 0; p < np; ++p)
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) film[r] += rgb.to_xyz[size_t(r * 3 + c)] * rgb.rgb[p * 3 + size_t(c)] / double(np);
      for (int k = 0; k < 3; ++k) {
        const double e_box = std::abs(box[k] / film[k] - 1), e_centre = std::abs(centre[k] / film[k] - 1);
        MESSAGE(std::string(il), " ", std::string(bins), " XYZ[", k, "]: film ", film[k], ", bins (CMF integrated per bin) rel. error ", e_box,
                ", centre rule ", e_centre);
        // The quadrature error: the light outside 377.5-782.5 nm and the
        // variation of L x̄ inside a bin (measured,
        // docs/measurements/spectral-output.md, "agreement of the bins with
        // the XYZ film":
        // <= 0.11% with 5 nm bins, <= 1.05% with 10 nm bins under FL11).
        const double tol = step < 7 ? 0.003 : 0.02;
        CHECK(e_box < tol);
        CHECK(e_centre < tol);
      }
    }
  }
}

TEST_CASE("prism compare's pass: one spectral film per channel x illuminant, each agreeing with its XYZ film") {
  test::TempDir dir("spectral_multi");
  CompareJob job;
  job.base.scene_path = dir.write("s.gltf", test::gltf_json(test::uv_sphere(1, 32, 16), kOrange));
  job.base.settings.width = 16, job.base.settings.height = 16, job.base.settings.spp = 8;
  job.base.spectral = "380:780:5";
  job.channels = {{"sigmoid", "builtin-sigmoid-srgb", false}, {"moment", "builtin-moment-srgb", false}};
  job.illuminants = {"D65", "FL11", "A"};
  const CompareResult r = run_compare_job(job);
  REQUIRE(r.spectral.size() == r.films.size());
  REQUIRE(r.films.size() == 6);
  const Observer& o = cie1931();
  for (size_t f = 0; f < r.films.size(); ++f) {
    const SpectralFilm& sp = r.spectral[f];
    const size_t nb = size_t(sp.bins().count), np = 256;
    double Y = 0, Yf = 0;
    for (size_t b = 0; b < nb; ++b) {
      // ȳ integrated over the bin (1 nm grid, 0.05 nm steps).
      double w = 0;
      for (int s = 0; s < 100; ++s) {
        const double l = sp.bins().centre(int(b)) - 2.5 + (s + 0.5) * 0.05, x = l - kLambdaMin;
        const int i = int(x);
        w += (o.y[size_t(i)] * (1 - (x - i)) + o.y[size_t(i + 1)] * (x - i)) * 0.05;
      }
      double mean = 0;
      for (size_t p = 0; p < np; ++p) mean += sp.data()[p * nb + b];
      Y += mean / double(np) * w;
    }
    for (size_t p = 0; p < np; ++p) Yf += r.films[f].xyz[p * 3 + 1] / double(np);
    CHECK_MESSAGE(std::abs(Y / Yf - 1) < 0.003, "film ", f, ": Y from bins ", Y, ", XYZ film ", Yf);
  }
}

TEST_CASE("spectral film memory is checked before the scene is loaded") {
  RenderJob job;
  job.scene_path = "/nonexistent/scene.gltf";
  job.settings.width = 1920, job.settings.height = 1080;
  job.spectral = "380:780:5";
  job.max_film_mb = 600;
  std::string err;
  try {
    run_render_job(job);
  } catch (const Error& e) {
    err = e.what();
  }
  CHECK(err.find("needs 641 MB, above the limit of 600 MB") != std::string::npos);
}

namespace {

// A 2x2 quad in the z = 0 plane facing +z with UVs, wearing a 4x4 texture
// (nearest filtering) named "checker"; cameras: orthographic ymag 1 at z = 5.
std::string textured_quad(const std::string& png_uri) {
  std::string bin;
  const std::vector<uint32_t> idx = {0, 1, 2, 0, 2, 3};
  const std::vector<float> pos = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  const std::vector<float> nrm = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  const std::vector<float> uv = {0, 1, 1, 1, 1, 0, 0, 0};
  test::append(bin, idx), test::append(bin, pos), test::append(bin, nrm), test::append(bin, uv);
  std::string j = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,1]}],)";
  j += R"("nodes":[{"mesh":0},{"camera":0,"translation":[0,0,5]}],)";
  j += R"("cameras":[{"type":"orthographic","orthographic":{"xmag":1,"ymag":1,"znear":0.01,"zfar":100}}],)";
  j += R"("meshes":[{"name":"board","primitives":[{"attributes":{"POSITION":1,"NORMAL":2,"TEXCOORD_0":3},"indices":0,"material":0}]}],)";
  j += R"("materials":[{"name":"checker","pbrMetallicRoughness":{"baseColorTexture":{"index":0},"metallicFactor":0}}],)";
  j += R"("textures":[{"source":0,"sampler":0}],"samplers":[{"magFilter":9728,"minFilter":9728}],)";
  j += R"("images":[{"uri":")" + png_uri + R"("}],)";
  j += R"("buffers":[{"byteLength":)" + std::to_string(bin.size()) + R"(,"uri":"data:application/octet-stream;base64,)" +
       test::base64(bin) + R"("}],)";
  j += R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":24},{"buffer":0,"byteOffset":24,"byteLength":48},)"
       R"({"buffer":0,"byteOffset":72,"byteLength":48},{"buffer":0,"byteOffset":120,"byteLength":32}],)";
  j += R"("accessors":[{"bufferView":0,"componentType":5125,"count":6,"type":"SCALAR"},)"
       R"({"bufferView":1,"componentType":5126,"count":4,"type":"VEC3","min":[-1,-1,0],"max":[1,1,0]},)"
       R"({"bufferView":2,"componentType":5126,"count":4,"type":"VEC3"},)"
       R"({"bufferView":3,"componentType":5126,"count":4,"type":"VEC2"}]})";
  return j;
}

}  // namespace

TEST_CASE("AOVs: albedo of a textured quad is the texture's linear RGB; normal, depth, position, uv, ids") {
  test::TempDir dir("aov");
  // The texture: 4x4 texels of distinct colours, written as 8-bit sRGB.
  std::vector<float> lin(4 * 4 * 3);
  for (int t = 0; t < 16; ++t)
    for (int c = 0; c < 3; ++c) lin[size_t(t * 3 + c)] = float(((t * 7 + c * 5) % 16) / 15.0);
  write_png((dir.path / "checker.png").string(), 4, 4, lin, 0, &srgb_encode);
  const RgbSpace& srgb = rgb_space(RgbSpaceId::SRGB);
  test::SmoothUplifter up;
  RenderJob job;
  job.scene_path = dir.write("quad.gltf", textured_quad("checker.png"));
  job.output = (dir.path / "aov.exr").string();
  job.settings.width = 16, job.settings.height = 16, job.settings.spp = 4;
  job.uplifter_override = &up;
  job.png = false;
  job.aov = "albedo,normal,depth,position,uv,material,instance";
  const RenderOutcome out = run_render_job(job);
  const AovImages& a = out.aov;
  CHECK(out.summary.find(", AOVs ") != std::string::npos);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      const size_t p = size_t(y) * 16 + size_t(x);
      // Pixel (x, y) lies inside texel (x/4, y/4) (the quad fills the frame).
      const int t = (y / 4) * 4 + x / 4;
      for (int c = 0; c < 3; ++c) {
        const double code = std::lround(255.0 * srgb_encode(lin[size_t(t * 3 + c)]));
        REQUIRE(a.albedo[p * 3 + size_t(c)] == doctest::Approx(srgb.decode(code / 255.0)).epsilon(1e-5));
      }
      CHECK(a.normal[p * 3 + 2] == doctest::Approx(1));
      CHECK(std::abs(a.normal[p * 3]) < 1e-6f);
      CHECK(a.depth[p] == doctest::Approx(5));  // orthographic: distance to the camera plane
      CHECK(std::abs(a.position[p * 3 + 2]) < 1e-6f);
      // Mean position and uv over the jittered samples: within the pixel.
      const double px = -1 + (x + 0.5) / 8, py = 1 - (y + 0.5) / 8;
      CHECK(std::abs(a.position[p * 3] - px) <= 1.0 / 16 + 1e-6);
      CHECK(std::abs(a.position[p * 3 + 1] - py) <= 1.0 / 16 + 1e-6);
      CHECK(std::abs(a.uv[p * 2] - (x + 0.5) / 16) <= 1.0 / 32 + 1e-6);
      CHECK(std::abs(a.uv[p * 2 + 1] - (y + 0.5) / 16) <= 1.0 / 32 + 1e-6);
      CHECK(a.material[p] == 0);
      CHECK(a.instance[p] == 0);
    }
  CHECK(a.material_names.at(0) == "checker");
  CHECK(a.instance_names.at(0) == "board");
  // Perspective camera straight on: the planar depth is the same everywhere
  // (the ray length is not), the normal still +z.
  job.look_from_set = true;
  job.look_from = {0, 0, 5};
  job.look_at_set = true;
  job.look_at = {0, 0, 0};
  job.yfov = 0.3f;
  job.aov = "normal,depth,material";
  const RenderOutcome persp = run_render_job(job);
  for (size_t p = 0; p < 256; ++p) {
    REQUIRE(persp.aov.depth[p] == doctest::Approx(5).epsilon(1e-5));
    REQUIRE(persp.aov.normal[p * 3 + 2] == doctest::Approx(1));
  }
  // Deterministic: the same layers again, and for another thread count.
  job.settings.threads = 1;
  const RenderOutcome again = run_render_job(job);
  CHECK(again.aov.depth == persp.aov.depth);
  CHECK(again.aov.normal == persp.aov.normal);
  // Nothing hit: depth 1e10, ids -1, albedo 0.
  job.look_from = {0, 0, -5};
  job.look_at = {0, 0, -10};
  job.aov = "albedo,depth,material,instance";
  const RenderOutcome miss = run_render_job(job);
  CHECK(miss.aov.depth[0] == 1e10f);
  CHECK(miss.aov.material[0] == -1);
  CHECK(miss.aov.instance[0] == -1);
  CHECK(miss.aov.albedo[0] == 0);
  CHECK_THROWS_AS(AovSet::parse("albedo,shadow"), Error);
}
