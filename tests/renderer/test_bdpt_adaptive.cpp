// Adaptive sampling with bidirectional path tracing (docs/adaptive-sampling.md,
// "Light tracing"; issue 30): a converged adaptive bdpt render agrees with
// a fixed-spp one (Welch t per block over seeds); pixels that reached T
// took fewer samples than those that did not; the per-pixel error
// estimate, light tracing's part included, matches the spread over seeds
// where only light tracing lights the floor (a point light's caustic);
// bitwise the same for 1 and 2 threads, and equal to the fixed render when
// every pixel takes the same count; the render job's spp layer and
// summary; plan() keeps sampling when only light tracing is noisy. ctest:
// test_bdpt (the bdpt:* cases).
#include <doctest/doctest.h>

#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfFrameBuffer.h>
#include <ImfStringAttribute.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

#include "renderer/film/output_space.h"
#include "renderer/integrator/adaptive_sampling.h"
#include "renderer/gltf/loader.h"
#include "renderer/integrator/bdpt_integrator.h"
#include "renderer/integrator/render_loop.h"
#include "renderer/job/render_job.h"
#include "renderer/lights/light_set.h"
#include "renderer/scene/camera.h"
#include "renderer/scene/camera_importance.h"
#include "renderer/scene/ray_tracer.h"
#include "d65_rig.h"

using namespace prism;
using namespace prism::render;

namespace {

// scenes/convergence/glass-sphere-point.gltf at 16×16: a glass ball on a
// grey floor lit by a point light. The caustic under the ball is light
// tracing's alone (a delta light through a delta interface: no camera
// strategy finds it); the ball's pixels are costly and noisy, the lit
// floor cheap and smooth, so adaptive counts differ by 5× and more.
struct PointBall : test::D65Spectra {
  static constexpr int kSize = 16;
  Scene scene;
  std::unique_ptr<RayTracer> tracer;
  std::unique_ptr<LightSet> lights;
  std::unique_ptr<Camera> camera;
  std::unique_ptr<BdptIntegrator> bdpt;
  PointBall() {
    scene = load_gltf(std::string(PRISM_SOURCE_DIR) + "/scenes/convergence/glass-sphere-point.gltf");
    REQUIRE(!scene.cameras.empty());
    tracer = std::make_unique<RayTracer>(scene);
    lights = std::make_unique<LightSet>(scene, ctx, false, 0.0f, nullptr);
    camera = std::make_unique<Camera>(scene.cameras[0], kSize, kSize);
    const CameraImportance imp(scene.cameras[0], kSize, kSize);
    REQUIRE(imp.supported());
    bdpt = std::make_unique<BdptIntegrator>(scene, *tracer, *lights, ctx, nullptr, imp, 6);
  }
  static RenderSettings settings(int spp, uint64_t seed, double threshold = 0) {
    RenderSettings s;
    s.width = s.height = kSize;
    s.spp = spp, s.seed = seed, s.max_depth = 6;
    s.noise_threshold = threshold;
    s.min_spp = 8;
    return s;
  }
  Film render(const RenderSettings& s, PassReport& report) const {
    RenderStats stats;
    return std::move(render_passes(*bdpt, *camera, s, PassControl{}, stats, report)[0]);
  }
};

// The caustic's pixels: scenes/convergence/regions.json's "sphere-point"
// rectangle (fractions of the image, a pixel counts by its centre).
bool in_caustic(int x, int y) {
  const double u = (x + 0.5) / PointBall::kSize, v = (y + 0.5) / PointBall::kSize;
  return u >= 0.5 && u <= 0.8 && v >= 0.62 && v <= 0.94;
}

void mean_var(const std::vector<double>& x, double& mean, double& var) {
  mean = 0, var = 0;
  for (double a : x) mean += a / double(x.size());
  for (double a : x) var += (a - mean) * (a - mean) / double(x.size() - 1);
}

}  // namespace

