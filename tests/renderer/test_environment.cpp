// Environment maps (issue 14): orientation, the sampling distribution
// (chi-square), unbiased importance sampling against brute force, a
// constant map against the uniform environment, .exr against .hdr, and
// bad files.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <doctest/doctest.h>
#include <stb_image_write.h>

#include <functional>
#include <random>

#include "renderer/scene/camera.h"
#include "renderer/scene/ray_tracer.h"
#include "renderer/lights/environment_map.h"
#include "renderer/gltf/loader.h"
#include "renderer/film/image_io.h"
#include "renderer/integrator/path_integrator.h"
#include "renderer/lights/light_set.h"
#include "test_support.h"
#include "common/error.h"
#include "uplift/illuminant.h"
#include "uplift/spectra_csv.h"

using namespace prism;
using namespace prism::render;

namespace {

EnvironmentImage image_of(int w, int h, const std::function<void(int, int, float*)>& f) {
  EnvironmentImage im;
  im.width = w, im.height = h;
  im.rgb.resize(size_t(w) * size_t(h) * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) f(x, y, &im.rgb[(size_t(y) * size_t(w) + size_t(x)) * 3]);
  return im;
}

// Grey sky of 0.5 with a one-texel white sun of 2e4 at texel (19, 9) of 64 × 32.
EnvironmentImage sun_sky() {
  return image_of(64, 32, [](int x, int y, float* c) {
    const float v = (x == 19 && y == 9) ? 2e4f : 0.5f;
    c[0] = c[1] = c[2] = v;
  });
}

const std::string kWhiteLambert =
    R"({"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1],"metallicFactor":0,"roughnessFactor":1},)"
    R"("extensions":{"KHR_materials_specular":{"specularFactor":0}}})";

// A white Lambertian plane (y = 0, normal +y) lit by `lights`, depth 1.
struct PlaneRig {
  test::TempDir dir{"envplane"};
  Scene scene;
  test::SmoothUplifter up;
  Illuminant il = illuminant("D65");
  EmissionSpectrum emission{il};
  std::unique_ptr<RayTracer> tracer;
  std::unique_ptr<EnvironmentMap> map;
  std::unique_ptr<LightSet> lights;
  std::unique_ptr<PathIntegrator> integrator;
  PlaneRig(std::unique_ptr<EnvironmentMap> m, float uniform_strength) : map(std::move(m)) {
    scene = load_gltf(dir.write("plane.gltf", test::gltf_json(test::quad(10), kWhiteLambert)));
    tracer = std::make_unique<RayTracer>(scene);
    const SpectralContext ctx{&up, &emission};
    lights = std::make_unique<LightSet>(scene, ctx, true, uniform_strength, map.get());
    integrator = std::make_unique<PathIntegrator>(scene, *tracer, *lights, ctx, 1);
  }
  // n estimates of L(λ)/E(λ) (the wavelength mean) at the plane's centre
  // seen from straight above; `ref` (per wavelength, optional): divide by
  // ref(λ) instead of E(λ).
  std::vector<double> estimates(int n, const std::function<Spectral(const Wavelengths&)>& ref = nullptr) const {
    std::vector<double> out;
    Ray ray;
    ray.o = {0.01f, 5, 0.02f};
    ray.d = {0, -1, 0};
    for (int k = 0; k < n; ++k) {
      PixelSampler sampler(7, 0, uint32_t(k));
      sampler.start_dimension(0);
      sampler.next(), sampler.next();
      const Wavelengths wl = Wavelengths::sample(sampler.next());
      uint64_t rays = 0;
      const Spectral L = integrator->radiance(ray, wl, sampler, rays);
      Spectral r;
      if (ref) r = ref(wl);
      else
        for (int j = 0; j < kSpectralSamples; ++j) r[j] = emission.at(wl.lambda[j]);
      // Σ L / Σ ref: unbiased for E[L | λ] = c · ref(λ) (ref may be 0 at some λ).
      double sl = 0, sr = 0;
      for (int j = 0; j < kSpectralSamples; ++j) sl += double(L[j]), sr += double(r[j]);
      out.push_back(sl / sr);
    }
    return out;
  }
};

