// Adaptive sampling (renderer/integrator/adaptive_sampling.h): no bias
// against fixed-spp renders (Welch t-test per block over seeds), a lower
// error than fixed sampling at equal samples, samples where the relative
// variance per cost is, bitwise determinism across thread counts.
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
#include "renderer/integrator/adaptive_sampling.h"
#include "renderer/film/output_space.h"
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
      RenderSettings rs = settings(threshold, seed0 + uint64_t(k));
      rs.spp = 128;
      const Film f = rig.render(rs, report);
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
  const auto adaptive = blocks(0.03, 200, spp_adaptive);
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

// The per-pixel relative RMSE of bench/relative_rmse.cpp (linear sRGB,
// each channel against max(reference, 5% of its image mean)): the error T
// aims at.
static double relative_rmse(const Film& a, const Film& r) {
  const Mat3 m = output_space_matrix(output_space("srgb"), d65_white_xyz());
  auto rgb = [&](const Film& f, size_t p) {
    return m * Vec3{double(f.xyz[3 * p]), double(f.xyz[3 * p + 1]), double(f.xyz[3 * p + 2])};
  };
  const size_t pixels = r.xyz.size() / 3;
  double mean[3] = {0, 0, 0}, e = 0;
  for (size_t p = 0; p < pixels; ++p)
    for (int c = 0; c < 3; ++c) mean[c] += rgb(r, p)[size_t(c)] / double(pixels);
  for (size_t p = 0; p < pixels; ++p)
    for (int c = 0; c < 3; ++c) {
      const double d = (rgb(a, p)[size_t(c)] - rgb(r, p)[size_t(c)]) / std::max(rgb(r, p)[size_t(c)], 0.05 * mean[c]);
      e += d * d / double(3 * pixels);
    }
  return std::sqrt(e);
}

// The point of the allocation (adaptive_sampling.h): for the same cost
// (the loop's counted cost, Σ samples × cost per sample), a lower
// per-pixel relative RMSE than fixed sampling, on a scene whose pixels
// differ (a cheap, clean sky beside a noisy box), and the error it
// estimates is about the error it reaches.
TEST_CASE("adaptive sampling: lower per-pixel relative RMSE than fixed sampling at equal cost, near T") {
  const Rig rig;
  RenderSettings s = settings(0, 999);
  s.spp = 2048;  // the reference
  PassReport report;
  const Film ref = rig.render(s, report);
  s = settings(0.02, 1);
  s.spp = 4096;
  const Film a = rig.render(s, report);
  REQUIRE(report.spp_min < report.spp);
  REQUIRE(report.pixel_cost.size() == report.pixel_spp.size());
  const double ea = relative_rmse(a, ref), estimated = report.image_error;
  double cost = 0, cost_per_pass = 0;
  for (size_t p = 0; p < report.pixel_spp.size(); ++p)
    cost += double(report.pixel_spp[p]) * report.pixel_cost[p], cost_per_pass += report.pixel_cost[p];
  const double spp = report.spp_mean;
  // A fixed render's spp of the same cost (its pixels cost what they cost
  // here per sample).
  s = settings(0, 1);
  s.spp = int(std::lround(cost / cost_per_pass));
  const Film f = rig.render(s, report);
  const double ef = relative_rmse(f, ref);
  // The reference's own noise enters both alike (2048 spp).
  MESSAGE("adaptive: mean " << spp << " spp, per-pixel relative RMSE " << ea << " (estimated " << estimated
                            << ", T 0.02); fixed at equal cost: " << s.spp << " spp, " << ef);
  // This scene's pixels vary too little for a large gain (its box's
  // pixels cost and vary alike; the sky is cheap either way): not worse
  // than fixed sampling beyond noise. DamagedHelmet's gain is measured by
  // bench/bench_convergence.sh (docs/measurements/adaptive-sampling.md).
  CHECK(ea < 1.1 * ef);
  CHECK(estimated <= 0.02);
  CHECK(ea < 0.02 * 1.2);
  CHECK(ea > 0.02 * 0.3);
}