// Splats normalised by the pixel's own count instead of the image's mean
// count bias the pixels whose counts differ from the mean by the ratio:
// here up to |t| 13.5 (docs/measurements/adaptive-sampling.md).
TEST_CASE("bdpt: adaptive sampling agrees with fixed-spp bdpt (Welch t per 4x4 block over 8 seeds)") {
  const PointBall rig;
  const int seeds = 8, bw = 4, nb = PointBall::kSize / bw;
  auto blocks = [&](double threshold, int spp, uint64_t seed0, double& mean_spp, int& least, int& most) {
    std::vector<std::vector<double>> v(size_t(nb * nb));
    mean_spp = 0, least = 1 << 30, most = 0;
    for (int k = 0; k < seeds; ++k) {
      PassReport report;
      const Film f = rig.render(PointBall::settings(spp, seed0 + uint64_t(k), threshold), report);
      mean_spp += (threshold > 0 ? report.spp_mean : report.spp) / seeds;
      least = std::min(least, threshold > 0 ? report.spp_min : report.spp), most = std::max(most, report.spp);
      for (int b = 0; b < nb * nb; ++b) {
        double m = 0;
        for (int y = 0; y < bw; ++y)
          for (int x = 0; x < bw; ++x) m += f.pixel((b % nb) * bw + x, (b / nb) * bw + y)[1] / (bw * bw);
        v[size_t(b)].push_back(m);
      }
    }
    return v;
  };
  double spp_fixed, spp_adaptive;
  int lf, mf, la, ma;
  const auto fixed = blocks(0, 128, 100, spp_fixed, lf, mf);
  const auto adaptive = blocks(0.06, 512, 200, spp_adaptive, la, ma);
  MESSAGE("mean spp: fixed " << spp_fixed << ", adaptive " << spp_adaptive << " (min " << la << ", max " << ma << ")");
  REQUIRE(ma >= 3 * la);  // counts differ: a wrong splat normalisation would show
  double worst = 0;
  for (size_t i = 0; i < fixed.size(); ++i) {
    double mf_, vf, ma_, va;
    mean_var(fixed[i], mf_, vf);
    mean_var(adaptive[i], ma_, va);
    const double se = std::sqrt(vf / seeds + va / seeds);
    const double t = se > 0 ? (ma_ - mf_) / se : (ma_ == mf_ ? 0 : INFINITY);
    worst = std::max(worst, std::abs(t));
    INFO("block " << i << ": fixed " << mf_ << ", adaptive " << ma_ << ", t " << t);
    CHECK(std::abs(t) < 5.0);  // Welch t, ~14 dof: p ~ 2e-4 per block
  }
  MESSAGE("largest |t| over " << fixed.size() << " blocks: " << worst);
}

// The estimate's light-traced part (splat_statistics.h) against the real
// spread of pixel means over seeds, in the caustic (light tracing's alone)
// and elsewhere. Every pixel takes 64 samples (--min-spp 64 = --spp), so
// the spread is of one count. Without the splats' variance the caustic's
// estimate falls to a fraction of the spread (docs/measurements/adaptive-sampling.md).
// Also: the pixels that reached T took fewer samples than those that did not.
TEST_CASE("bdpt: adaptive error estimate includes light tracing (caustic) and matches the spread over seeds") {
  const PointBall rig;
  const int seeds = 10, n = PointBall::kSize;
  const size_t pixels = size_t(n * n);
  const Mat3 m = output_space_matrix(output_space("srgb"), d65_white_xyz());
  std::vector<double> sum(pixels * 3, 0), sum2(pixels * 3, 0), estimate(pixels, 0);
  double img[3] = {0, 0, 0};
  for (int k = 0; k < seeds; ++k) {
    PassReport report;
    RenderSettings rs = PointBall::settings(64, 300 + uint64_t(k), 1e-9);
    rs.min_spp = 64;  // the first pass renders them all
    const Film f = rig.render(rs, report);
    REQUIRE(report.spp_min == 64);
    for (size_t p = 0; p < pixels; ++p) {
      estimate[p] += double(report.pixel_error[p]) / seeds;
      const auto xyz = f.pixel(int(p) % n, int(p) / n);
      const Vec3 rgb = m * Vec3{double(xyz[0]), double(xyz[1]), double(xyz[2])};
      for (int c = 0; c < 3; ++c) {
        sum[p * 3 + size_t(c)] += rgb[size_t(c)], sum2[p * 3 + size_t(c)] += rgb[size_t(c)] * rgb[size_t(c)];
        img[c] += rgb[size_t(c)] / double(pixels * seeds);
      }
    }
  }
  std::vector<double> caustic, rest;
  for (size_t p = 0; p < pixels; ++p) {
    double spread = 0;
    bool bright = true;
    for (int c = 0; c < 3; ++c) {
      const double mean = sum[p * 3 + size_t(c)] / seeds;
      const double var = std::max(0.0, (sum2[p * 3 + size_t(c)] - seeds * mean * mean) / (seeds - 1));
      bright &= mean > 0.05 * img[c];
      if (mean > 0) spread += var / (mean * mean) / 3;
    }
    if (!bright || !(spread > 0)) continue;
    (in_caustic(int(p) % n, int(p) / n) ? caustic : rest).push_back(estimate[p] / std::sqrt(spread));
  }
  REQUIRE(caustic.size() >= 10);
  REQUIRE(rest.size() >= 40);
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const double mc = median(caustic), mr = median(rest);
  MESSAGE("estimated / measured relative error, median: caustic " << mc << " (" << caustic.size() << " pixels), elsewhere "
                                                                   << mr << " (" << rest.size() << ")");
  CHECK(mc > 0.6);
  CHECK(mc < 3.0);
  CHECK(mr > 0.6);
  CHECK(mr < 5.0);

  // The threshold stops pixels: those at T took fewer samples than those above it.
  PassReport report;
  const double T = 0.05;
  rig.render(PointBall::settings(1024, 7, T), report);
  double below = 0, above = 0;
  int nb = 0, na = 0;
  for (size_t p = 0; p < pixels; ++p)
    if (report.pixel_error[p] <= T)
      below += report.pixel_spp[p], ++nb;
    else
      above += report.pixel_spp[p], ++na;
  REQUIRE(nb > 0);
  REQUIRE(na > 0);
  MESSAGE("pixels at T: " << nb << ", mean " << below / nb << " spp; above T: " << na << ", mean " << above / na << " spp");
  CHECK(below / nb < 0.7 * above / na);
  CHECK(report.image_error <= T);
}