// A float RGB EXR written as given (write_exr zeroes non-finite values).
void write_raw_exr(const std::string& path, int w, int h, std::vector<float> rgb) {
  Imf::Header header(w, h);
  for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
  Imf::FrameBuffer fb;
  char* base = reinterpret_cast<char*>(rgb.data());
  const size_t xs = 3 * sizeof(float), ys = xs * size_t(w);
  fb.insert("R", Imf::Slice(Imf::FLOAT, base, xs, ys));
  fb.insert("G", Imf::Slice(Imf::FLOAT, base + 4, xs, ys));
  fb.insert("B", Imf::Slice(Imf::FLOAT, base + 8, xs, ys));
  Imf::OutputFile file(path.c_str(), header);
  file.setFrameBuffer(fb);
  file.writePixels(h);
}

void mean_var(const std::vector<double>& v, double& mean, double& var) {
  mean = 0;
  for (double x : v) mean += x / double(v.size());
  var = 0;
  for (double x : v) var += (x - mean) * (x - mean) / double(v.size() - 1);
}

// (1/π) ∫ m(ω) cos θ dω over the upper hemisphere of the map's bilinear
// radiance (white map: m = R = G = B), 8 × 8 midpoint samples per texel.
double brute_force_exitance(const EnvironmentMap& map) {
  const int su = map.width() * 8, sv = map.height() * 8;
  double sum = 0;
  for (int j = 0; j < sv / 2; ++j) {  // v < 1/2: the upper hemisphere (y > 0)
    const double v = (j + 0.5) / sv, theta = M_PI * v;
    for (int i = 0; i < su; ++i) {
      const double u = (i + 0.5) / su;
      float rgb[3];
      map.radiance(map.direction(float(u), float(v)), rgb);
      sum += double(rgb[1]) * std::cos(theta) * std::sin(theta);
    }
  }
  return sum * 2 * M_PI * M_PI / (double(su) * sv) / M_PI;
}

}  // namespace

TEST_CASE("environment map orientation is Cycles' for a glTF imported into Blender") {
  const EnvironmentMap map(image_of(8, 4, [](int, int, float* c) { c[0] = c[1] = c[2] = 1; }), 1, 0);
  auto near = [](Vec3f a, Vec3f b) { return length(a - b) < 1e-5f; };
  CHECK(near(map.direction(0.5f, 0.5f), {1, 0, 0}));    // image centre: +X
  CHECK(near(map.direction(0.25f, 0.5f), {0, 0, -1}));  // a default glTF camera's view
  CHECK(near(map.direction(0.75f, 0.5f), {0, 0, 1}));
  CHECK(near(map.direction(0.3f, 0.0f), {0, 1, 0}));    // top row: up
  CHECK(map.uv({0, 0, -1}).x == doctest::Approx(0.25f));
  CHECK(map.uv({0, -1, 0}).y == doctest::Approx(1.0f));
  // Blender's Mapping node Z rotation of 90°: the lookup moves by -1/4 in u.
  const EnvironmentMap rot(image_of(8, 4, [](int, int, float* c) { c[0] = c[1] = c[2] = 1; }), 1, float(M_PI / 2));
  CHECK(rot.uv({1, 0, 0}).x == doctest::Approx(0.25f));
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> U(0.001f, 0.999f);
  for (int k = 0; k < 1000; ++k) {
    const float u = U(rng), v = U(rng);
    const Vec2f t = rot.uv(rot.direction(u, v));
    REQUIRE(t.x == doctest::Approx(u).epsilon(1e-4));
    REQUIRE(t.y == doctest::Approx(v).epsilon(1e-4));
  }
}

