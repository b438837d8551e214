// Adaptive sampling (renderer/integrator/adaptive_sampling.h): no bias
// against fixed-spp renders (Welch t-test per block over seeds), pixels
// that reached the threshold took fewer samples than those that did not,
// and bitwise determinism across thread counts.
#include <doctest/doctest.h>

#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfFrameBuffer.h>
#include <ImfStringAttribute.h>

#include <algorithm>
#include <cstring>

#include "common/error.h"
#include "renderer/job/render_job.h"

#include "renderer/gltf/loader.h"
#include "renderer/integrator/path_integrator.h"
#include "renderer/integrator/render_loop.h"
#include "renderer/lights/light_set.h"
#include "renderer/scene/camera.h"
#include "renderer/scene/ray_tracer.h"
#include "renderer/shading/material.h"
#include "test_support.h"
#include "uplift/illuminant.h"

using namespace prism;
using namespace prism::render;

namespace {

// A textured box in a uniform environment: smooth sky pixels beside noisy
// lit and shadowed faces.
struct Rig {
  Scene scene;
  test::SmoothUplifter up;
  Illuminant il = illuminant("D65");
  EmissionSpectrum emission{il};
  std::unique_ptr<RayTracer> tracer;
  std::unique_ptr<LightSet> lights;
  std::unique_ptr<PathIntegrator> integrator;
  Rig() {
    scene = load_gltf(std::string(PRISM_SOURCE_DIR) + "/tests/data/models/BoxTextured-glTF/BoxTextured.gltf");
    tracer = std::make_unique<RayTracer>(scene);
    const SpectralContext ctx{&up, &emission};
    lights = std::make_unique<LightSet>(scene, ctx, true, 1.0f);
    integrator = std::make_unique<PathIntegrator>(scene, *tracer, *lights, ctx, 4);
  }
  Film render(RenderSettings s, PassReport& report) const {
    const Camera cam(frame_bounds(scene.bounds, float(s.width) / float(s.height)), s.width, s.height);
    RenderStats stats;
    return std::move(render_passes(integrator->multi(), cam, s, PassControl{}, stats, report)[0]);
  }
};

RenderSettings settings(double threshold, uint64_t seed) {
  RenderSettings s;
  s.width = 24, s.height = 16, s.spp = 64, s.seed = seed, s.max_depth = 4;
  s.noise_threshold = threshold;
  s.min_spp = 8;
  return s;
}

}  // namespace

TEST_CASE("adaptive sampling: no bias against fixed-spp renders (Welch t per 4x4 block over 8 seeds)") {
  const Rig rig;
  const int seeds = 8, bw = 4;
  const int bx = 24 / bw, by = 16 / bw;
  // Per block and seed: mean X, Y, Z of the block.
  auto blocks = [&](double threshold, uint64_t seed0, double& mean_spp) {
    std::vector<std::vector<double>> v(size_t(bx * by * 3));
    mean_spp = 0;
    for (int k = 0; k < seeds; ++k) {
      PassReport report;
      const Film f = rig.render(settings(threshold, seed0 + uint64_t(k)), report);
      mean_spp += (threshold > 0 ? report.spp_mean : report.spp) / seeds;
      for (int b = 0; b < bx * by; ++b)
        for (int c = 0; c < 3; ++c) {
          double m = 0;
          for (int y = 0; y < bw; ++y)
            for (int x = 0; x < bw; ++x) m += f.pixel((b % bx) * bw + x, (b / bx) * bw + y)[c] / (bw * bw);
          v[size_t(b * 3 + c)].push_back(m);
        }
    }
    return v;
  };
  double spp_fixed = 0, spp_adaptive = 0;
  const auto fixed = blocks(0, 100, spp_fixed);
  const auto adaptive = blocks(0.05, 200, spp_adaptive);
  MESSAGE("mean spp: fixed " << spp_fixed << ", adaptive " << spp_adaptive);
  CHECK(spp_adaptive < 0.8 * spp_fixed);  // the threshold does stop pixels
  double worst = 0;
  for (size_t i = 0; i < fixed.size(); ++i) {
    auto stats = [&](const std::vector<double>& x, double& mean, double& var) {
      mean = 0, var = 0;
      for (double a : x) mean += a / double(x.size());
      for (double a : x) var += (a - mean) * (a - mean) / double(x.size() - 1);
    };
    double ma, va, mb, vb;
    stats(fixed[i], ma, va);
    stats(adaptive[i], mb, vb);
    const double se = std::sqrt(va / seeds + vb / seeds);
    const double t = se > 0 ? (mb - ma) / se : (mb == ma ? 0 : INFINITY);
    worst = std::max(worst, std::abs(t));
    INFO("block " << i / 3 << " channel " << i % 3 << ": fixed " << ma << ", adaptive " << mb << ", t " << t);
    CHECK(std::abs(t) < 5.0);  // Welch t, ~14 dof: p ~ 2e-4 per block and channel
  }
  MESSAGE("largest |t| over " << fixed.size() << " block channels: " << worst);
}

