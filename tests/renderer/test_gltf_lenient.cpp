// Issue 33, "a loader that refuses only what it must read": valid files an
// over-strict reader refuses load as their strict twins do, and the invalid
// neighbours still fail with one line (tests/cli/hostile/cases.txt).
#include <doctest/doctest.h>

#include <cstring>

#include "common/error.h"
#include "renderer/gltf/loader.h"
#include "renderer/gltf/uris.h"

using namespace prism;
using namespace prism::render;

namespace {
const std::string kCorpus = std::string(PRISM_SOURCE_DIR) + "/tests/data/gltf-conformance/";
const std::string kHostile = std::string(PRISM_SOURCE_DIR) + "/tests/cli/hostile/gltf/";

bool has_warning(const Scene& s, const std::string& text) {
  for (const std::string& w : s.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}
}  // namespace

TEST_CASE("data URIs: percent-encoded (no ;base64) and base64 give the same bytes") {
  const std::string bytes = std::string("\x00\x01 A%z\xff,;", 9);
  const gltf::DataUri b = gltf::decode_data_uri("data:application/octet-stream;base64,AAEgQSV6/yw7", "t");
  const gltf::DataUri p = gltf::decode_data_uri("data:application/octet-stream,%00%01%20A%25z%FF,;", "t");
  CHECK(b.media_type == "application/octet-stream");
  CHECK(p.media_type == "application/octet-stream");
  REQUIRE(b.bytes.size() == bytes.size());
  CHECK(p.bytes == b.bytes);
  CHECK(gltf::data_uri_size("data:application/octet-stream,%00%01%20A%25z%FF,;", "t") == bytes.size());
  CHECK(std::memcmp(p.bytes.data(), bytes.data(), bytes.size()) == 0);
  // the invalid neighbours: a '%' without two hex digits
  for (const char* bad : {"data:application/octet-stream,ab%4", "data:application/octet-stream,%G0", "data:a/b,%"})
    CHECK_THROWS_AS(gltf::decode_data_uri(bad, "t"), Error);
}

TEST_CASE("integers written as N.0 load as the integers they are") {
  const Scene s = load_gltf(kCorpus + "integers_as_floats.gltf", {});
  REQUIRE(s.meshes.size() == 1);
  REQUIRE(s.meshes[0].primitives.size() == 1);
  CHECK(s.meshes[0].primitives[0].indices == std::vector<uint32_t>{0, 1, 2, 0, 2, 3});
  CHECK(s.images.size() == 1);
  CHECK(s.instances.size() == 1);
  // 1.5 is no index: one line naming the place and the value
  try {
    load_gltf(kHostile + "index_not_integer.gltf", {});
    FAIL("a fractional index loaded");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).find("mesh 0 primitive 0: indices 1.5 is not an integer") != std::string::npos);
  }
}

TEST_CASE("animation keys: an input without bufferView holds its last key; going back skips the animation") {
  const Scene z = load_gltf(kCorpus + "animation_input_no_buffer_view.gltf", {});
  REQUIRE(z.animations.size() == 1);
  REQUIRE(z.animations[0].channels.size() == 1);
  const AnimationChannel& ch = z.animations[0].channels[0];
  CHECK(ch.times == std::vector<float>{0.0f});
  REQUIRE(ch.values.size() == 4);
  CHECK(ch.values[2] == doctest::Approx(std::sin(M_PI / 4)));  // the last key: 90 degrees about z
  CHECK(ch.values[3] == doctest::Approx(std::cos(M_PI / 4)));

  const Scene s = load_gltf(kHostile + "animation_times_not_increasing.gltf", {});
  REQUIRE(s.animations.size() == 2);  // both kept, so names and indices still resolve
  CHECK(s.animations[0].name == "backwards");
  CHECK(s.animations[0].channels.empty());
  CHECK(s.animations[1].channels.size() == 1);
  CHECK(has_warning(s, "animation 0 sampler 0: input key 2 is not a finite time after the previous one; animation 0 skipped"));
}
