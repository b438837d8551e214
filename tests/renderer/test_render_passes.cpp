// Renders in passes (issue 14): --time-limit stops within one pass of its
// budget and records the spp, the same passes give the same image, a
// checkpointed EXR is always readable, a stop request writes what is done;
// the preview's auto-exposure and tone curves.
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfRgbaFile.h>
#include <doctest/doctest.h>

#include <atomic>
#include <csignal>
#include <thread>

#include "renderer/job/interrupt.h"
#include "renderer/integrator/pass_schedule.h"
#include "renderer/job/render_job.h"
#include "renderer/integrator/render_loop.h"
#include "renderer/film/tonemap.h"
#include "test_support.h"
#include "common/error.h"

using namespace prism;
using namespace prism::render;

namespace {

const std::string kGrey =
    R"({"pbrMetallicRoughness":{"baseColorFactor":[0.6,0.5,0.4,1],"metallicFactor":0,"roughnessFactor":0.5}})";

RenderJob small_job(const test::TempDir& dir, const test::SmoothUplifter& up) {
  RenderJob job;
  job.scene_path = dir.write("sphere.gltf", test::gltf_json(test::uv_sphere(1, 48, 24), kGrey));
  job.output = (dir.path / "out.exr").string();
  job.settings.width = 48, job.settings.height = 32;
  job.settings.max_depth = 3;
  job.settings.threads = 2;
  job.uplifter_override = &up;
  return job;
}

int exr_spp(const std::string& path) {
  Imf::InputFile f(path.c_str());
  const auto* a = f.header().findTypedAttribute<Imf::IntAttribute>("prism:spp");
  return a ? a->value() : -1;
}

}  // namespace

TEST_CASE("--time-limit renders whole passes within one pass of the budget; same samples, same image") {
  test::TempDir dir("timelimit");
  test::SmoothUplifter up;
  RenderJob job = small_job(dir, up);
  job.settings.spp = 1 << 20;
  job.time_limit = 0.5;
  const RenderOutcome out = run_render_job(job);
  REQUIRE(out.spp >= 2 * PassSchedule::kPassSamples);
  INFO("seconds " << out.stats.seconds << " spp " << out.spp << " last pass " << out.last_pass_seconds);
  // The last pass was sized to fit the budget at the previous pass's rate:
  // the render ends within that pass's own duration of the budget (a host
  // stall during it lengthens it, not the overshoot the loop allowed).
  REQUIRE(out.last_pass_seconds > 0);
  CHECK(out.stats.seconds <= job.time_limit + out.last_pass_seconds + 0.01);
  // It stopped because not one more sample fitted, not earlier: the budget
  // left was under one sample's time (the mean time per sample, with room
  // for the rate moving between passes).
  const double per_sample = out.stats.seconds / out.spp;
  CHECK(out.stats.seconds >= job.time_limit - 4 * per_sample - 0.01);
  CHECK(exr_spp(job.output) == out.spp);
  CHECK(out.summary.find("(time limit)") != std::string::npos);
  // The same number of samples without a budget (other passes, 1 thread):
  // bitwise the same.
  RenderJob again = small_job(dir, up);
  again.settings.spp = out.spp;
  again.settings.threads = 1;
  again.output = (dir.path / "again.exr").string();
  const RenderOutcome b = run_render_job(again);
  REQUIRE(b.film.xyz.size() == out.film.xyz.size());
  CHECK(std::memcmp(b.film.xyz.data(), out.film.xyz.data(), b.film.xyz.size() * sizeof(float)) == 0);
}