TEST_CASE("adaptive sampling: pixels that reached the threshold took fewer samples than those that did not") {
  const Rig rig;
  PassReport report;
  const RenderSettings s = settings(0.05, 1);
  rig.render(s, report);
  REQUIRE(report.pixel_spp.size() == size_t(s.width * s.height));
  REQUIRE(report.pixel_error.size() == report.pixel_spp.size());
  double below_spp = 0, above_spp = 0;
  int below = 0, above = 0;
  for (size_t p = 0; p < report.pixel_spp.size(); ++p) {
    const uint32_t n = report.pixel_spp[p];
    CHECK(n >= uint32_t(s.min_spp));
    CHECK(n <= uint32_t(s.spp));
    if (n < uint32_t(s.spp)) {
      // Stopped: its whole 3x3 neighbourhood is below T.
      const int x = int(p) % s.width, y = int(p) / s.width;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (x + dx >= 0 && y + dy >= 0 && x + dx < s.width && y + dy < s.height)
            CHECK(report.pixel_error[size_t((y + dy) * s.width + x + dx)] < s.noise_threshold);
    }
    if (report.pixel_error[p] < s.noise_threshold) below_spp += n, ++below;
    else {
      CHECK(n == uint32_t(s.spp));  // not converged: sampled to the maximum
      above_spp += n, ++above;
    }
  }
  REQUIRE(below > 0);
  REQUIRE(above > 0);
  MESSAGE(below << " pixels below the threshold took " << below_spp / below << " spp on average, " << above
                << " above it " << above_spp / above);
  CHECK(below_spp / below < above_spp / above);
  CHECK(report.spp_min < s.spp);
  CHECK(report.spp == s.spp);
}

TEST_CASE("adaptive sampling: bitwise identical image and counts with 1 and 2 threads") {
  const Rig rig;
  RenderSettings s = settings(0.05, 42);
  PassReport r1, r2;
  s.threads = 1;
  const Film a = rig.render(s, r1);
  s.threads = 2;
  const Film b = rig.render(s, r2);
  CHECK(std::memcmp(a.xyz.data(), b.xyz.data(), a.xyz.size() * sizeof(float)) == 0);
  CHECK(r1.pixel_spp == r2.pixel_spp);
  CHECK(r1.spp_min < s.spp);
}

TEST_CASE("adaptive sampling: the EXR holds each pixel's spp (layer spp, mean/min/max in the header); splits are refused") {
  test::TempDir dir("adaptive_exr");
  test::SmoothUplifter up;
  RenderJob job;
  job.scene_path = std::string(PRISM_SOURCE_DIR) + "/tests/data/models/BoxTextured-glTF/BoxTextured.gltf";
  job.output = (dir.path / "a.exr").string();
  job.settings = settings(0.05, 3);
  job.uplifter_override = &up;
  job.png = false;
  const RenderOutcome out = run_render_job(job);
  CHECK(out.summary.find("adaptive, noise threshold 0.05") != std::string::npos);
  REQUIRE(out.pixel_spp.size() == size_t(24 * 16));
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
  CHECK(std::stod(text("prism:spp_mean")) == doctest::Approx(double(total) / 384).epsilon(1e-5));
  CHECK(std::stoi(text("prism:spp_min")) == int(least));
  CHECK(std::stoi(text("prism:spp_max")) == int(most));
  CHECK(least < most);
  std::vector<float> spp(24 * 16);
  Imf::FrameBuffer fb;
  fb.insert("spp", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(spp.data()), sizeof(float), sizeof(float) * 24));
  file.setFrameBuffer(fb);
  file.readPixels(0, 15);
  for (size_t p = 0; p < spp.size(); ++p) CHECK(spp[p] == float(out.pixel_spp[p]));
  // A part of a split cannot decide (it lacks the other parts' samples).
  job.sample_begin = 0, job.sample_end = 32;
  job.output = (dir.path / "part.exr").string();
  CHECK_THROWS_WITH_AS(run_render_job(job), doctest::Contains("--samples: adaptive sampling"), Error);
}

// The batch-mean error estimate (adaptive_sampling.h) against the real
// spread of pixel means over seeds. With the hero wavelength stratified
// over a pixel's samples the whole 64-sample set is stratified more finely
// than any batch, so batch means still overstate the error (measured: a
// median of 5.8x here); single samples' variance (kBatch 1, the estimate
// before the stratification) overstates it 20x. The estimate must stay on
// the safe side and within 8x.
TEST_CASE("adaptive sampling: the batch-mean error estimate matches the spread of pixel means over seeds") {
  const Rig rig;
  const int seeds = 12;
  RenderSettings s = settings(1e-9, 0);  // never stops: every pixel takes 64 samples
  const size_t pixels = size_t(s.width * s.height);
  std::vector<double> sum(pixels * 3, 0), sum2(pixels * 3, 0), estimate(pixels, 0);
  for (int k = 0; k < seeds; ++k) {
    s.seed = 300 + uint64_t(k);
    PassReport report;
    const Film f = rig.render(s, report);
    REQUIRE(report.spp_min == s.spp);
    for (size_t p = 0; p < pixels; ++p) {
      estimate[p] += double(report.pixel_error[p]) / seeds;
      for (int c = 0; c < 3; ++c) {
        const double v = f.pixel(int(p) % s.width, int(p) / s.width)[c];
        sum[p * 3 + size_t(c)] += v, sum2[p * 3 + size_t(c)] += v * v;
      }
    }
  }
  // Per pixel the largest relative spread of X, Y, Z over seeds (the image
  // is bright everywhere: the dark floor of the estimate does not enter).
  std::vector<double> ratio;
  for (size_t p = 0; p < pixels; ++p) {
    double spread = 0;
    for (int c = 0; c < 3; ++c) {
      const double m = sum[p * 3 + size_t(c)] / seeds;
      const double var = std::max(0.0, (sum2[p * 3 + size_t(c)] - seeds * m * m) / (seeds - 1));
      if (m > 0) spread = std::max(spread, std::sqrt(var) / m);
    }
    if (spread > 0) ratio.push_back(estimate[p] / spread);
  }
  REQUIRE(ratio.size() > pixels / 2);
  std::sort(ratio.begin(), ratio.end());
  const double median = ratio[ratio.size() / 2];
  MESSAGE("estimated / measured relative error, median over " << ratio.size() << " pixels: " << median);
  CHECK(median > 0.6);
  CHECK(median < 8.0);
}