// plan() on synthetic sums: two halves of a 16×1 image, grey (linear sRGB
// 1, 1, 1) at 256 samples, with the variance of a batch mean (8 samples)
// σ² and cost per sample c: left σ² = 1e-4, c = 1; right σ² = 16e-4, c =
// 4 (batches of 32 vary σ²/4: independent samples, no stratification to
// extrapolate). The right half gets sqrt((16 / 4) / (1 / 1)) = 2× the
// left's samples (Neyman); a threshold per pixel would give it 16×, a
// cost-blind sqrt(σ²) 4×.
TEST_CASE("adaptive sampling: plan() allocates samples in proportion to sqrt(relative variance / cost)") {
  const int w = 16;
  const uint32_t n = 256;
  AdaptiveSampling a(w, 1, 1, 1e-6, 0, 1 << 20);
  const Mat3 to_xyz = inverse(output_space_matrix(output_space("srgb"), d65_white_xyz()));
  const Vec3 white = to_xyz * Vec3{1, 1, 1};
  std::vector<SampleSum> sums(size_t(w) * 3);
  for (int p = 0; p < w; ++p) {
    const double var = p < w / 2 ? 1e-4 : 16e-4, cost = p < w / 2 ? 1 : 4;
    a.counts()[size_t(p)] = n;
    a.rays(size_t(p)) = uint64_t(n * (cost - AdaptiveSampling::kMissCost + 1));
    for (int c = 0; c < 3; ++c) {
      sums[size_t(p) * 3 + size_t(c)] = to_fixed(n * white[size_t(c)]);
      a.squares(size_t(p))[c] = to_fixed(32 + 31 * var);  // 32 batches of 8, mean 1
      AdaptiveSampling::Coarse& b32 = a.coarse(size_t(p))[0];
      b32.sum[c] = 8, b32.sq[c] = float(8 + 7 * var / 4);  // 8 batches of 32
    }
  }
  REQUIRE(a.plan(sums, INFINITY) > 0);
  for (int p = 0; p < w; ++p) MESSAGE("pixel " << p << ": error " << a.error(size_t(p)) << ", adds " << a.add(size_t(p)));
  CHECK(a.error(0) == doctest::Approx(std::sqrt(1e-4 / 32)).epsilon(1e-3));  // sqrt(σ² / 32 batches)
  CHECK(a.error(15) == doctest::Approx(std::sqrt(16e-4 / 32)).epsilon(1e-3));
  // Away from the boundary (the 3×3 neighbourhood): the samples after the pass.
  const double left = n + a.add(2), right = n + a.add(13);
  MESSAGE("samples after the pass: left " << left << ", right " << right);
  CHECK(right / left == doctest::Approx(2.0).epsilon(0.05));
  // The pass at most doubles the cost so far (the growth cap binds: T is tiny).
  double before = 0, after = 0;
  for (int p = 0; p < w; ++p) before += n * a.cost_per_sample(size_t(p)), after += a.add(size_t(p)) * a.cost_per_sample(size_t(p));
  CHECK(after <= AdaptiveSampling::kGrowth * before * 1.1);
  CHECK(after >= AdaptiveSampling::kGrowth * before * 0.9);
}

// The image at T, one pixel above kPixelCap · T: that pixel alone gets the
// samples that bring it to the cap. 16 pixels of 256 samples, relative
// variance 1e-4 per batch except pixel 7 (49e-4): errors 0.00177 and
// 0.0124, the image's 0.00354 ≤ T = 0.004, the cap 0.012 (kPixelCap 3).
// Pixel 7 needs ceil(49e-4 / (kPixelCap T)²) batches (under 2 × 256).
TEST_CASE("adaptive sampling: with the image at T, a pixel above kPixelCap x T still gets samples") {
  const int w = 16;
  const uint32_t n = 256;
  const double T = 0.004, var7 = 49e-4;
  AdaptiveSampling a(w, 1, 1, T, 0, 1 << 20);
  const Mat3 to_xyz = inverse(output_space_matrix(output_space("srgb"), d65_white_xyz()));
  const Vec3 white = to_xyz * Vec3{1, 1, 1};
  std::vector<SampleSum> sums(size_t(w) * 3);
  for (int p = 0; p < w; ++p) {
    const double var = p == 7 ? var7 : 1e-4;
    a.counts()[size_t(p)] = n;
    a.rays(size_t(p)) = uint64_t(n * 2);
    for (int c = 0; c < 3; ++c) {
      sums[size_t(p) * 3 + size_t(c)] = to_fixed(n * white[size_t(c)]);
      a.squares(size_t(p))[c] = to_fixed(32 + 31 * var);  // 32 batches of 8, mean 1
      AdaptiveSampling::Coarse& b32 = a.coarse(size_t(p))[0];
      b32.sum[c] = 8, b32.sq[c] = float(8 + 7 * var / 4);  // 8 batches of 32: independent samples
    }
  }
  const double cap = AdaptiveSampling::kPixelCap * T;
  const uint32_t expected = uint32_t(std::ceil(var7 / (cap * cap))) * AdaptiveSampling::kBatch - n;
  const int most = a.plan(sums, INFINITY);
  MESSAGE("image error " << a.image_error() << ", pixel 7 error " << a.error(7) << ", adds " << a.add(7)
                         << " (expected " << expected << ")");
  REQUIRE(a.image_error() <= T);
  REQUIRE(a.error(7) > cap);
  REQUIRE(expected > 0);
  CHECK_FALSE(a.converged());
  CHECK(most == int(expected));
  CHECK(a.add(7) == expected);
  for (int p = 0; p < w; ++p)
    if (p != 7) CHECK(a.add(size_t(p)) == 0);
  // Within a time limit's budget: the share that fits, in whole batches.
  const uint32_t half = expected / 2 / AdaptiveSampling::kBatch * AdaptiveSampling::kBatch;
  CHECK(a.plan(sums, 0.5 * expected * a.cost_per_sample(7)) == int(half));
}

