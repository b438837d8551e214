// Sample ranges and sequences (issue 16): a partial EXR holds its sums
// exactly in as few words as they need; merging parts equals the whole
// render bit for bit; a sequence loaded once renders every frame as a
// render of that frame alone does.
#include <ImfChannelList.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <doctest/doctest.h>

#include <cstring>

#include "renderer/film/partial_exr.h"
#include "renderer/job/render_job.h"
#include "test_support.h"
#include "common/error.h"

using namespace prism;
using namespace prism::render;

namespace {

SampleSum pow2(int k) { return SampleSum(1) << k; }

PartialHeader header_for(const SampleSums& s, int first, int end, int spp) {
  PartialHeader h;
  h.seed = 7, h.first = first, h.end = end, h.spp = spp;
  h.width = s.width, h.height = s.height;
  h.scene_hash = "0123456789abcdef";
  h.options = "a=1;";
  h.options_hash = hex64(hash_bytes(h.options.data(), h.options.size()));
  return h;
}

int words_of(const std::string& path, char component) {
  Imf::InputFile f(path.c_str());
  int n = 0;
  for (auto it = f.header().channels().begin(); it != f.header().channels().end(); ++it)
    n += std::string(it.name()).rfind(std::string("sum.") + component + ".", 0) == 0;
  return n;
}

const std::string kGrey =
    R"({"pbrMetallicRoughness":{"baseColorFactor":[0.6,0.5,0.4,1],"metallicFactor":0,"roughnessFactor":0.5}})";

bool same_bits(const Film& a, const Film& b) {
  return a.xyz.size() == b.xyz.size() && std::memcmp(a.xyz.data(), b.xyz.data(), a.xyz.size() * sizeof(float)) == 0;
}

}  // namespace

TEST_CASE("a partial EXR stores every sum exactly, in as many 32-bit words as the largest needs") {
  CHECK(sum_words(0) == 1);
  CHECK(sum_words(pow2(31) - 1) == 1);
  CHECK(sum_words(-pow2(31)) == 1);
  CHECK(sum_words(pow2(31)) == 2);
  CHECK(sum_words(-pow2(63)) == 2);
  CHECK(sum_words(pow2(63)) == 3);
  CHECK(sum_words(pow2(100)) == 4);
  test::TempDir dir("partial");
  SampleSums s(5, 3);
  const SampleSum x[] = {0, 1, -1, pow2(31) - 1, -pow2(31), pow2(40) + 12345, -pow2(63), pow2(100) + 3, -pow2(116),
                         pow2(64) - 1, 42, -42, pow2(95), 7, -pow2(80)};
  for (size_t i = 0; i < 15; ++i) {
    s.xyz[3 * i] = x[i];                       // X needs 4 words
    s.xyz[3 * i + 1] = SampleSum(int(i) - 7);  // Y one
    s.xyz[3 * i + 2] = x[i] >> 60;             // Z two (-2^56 ... 2^40)
  }
  const std::string path = (dir.path / "p.exr").string();
  PartialHeader hd = header_for(s, 0, 4, 4);
  hd.build = build_arch();
  write_partial_exr(path, hd, s);
  CHECK(words_of(path, 'X') == 4);
  CHECK(words_of(path, 'Y') == 1);
  CHECK(words_of(path, 'Z') == 2);
  const Partial back = read_partial_exr(path);
  CHECK(back.header.first == 0);
  CHECK(back.header.end == 4);
  CHECK(back.header.options == "a=1;");
  CHECK(back.header.build == build_arch());
  CHECK(!back.header.build.empty());
  REQUIRE(back.sums.xyz.size() == s.xyz.size());
  for (size_t i = 0; i < s.xyz.size(); ++i) CHECK((back.sums.xyz[i] == s.xyz[i]));

  // A sum beyond what any render can hold (2^117) is refused, not added.
  SampleSums bad(2, 1);
  bad.xyz[0] = pow2(120);
  const std::string bad_path = (dir.path / "bad.exr").string();
  write_partial_exr(bad_path, header_for(bad, 0, 1, 1), bad);
  CHECK_THROWS_WITH_AS(read_partial_exr(bad_path), doctest::Contains("out of range"), prism::Error);
}