TEST_CASE("bdpt: adaptive sampling is bitwise the same for 1 and 2 threads, and equal counts give the fixed render") {
  const PointBall rig;
  RenderSettings s = PointBall::settings(1024, 42, 0.05);
  PassReport r1, r2;
  s.threads = 1;
  const Film a = rig.render(s, r1);
  s.threads = 2;
  const Film b = rig.render(s, r2);
  CHECK(std::memcmp(a.xyz.data(), b.xyz.data(), a.xyz.size() * sizeof(float)) == 0);
  CHECK(r1.pixel_spp == r2.pixel_spp);
  CHECK(r1.spp_min < r1.spp);
  // T out of reach at 32 spp: every pixel takes 32 samples, and the
  // splats' normalisation (the image's mean count) is the pixel's own: the
  // fixed render's bits.
  PassReport rf, ra;
  const Film fixed = rig.render(PointBall::settings(32, 5), rf);
  const Film all = rig.render(PointBall::settings(32, 5, 1e-9), ra);
  REQUIRE(ra.spp_min == 32);
  CHECK(std::memcmp(fixed.xyz.data(), all.xyz.data(), fixed.xyz.size() * sizeof(float)) == 0);
  // compare's lanes (D65 and A on one set of subpaths, bdpt_lanes.h): each
  // lane's splats kept apart in its own film, the same bits as the fixed
  // two-lane render at equal counts, and the same for 1 and 2 threads.
  const Illuminant il_a = illuminant("A");
  const EmissionSpectrum e_a{il_a};
  const CameraImportance imp(rig.scene.cameras[0], PointBall::kSize, PointBall::kSize);
  const BdptIntegrator lanes(rig.scene, *rig.tracer, {{rig.ctx, rig.lights.get()}}, {&rig.emission, &e_a}, nullptr, imp,
                             6, true);
  auto lane_films = [&](const RenderSettings& rs, PassReport& report) {
    RenderStats stats;
    return render_passes(lanes, *rig.camera, rs, PassControl{}, stats, report);
  };
  PassReport lf, la, l1, l2;
  const std::vector<Film> lanes_fixed = lane_films(PointBall::settings(32, 5), lf);
  const std::vector<Film> lanes_all = lane_films(PointBall::settings(32, 5, 1e-9), la);
  REQUIRE(lanes_fixed.size() == 2);
  REQUIRE(lanes_all.size() == 2);
  for (size_t i = 0; i < 2; ++i)
    CHECK(std::memcmp(lanes_fixed[i].xyz.data(), lanes_all[i].xyz.data(), lanes_fixed[i].xyz.size() * sizeof(float)) == 0);
  RenderSettings ls = PointBall::settings(512, 42, 0.08);
  ls.threads = 1;
  const std::vector<Film> one = lane_films(ls, l1);
  ls.threads = 2;
  const std::vector<Film> two = lane_films(ls, l2);
  CHECK(l1.pixel_spp == l2.pixel_spp);
  CHECK(l1.spp_min < l1.spp);
  for (size_t i = 0; i < 2; ++i) CHECK(std::memcmp(one[i].xyz.data(), two[i].xyz.data(), one[i].xyz.size() * sizeof(float)) == 0);
}