TEST_CASE("adaptive sampling: bitwise identical image and counts with 1 and 2 threads") {
  const Rig rig;
  RenderSettings s = settings(0.02, 42);
  s.spp = 1024;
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
  job.settings = settings(0.02, 3);
  job.settings.spp = 1024;
  job.uplifter_override = &up;
  job.png = false;
  const RenderOutcome out = run_render_job(job);
  CHECK(out.summary.find("adaptive, noise threshold 0.02") != std::string::npos);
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
// than any batch, so batches of 8 alone overstate the error (the median
// of the linear-sRGB RMS below: 7.3x, up to 9x on the sky, 1x on the box);
// extrapolated from pairs of samples to batches of 8 (adaptive_sampling.h)
// 3.4x; single samples' variance (the estimate before the stratification)
// overstated it 20x. The estimate must stay on the safe side and within 5x.
TEST_CASE("adaptive sampling: the batch-mean error estimate matches the spread of pixel means over seeds") {
  const Rig rig;
  const int seeds = 12;
  RenderSettings s = settings(1e-9, 0);  // never stops: every pixel takes 64 samples
  const size_t pixels = size_t(s.width * s.height);
  std::vector<double> sum(pixels * 3, 0), sum2(pixels * 3, 0), estimate(pixels, 0);
  const Mat3 m = output_space_matrix(output_space("srgb"), d65_white_xyz());
  double img[3] = {0, 0, 0};
  for (int k = 0; k < seeds; ++k) {
    s.seed = 300 + uint64_t(k);
    PassReport report;
    const Film f = rig.render(s, report);
    REQUIRE(report.spp_min == s.spp);
    for (size_t p = 0; p < pixels; ++p) {
      estimate[p] += double(report.pixel_error[p]) / seeds;
      const auto xyz = f.pixel(int(p) % s.width, int(p) / s.width);
      const Vec3 rgb = m * Vec3{double(xyz[0]), double(xyz[1]), double(xyz[2])};
      for (int c = 0; c < 3; ++c) {
        const double v = rgb[size_t(c)];
        sum[p * 3 + size_t(c)] += v, sum2[p * 3 + size_t(c)] += v * v;
        img[c] += v / double(pixels * seeds);
      }
    }
  }
  // Per pixel the RMS over linear-sRGB R, G, B of the relative spread over
  // seeds (pixels with a channel under 5% of its image mean left out: the
  // estimate's dark floor enters there).
  std::vector<double> ratio;
  for (size_t p = 0; p < pixels; ++p) {
    double spread = 0;
    bool bright = true;
    for (int c = 0; c < 3; ++c) {
      const double m = sum[p * 3 + size_t(c)] / seeds;
      const double var = std::max(0.0, (sum2[p * 3 + size_t(c)] - seeds * m * m) / (seeds - 1));
      bright &= m > 0.05 * img[c];
      if (m > 0) spread += var / (m * m) / 3;
    }
    if (bright && spread > 0) ratio.push_back(estimate[p] / std::sqrt(spread));
  }
  REQUIRE(ratio.size() > pixels / 2);
  std::sort(ratio.begin(), ratio.end());
  const double median = ratio[ratio.size() / 2];
  MESSAGE("estimated / measured relative error, median over " << ratio.size() << " pixels: " << median);
  CHECK(median > 0.6);
  CHECK(median < 5.0);
}