TEST_CASE("merging parts adds their sums in integers and divides once by the spp") {
  test::TempDir dir("merge");
  SampleSums a(300, 7), b(300, 7);  // several bands of rows, two threads
  for (size_t i = 0; i < a.xyz.size(); ++i) {
    a.xyz[i] = to_fixed(0.1 * double(i % 97)) + SampleSum(i);
    b.xyz[i] = to_fixed(-0.03 * double(i % 13)) - pow2(int(i % 70));
  }
  const std::string pa = (dir.path / "a.exr").string(), pb = (dir.path / "b.exr").string();
  write_partial_exr(pa, header_for(a, 0, 2, 5), a);
  write_partial_exr(pb, header_for(b, 2, 5, 5), b);
  for (int threads : {1, 2, 3}) {
    const Film film = merge_partials({pb, pa}, threads);
    REQUIRE(film.xyz.size() == a.xyz.size());
    size_t wrong = 0;
    for (size_t i = 0; i < a.xyz.size(); ++i)
      wrong += film.xyz[i] != float(from_fixed(a.xyz[i] + b.xyz[i]) / 5.0);
    CHECK(wrong == 0);
  }
  // A part written without the build attribute (before it was recorded)
  // reads as unknown.
  CHECK(read_partial_header(pa).build.empty());
  SampleSums other(10, 7);
  const std::string po = (dir.path / "o.exr").string();
  write_partial_exr(po, header_for(other, 2, 5, 5), other);
  CHECK_THROWS_WITH_AS(merge_partials({pa, po}, 2), doctest::Contains("o.exr: 10x7 pixels"), prism::Error);
}

TEST_CASE("a render split into sample ranges merges to the whole render bit for bit") {
  test::TempDir dir("split");
  test::SmoothUplifter up;
  RenderJob job;
  job.scene_path = dir.write("sphere.gltf", test::gltf_json(test::uv_sphere(1, 32, 16), kGrey));
  job.settings.width = 40, job.settings.height = 24;
  job.settings.spp = 11;
  job.settings.max_depth = 3;
  job.settings.threads = 2;
  job.uplifter_override = &up;
  job.png = false;
  job.output = (dir.path / "whole.exr").string();
  const RenderOutcome whole = run_render_job(job);
  std::vector<std::string> parts;
  for (auto [a, b] : {std::pair{0, 3}, {3, 4}, {4, 11}}) {
    RenderJob part = job;
    part.sample_begin = a, part.sample_end = b;
    part.settings.threads = 1 + (a % 2);
    part.output = (dir.path / ("part" + std::to_string(a) + ".exr")).string();
    run_render_job(part);
    parts.push_back(part.output);
  }
  CHECK(same_bits(merge_partials(parts, 2), whole.film));
  // A missing range gives another image (the check above can fail).
  CHECK_FALSE(same_bits(merge_partials({parts[0], parts[2]}, 2), whole.film));
}

TEST_CASE("a sequence is loaded once and each frame equals a render of that frame alone") {
  test::SmoothUplifter up;
  test::TempDir dir("sequence");
  RenderJob job;
  job.scene_path = std::string(PRISM_SOURCE_DIR) + "/tests/data/gltf-conformance/animation_node.gltf";
  job.settings.width = 32, job.settings.height = 32;
  job.settings.spp = 4;
  job.settings.threads = 2;
  job.uplifter_override = &up;
  job.png = false;
  std::vector<FrameRequest> frames;
  for (double t : {0.0, 0.3, 0.8}) frames.push_back({t, (dir.path / ("f" + std::to_string(frames.size()) + ".exr")).string()});
  std::vector<Film> films;
  run_render_sequence(job, frames, [&](size_t i, const RenderOutcome& out) {
    CHECK(i == films.size());
    films.push_back(out.film);
  });
  REQUIRE(films.size() == 3);
  for (size_t i = 0; i < frames.size(); ++i) {
    RenderJob one = job;
    one.frame_time = frames[i].time;
    one.output = (dir.path / "one.exr").string();
    CHECK(same_bits(run_render_job(one).film, films[i]));
    CHECK(std::filesystem::exists(frames[i].output));
  }
  // The animation moves the quad: frames differ.
  CHECK_FALSE(same_bits(films[0], films[2]));
}