TEST_CASE("environment map sampling: chi-square of the texel distribution, pdf consistent and normalised") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> U(0, 1);
  // Random texels with zero rows and a bright spot.
  const EnvironmentMap map(image_of(16, 8,
                                    [&](int x, int y, float* c) {
                                      const float v = (y >= 1 && y <= 3) ? 0.0f : (x == 5 && y == 5 ? 40.0f : U(rng));
                                      c[0] = v, c[1] = 0.5f * v, c[2] = 0.2f * v;
                                    }),
                           1, 0.7f);
  const int W = 16, H = 8, N = 200000;
  std::vector<double> count(size_t(W * H), 0.0);
  int edge = 0;
  for (int k = 0; k < N; ++k) {
    float pdf = 0;
    const Vec3f d = map.sample(U(rng), U(rng), pdf);
    if (!(pdf > 0)) {  // rounded across an edge into the black row: rejected
      ++edge;
      continue;
    }
    REQUIRE(pdf == doctest::Approx(map.pdf(d)).epsilon(1e-2));
    const Vec2f t = map.uv(d);
    const int x = std::min(W - 1, int(t.x * W)), y = std::min(H - 1, int(t.y * H));
    count[size_t(y * W + x)] += 1;
  }
  // Expected probability of a texel: ∫ pdf dω over it (midpoint rule in
  // the texel, 16 × 16 points).
  double chi2 = 0, total = 0;
  int dof = -1;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      double p = 0;
      for (int j = 0; j < 16; ++j)
        for (int i = 0; i < 16; ++i) {
          const float u = (float(x) + (float(i) + 0.5f) / 16) / W, v = (float(y) + (float(j) + 0.5f) / 16) / H;
          // map.direction() takes lookup coordinates after rotation.
          p += double(map.pdf(map.direction(u, v))) * 2 * M_PI * M_PI * std::sin(M_PI * v) / (double(W * H) * 256);
        }
      total += p;
      const double e = p * N;
      if (e < 5) {
        CHECK(count[size_t(y * W + x)] <= 5 * std::max(1.0, e) + 5);
        continue;
      }
      chi2 += (count[size_t(y * W + x)] - e) * (count[size_t(y * W + x)] - e) / e;
      ++dof;
    }
  CHECK(total == doctest::Approx(1.0).epsilon(0.01));
  CHECK(edge < N / 10000);
  // Wilson–Hilferty: the chi-square quantile at p = 1 - 1e-6 (z = 4.75).
  const double k = dof, crit = k * std::pow(1 - 2 / (9 * k) + 4.75 * std::sqrt(2 / (9 * k)), 3);
  INFO("chi2 " << chi2 << " dof " << dof << " critical " << crit);
  CHECK(chi2 < crit);
  CHECK(dof > 60);
  // The density follows the luminance: the bright texel is sampled far more
  // often than its row neighbours; row 2, black with black neighbours (the
  // bilinear radiance is 0 there), never.
  CHECK(count[size_t(5 * W + 5)] > 10 * count[size_t(5 * W + 9)]);
  for (int x = 0; x < W; ++x) CHECK(count[size_t(2 * W + x)] == 0);
}

TEST_CASE("environment importance sampling is unbiased under a small bright sun and beats BSDF sampling 10x") {
  auto map = std::make_unique<EnvironmentMap>(sun_sky(), 1, 0);
  const double truth = brute_force_exitance(*map);
  PlaneRig rig(std::make_unique<EnvironmentMap>(sun_sky(), 1, 0), 1);
  const int n = 20000;
  double mean = 0, var = 0;
  mean_var(rig.estimates(n), mean, var);
  INFO("truth " << truth << " mean " << mean << " sigma " << std::sqrt(var / n));
  CHECK(std::abs(mean - truth) < 3 * std::sqrt(var / n));
  CHECK(truth > 10);  // the sun dominates
  // BSDF (cosine) sampling alone: the estimate of (1/π)∫ m cos dω is m(ω).
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> U(0, 1);
  std::vector<double> bsdf;
  for (int k = 0; k < n; ++k) {
    const float r = std::sqrt(U(rng)), phi = 2 * kPi * U(rng);
    const Vec3f d{r * std::cos(phi), std::sqrt(std::max(0.0f, 1 - r * r)), r * std::sin(phi)};
    float rgb[3];
    map->radiance(d, rgb);
    bsdf.push_back(rgb[1]);
  }
  double bmean = 0, bvar = 0;
  mean_var(bsdf, bmean, bvar);
  INFO("variance MIS " << var << " BSDF only " << bvar);
  CHECK(bvar >= 10 * var);
}

TEST_CASE("a constant environment map renders like the uniform environment of the same radiance") {
  const int n = 4000;
  double mean = 0, var = 0;
  {
    PlaneRig uniform(nullptr, 2.5f);
    mean_var(uniform.estimates(n), mean, var);
    CHECK(mean == doctest::Approx(2.5).epsilon(1e-4));  // cosine NEE + MIS is exact here
  }
  PlaneRig white(std::make_unique<EnvironmentMap>(
                     image_of(32, 16, [](int, int, float* c) { c[0] = c[1] = c[2] = 1; }), 2.5f, 0.3f),
                 1);
  mean_var(white.estimates(n), mean, var);
  INFO("white map mean " << mean << " sigma " << std::sqrt(var / n));
  CHECK(std::abs(mean - 2.5) < 3 * std::sqrt(var / n) + 1e-4);
  // A coloured constant map: the plane reflects exactly the map's spectrum.
  const float c[3] = {0.2f, 0.5f, 0.8f};
  PlaneRig coloured(std::make_unique<EnvironmentMap>(
                        image_of(32, 16, [&](int, int, float* t) { t[0] = c[0], t[1] = c[1], t[2] = c[2]; }), 1, 0),
                    1);
  const SpectralContext ctx{&coloured.up, &coloured.emission};
  mean_var(coloured.estimates(n, [&](const Wavelengths& wl) { return emitted_spectrum(ctx, c, 1.0f, wl); }), mean,
           var);
  INFO("coloured map mean " << mean << " sigma " << std::sqrt(var / n));
  CHECK(std::abs(mean - 1.0) < 3 * std::sqrt(var / n) + 1e-4);
}