// Through the render job (what `prism render --integrator bdpt
// --noise-threshold T` runs): the summary line, the EXR's spp layer and its
// header's mean / min / max, as for the path tracer.
TEST_CASE("bdpt: adaptive render job writes the spp layer, its mean/min/max and the summary") {
  test::TempDir dir("bdpt_adaptive_exr");
  test::SmoothUplifter up;
  RenderJob job;
  job.scene_path = std::string(PRISM_SOURCE_DIR) + "/scenes/convergence/glass-sphere-point.gltf";
  job.output = (dir.path / "a.exr").string();
  job.integrator = "bdpt";
  job.settings = PointBall::settings(512, 3, 0.08);
  job.given = {"res", "max_depth"};  // not the camera's aspect, not the scene's depth 12
  job.uplifter_override = &up;
  job.png = false;
  const RenderOutcome out = run_render_job(job);
  CHECK(out.summary.find("adaptive, noise threshold 0.08") != std::string::npos);
  const int n = PointBall::kSize;
  REQUIRE(out.pixel_spp.size() == size_t(n * n));
  Imf::InputFile file(job.output.c_str());
  const Imf::Header& h = file.header();
  auto text = [&](const char* key) {
    const auto* a = h.findTypedAttribute<Imf::StringAttribute>(key);
    REQUIRE(a != nullptr);
    return a->value();
  };
  uint64_t total = 0;
  uint32_t least = UINT32_MAX, most = 0;
  for (uint32_t c : out.pixel_spp) total += c, least = std::min(least, c), most = std::max(most, c);
  CHECK(text("prism:integrator") == "bdpt");
  CHECK(std::stod(text("prism:spp_mean")) == doctest::Approx(double(total) / (n * n)).epsilon(1e-5));
  CHECK(std::stoi(text("prism:spp_min")) == int(least));
  CHECK(std::stoi(text("prism:spp_max")) == int(most));
  CHECK(least < most);
  std::vector<float> spp(size_t(n * n));
  Imf::FrameBuffer fb;
  fb.insert("spp", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(spp.data()), sizeof(float), sizeof(float) * size_t(n)));
  file.setFrameBuffer(fb);
  file.readPixels(0, n - 1);
  for (size_t p = 0; p < spp.size(); ++p) CHECK(spp[p] == float(out.pixel_spp[p]));
}

// plan() on synthetic sums: 16 pixels of 256 samples whose camera part is
// noise-free (0.5 white in every batch) and whose light-traced part (also
// 0.5 white) has relative variance 1e-4 (error 0.01 against T 0.005).
// Only more light subpaths lower it, from any pixel: every pixel gets the
// same samples, up to the growth cap (the pass doubles the cost). Without
// the splats' shared term in the allocation (u) every pixel's s_p is 0
// and the plan stops, the image at twice T.
TEST_CASE("bdpt: adaptive plan() samples every pixel when only light tracing is noisy") {
  const int w = 16;
  const uint32_t n = 256;
  const double T = 0.005, vs = 1e-4;
  AdaptiveSampling a(w, 1, 1, T, 0, 1 << 20);
  const Mat3 to_xyz = inverse(output_space_matrix(output_space("srgb"), d65_white_xyz()));
  const Vec3 white = to_xyz * Vec3{1, 1, 1};
  std::vector<SampleSum> sums(size_t(w) * 3), splat(size_t(w) * 3), splat_sq(size_t(w) * 3);
  const double N = double(n) * w;                      // light subpaths
  const double s2 = vs * N / (double(w) * double(w));  // Var S = P² s² / N = vs (value 1)
  for (int p = 0; p < w; ++p) {
    a.counts()[size_t(p)] = n;
    a.rays(size_t(p)) = uint64_t(n * 2);
    for (int c = 0; c < 3; ++c) {
      sums[size_t(p) * 3 + size_t(c)] = to_fixed(n * 0.5 * white[size_t(c)]);
      a.squares(size_t(p))[c] = to_fixed(32 * 0.25);  // 32 batches of mean 0.5
      AdaptiveSampling::Coarse& b32 = a.coarse(size_t(p))[0];
      b32.sum[c] = 8 * 0.5f, b32.sq[c] = 8 * 0.25f;
      // S_p = P Σ X / N = 0.5: Σ X = 0.5 N / P (XYZ), Σ X² = s² (N − 1) + (Σ X)² / N (RGB).
      const double sx = 0.5 * N / w;
      splat[size_t(p) * 3 + size_t(c)] = to_fixed(sx * white[size_t(c)]);
      splat_sq[size_t(p) * 3 + size_t(c)] = to_fixed(s2 * (N - 1) + sx * sx / N);
    }
  }
  a.set_splats(&splat, &splat_sq);
  const int most = a.plan(sums, INFINITY);
  MESSAGE("image error " << a.image_error() << ", pixel 0: error " << a.error(0) << ", light-traced part "
                         << std::sqrt(a.splat_error2(0)) << ", adds " << a.add(0));
  CHECK(a.error(0) == doctest::Approx(std::sqrt(vs)).epsilon(1e-3));
  CHECK(a.image_error() == doctest::Approx(std::sqrt(vs)).epsilon(1e-3));
  REQUIRE(most > 0);
  for (int p = 0; p < w; ++p) CHECK(a.add(size_t(p)) == a.add(0));
  // The growth cap: the pass about doubles the samples (λ_T would want 4×).
  CHECK(a.add(0) >= n);
  CHECK(a.add(0) <= n + AdaptiveSampling::kBatch);
}