TEST_CASE("pass schedule: passes of kPassSamples; a time budget filled to the sample") {
  using S = PassSchedule;
  S::State st;
  st.remaining = 1000;
  CHECK(S::next(st) == S::kPassSamples);  // the first pass: no rate known, no budget applied
  st.budget_left = 0;
  CHECK(S::next(st) == S::kPassSamples);
  st.budget_left = INFINITY;
  st.remaining = 3;
  CHECK(S::next(st) == 3);
  st.remaining = 1000;
  st.seconds_per_sample = 0.01;
  CHECK(S::next(st) == S::kPassSamples);
  // The budget: as many samples as fit, down to one; none when not one fits.
  st.budget_left = 0.055;
  CHECK(S::next(st) == 5);
  st.budget_left = 1.0;
  CHECK(S::next(st) == S::kPassSamples);
  st.budget_left = 0.009;
  CHECK(S::next(st) == 0);
  st.budget_left = -1;
  CHECK(S::next(st) == 0);
  // Never past the samples asked for.
  st.budget_left = INFINITY;
  st.remaining = 7;
  CHECK(S::next(st) == 7);
  st.remaining = 0;
  CHECK(S::next(st) == 0);
}

TEST_CASE("checkpoints rewrite a readable EXR while rendering; a stop request writes what is done") {
  test::TempDir dir("checkpoint");
  test::SmoothUplifter up;
  RenderJob job = small_job(dir, up);
  job.settings.spp = 1 << 20;
  job.time_limit = 20;  // the stop request ends it
  job.checkpoint = 0.02;
  job.handle_signals = true;
  std::atomic<bool> done{false};
  std::atomic<int> reads{0}, failures{0};
  std::thread reader([&] {
    bool seen = false;
    while (!done) {
      std::error_code ec;
      if (std::filesystem::exists(job.output, ec)) {
        seen = true;
        try {
          Imf::RgbaInputFile f(job.output.c_str());
          const Imath::Box2i dw = f.dataWindow();
          std::vector<Imf::Rgba> px(size_t(dw.max.x + 1) * size_t(dw.max.y + 1));
          f.setFrameBuffer(px.data(), 1, size_t(dw.max.x + 1));
          f.readPixels(dw.min.y, dw.max.y);
          if (exr_spp(job.output) < 1) ++failures;
          if (++reads == 20) InterruptHandler::raise_for_test(SIGINT);
        } catch (...) {
          ++failures;
        }
      } else if (seen) {
        ++failures;  // the file vanished between checkpoints
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  std::string message;
  try {
    run_render_job(job);
  } catch (const Error& e) {
    message = e.what();
  }
  done = true;
  reader.join();
  InterruptHandler::clear();
  INFO(message);
  CHECK(reads >= 20);
  CHECK(failures == 0);
  REQUIRE(message.rfind("interrupted by SIGINT after ", 0) == 0);
  const int spp = std::atoi(message.c_str() + std::strlen("interrupted by SIGINT after "));
  CHECK(spp >= 1);
  CHECK(exr_spp(job.output) == spp);
  CHECK(message.find(job.output) != std::string::npos);
}

TEST_CASE("preview: auto-exposure puts the log-average on the key; --exposure adds stops; tone curves") {
  const std::vector<float> flat(30, 7.0f);  // Y = 7 everywhere
  PreviewSettings s;
  CHECK(preview_scale(flat, s) * 7.0f == doctest::Approx(kAutoExposureKey).epsilon(1e-4));
  s.exposure = 2;
  CHECK(preview_scale(flat, s) * 7.0f == doctest::Approx(4 * kAutoExposureKey).epsilon(1e-4));
  s.auto_exposure = false;
  CHECK(preview_scale(flat, s) == doctest::Approx(4.0f));
  s.exposure = 0;
  s.curve = ToneCurve::Aces;
  std::vector<float> ramp;
  for (int i = 0; i < 300; ++i) ramp.push_back(std::pow(10.0f, float(i) / 50 - 3));
  const std::vector<float> out = tonemap_preview(ramp, s);
  for (size_t i = 1; i < out.size(); ++i) {
    REQUIRE(out[i] >= out[i - 1]);
    REQUIRE(out[i] <= 1.0f);
  }
  CHECK(out.back() > 0.95f);
  s.curve = ToneCurve::Clip;
  CHECK(tonemap_preview({2.0f, 0.5f, -1.0f}, s) == std::vector<float>{1.0f, 0.5f, 0.0f});
  CHECK_THROWS_AS(parse_tone_curve("filmic"), Error);
}