TEST_CASE("the same map as .exr and as .hdr loads to the same radiance within RGBE quantisation") {
  test::TempDir dir("envfiles");
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> U(-3, 3);
  const int w = 37, h = 19;
  const EnvironmentImage src = image_of(w, h, [&](int, int, float* c) {
    for (int k = 0; k < 3; ++k) c[k] = std::pow(10.0f, U(rng));
  });
  const std::string exr = (dir.path / "map.exr").string(), hdr = (dir.path / "map.hdr").string();
  write_exr(exr, w, h, src.rgb, srgb_chromaticities(), false);
  REQUIRE(stbi_write_hdr(hdr.c_str(), w, h, 3, src.rgb.data()));
  std::vector<std::string> warnings;
  const EnvironmentImage a = read_environment_image(exr, warnings), b = read_environment_image(hdr, warnings);
  CHECK(warnings.empty());
  REQUIRE(a.width == w);
  REQUIRE(b.width == w);
  REQUIRE(b.height == h);
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    REQUIRE(a.rgb[i] == src.rgb[i]);  // float EXR: exact
    const size_t t = i / 3 * 3;
    const float m = std::max({src.rgb[t], src.rgb[t + 1], src.rgb[t + 2]});
    REQUIRE(std::abs(b.rgb[i] - a.rgb[i]) <= m / 128);  // 8-bit mantissa of the shared exponent
  }
}

TEST_CASE("bad environment maps: one-line errors before allocating, or clamping with a warning") {
  test::TempDir dir("envbad");
  std::vector<std::string> warnings;
  auto fails = [&](const std::string& path, const std::string& what) {
    try {
      read_environment_image(path, warnings);
      FAIL("no error for " << path);
    } catch (const Error& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).rfind(path + ": ", 0) == 0);
      CHECK(std::string(e.what()).find(what) != std::string::npos);
      CHECK(std::string(e.what()).find('\n') == std::string::npos);
    }
  };
  fails((dir.path / "missing.hdr").string(), "no such");
  fails(dir.write("map.png", "not an image"), "must be OpenEXR");
  fails(dir.write("text.hdr", "hello"), "not a Radiance");
  fails(dir.write("zero.hdr", std::string("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 0 +X 8\n")), "no texels");
  fails(dir.write("huge.hdr", std::string("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 90000 +X 180000\n")),
        "above the limit");
  fails(dir.write("xyze.hdr", std::string("#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 4 +X 8\n")), "unsupported");
  // Truncated files: a valid map cut short.
  std::vector<float> px(64 * 32 * 3, 1.5f);
  const std::string hdr = (dir.path / "full.hdr").string(), exr = (dir.path / "full.exr").string();
  REQUIRE(stbi_write_hdr(hdr.c_str(), 64, 32, 3, px.data()));
  write_exr(exr, 64, 32, px, srgb_chromaticities(), false);
  for (const auto& [full, name] : {std::pair{hdr, std::string("cut.hdr")}, std::pair{exr, std::string("cut.exr")}}) {
    const std::string bytes = read_text_file(full);
    fails(dir.write(name, bytes.substr(0, bytes.size() * 2 / 3)), name == "cut.hdr" ? "truncated" : "OpenEXR");
  }
  // Non-finite and negative texels: set to 0 with one warning line.
  std::vector<float> bad(8 * 4 * 3, 1.0f);
  bad[0] = NAN, bad[4] = -2, bad[7] = INFINITY, bad[9] = 3e30f;
  const std::string path = (dir.path / "bad.exr").string();
  write_raw_exr(path, 8, 4, bad);
  warnings.clear();
  const EnvironmentImage im = read_environment_image(path, warnings);
  REQUIRE(warnings.size() == 2);
  CHECK(warnings[0].find("3 non-finite or negative") != std::string::npos);
  CHECK(im.rgb[0] == 0);
  CHECK(im.rgb[4] == 0);
  CHECK(im.rgb[9] == kMaxEnvironmentRadiance);
}
