// glTF loading: the sample models, and hostile files that must each fail
// with their own one-line error.
#include <doctest/doctest.h>

#include <regex>

#include "renderer/gltf/loader.h"
#include "test_support.h"
#include "common/error.h"

using namespace prism;
using namespace prism::render;

namespace {

const std::string kModels = std::string(PRISM_SOURCE_DIR) + "/tests/data/models/";

std::string load_error(const std::string& path, LoadOptions opt = {}) {
  try {
    load_gltf(path, opt);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

void check_same_scene(const Scene& a, const Scene& b) {
  REQUIRE(a.meshes.size() == b.meshes.size());
  REQUIRE(a.instances.size() == b.instances.size());
  REQUIRE(a.images.size() == b.images.size());
  for (size_t m = 0; m < a.meshes.size(); ++m) {
    REQUIRE(a.meshes[m].primitives.size() == b.meshes[m].primitives.size());
    for (size_t p = 0; p < a.meshes[m].primitives.size(); ++p) {
      const MeshPrimitive &x = a.meshes[m].primitives[p], &y = b.meshes[m].primitives[p];
      CHECK(x.indices == y.indices);
      REQUIRE(x.positions.size() == y.positions.size());
      CHECK(std::memcmp(x.positions.data(), y.positions.data(), x.positions.size() * sizeof(Vec3f)) == 0);
      CHECK(std::memcmp(x.normals.data(), y.normals.data(), x.normals.size() * sizeof(Vec3f)) == 0);
      REQUIRE(x.uv[0].size() == y.uv[0].size());
      CHECK(std::memcmp(x.uv[0].data(), y.uv[0].data(), x.uv[0].size() * sizeof(Vec2f)) == 0);
    }
  }
  for (size_t i = 0; i < a.images.size(); ++i) {
    CHECK(a.images[i].width == b.images[i].width);
    CHECK(a.images[i].height == b.images[i].height);
    CHECK(a.images[i].bits == b.images[i].bits);
    CHECK(a.images[i].codes8 == b.images[i].codes8);
    CHECK(a.images[i].codes16 == b.images[i].codes16);
    CHECK(a.images[i].lut_rgb == b.images[i].lut_rgb);
  }
  for (size_t i = 0; i < a.instances.size(); ++i)
    for (int k = 0; k < 16; ++k) CHECK(a.instances[i].to_world.m[k] == b.instances[i].to_world.m[k]);
}

// A 3-vertex, 1-triangle glTF with an embedded buffer.
test::TestMesh triangle() {
  test::TestMesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  m.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1};
  m.indices = {0, 1, 2};
  return m;
}
const std::string kMat = R"({"pbrMetallicRoughness":{"baseColorFactor":[0.8,0.8,0.8,1]}})";

std::string externalise(const std::string& json, const std::string& uri) {
  return std::regex_replace(json, std::regex("data:application/octet-stream;base64,[A-Za-z0-9+/=]*"), uri);
}

}  // namespace

TEST_CASE("BoxTextured as .gltf, .glb and embedded gives identical scenes") {
  const Scene a = load_gltf(kModels + "BoxTextured-glTF/BoxTextured.gltf");
  const Scene b = load_gltf(kModels + "BoxTextured-glTF-Binary/BoxTextured.glb");
  const Scene c = load_gltf(kModels + "BoxTextured-glTF-Embedded/BoxTextured.gltf");
  REQUIRE(a.meshes.size() == 1);
  CHECK(a.meshes[0].primitives[0].triangle_count() == 12);
  REQUIRE(a.images.size() == 1);
  CHECK(a.images[0].width > 0);
  CHECK(a.materials.size() == 1);
  CHECK(a.materials[0].base_color_texture.valid());
  check_same_scene(a, b);
  check_same_scene(a, c);
}

TEST_CASE("Cameras sample: a perspective and an orthographic camera at their nodes") {
  const Scene s = load_gltf(kModels + "cameras/Cameras.gltf");
  REQUIRE(s.cameras.size() == 2);
  CHECK(s.cameras[0].projection == Projection::Perspective);
  CHECK(s.cameras[0].yfov == doctest::Approx(0.7));
  CHECK(s.cameras[1].projection == Projection::Orthographic);
  CHECK(s.cameras[1].ymag == doctest::Approx(1.0));
  for (const CameraDesc& c : s.cameras) {
    const Vec3f o = c.to_world.point({0, 0, 0});
    CHECK(o.x == doctest::Approx(0.5));
    CHECK(o.y == doctest::Approx(0.5));
    CHECK(o.z == doctest::Approx(3.0));
  }
  CHECK(s.instances.size() == 1);
}

TEST_CASE("DamagedHelmet loads with generated tangents where needed") {
  const Scene s = load_gltf(kModels + "DamagedHelmet/DamagedHelmet.gltf");
  REQUIRE(s.meshes.size() == 1);
  const MeshPrimitive& p = s.meshes[0].primitives[0];
  CHECK(p.positions.size() == 14556);
  CHECK(p.tangents.size() == p.positions.size());
  CHECK(s.images.size() == 4);  // AO is not used by a path tracer
  CHECK(s.materials[0].emissive_texture.valid());
}

TEST_CASE("hostile glTF files each give their specific one-line error") {
  test::TempDir dir("hostile");
  auto expect = [&](const std::string& name, const std::string& text, const std::string& fragment) {
    const std::string path = dir.write(name, text);
    const std::string err = load_error(path);
    INFO(name << ": " << err);
    CHECK(err.rfind(path + ": ", 0) == 0);
    CHECK(err.find(fragment) != std::string::npos);
    CHECK(err.find('\n') == std::string::npos);
  };
  SUBCASE("valid baseline") {
    const std::string path = dir.write("ok.gltf", test::gltf_json(triangle(), kMat));
    CHECK(load_gltf(path).meshes.size() == 1);
  }
  SUBCASE("bad index") {
    test::TestMesh m = triangle();
    m.indices = {0, 1, 7};
    expect("bad_index.gltf", test::gltf_json(m, kMat), "index 7 at position 2 is not below the vertex count 3");
  }
  SUBCASE("accessor past its bufferView") {
    std::string j = test::gltf_json(triangle(), kMat);
    j = std::regex_replace(j, std::regex(R"("componentType":5126,"count":3,"type":"VEC3")"),
                           R"("componentType":5126,"count":30,"type":"VEC3")");
    expect("range.gltf", j, "30 elements of 12 bytes");
  }
  SUBCASE("enormous count") {
    std::string j = test::gltf_json(triangle(), kMat);
    j = std::regex_replace(j, std::regex(R"("componentType":5126,"count":3,"type":"VEC3")"),
                           R"("componentType":5126,"count":4000000000000,"type":"VEC3")");
    expect("huge.gltf", j, "exceeds the limit");
  }
  SUBCASE("missing buffer") {
    expect("missing.gltf", externalise(test::gltf_json(triangle(), kMat), "nothere.bin"), "nothere.bin");
  }
  SUBCASE("NaN position") {
    test::TestMesh m = triangle();
    m.positions[4] = std::nanf("");
    expect("nan.gltf", test::gltf_json(m, kMat), "vertex 1 is not finite");
  }
  SUBCASE("Inf position") {
    test::TestMesh m = triangle();
    m.positions[0] = INFINITY;
    expect("inf.gltf", test::gltf_json(m, kMat), "vertex 0 is not finite");
  }
  SUBCASE("recursive nodes") {
    expect("loop.gltf", test::gltf_json(triangle(), kMat, "", R"([{"mesh":0,"children":[1]},{"children":[0]}])"),
           "recursive node hierarchy");
  }
  SUBCASE("child out of range") {
    expect("child.gltf", test::gltf_json(triangle(), kMat, "", R"([{"mesh":0,"children":[5]}])"),
           "child 5 does not exist");
  }
  SUBCASE("HTML saved as .glb") {
    expect("page.glb", "<!DOCTYPE html>\n<html><body>404 Not Found</body></html>\n", "HTML");
  }
  SUBCASE("truncated .glb") {
    std::string g = "glTF";
    g += std::string("\x02\x00\x00\x00\xff\xff\x00\x00", 8);
    expect("short.glb", g, "truncated");
  }
  SUBCASE("URI outside the scene folder") {
    std::string bin(60, '\0');
    dir.write("outside.bin", bin);
    const std::string j = externalise(test::gltf_json(triangle(), kMat), "../outside.bin");
    const std::string path = dir.write("sub/escape.gltf", j);
    const std::string err = load_error(path);
    CHECK(err.find("outside the scene's folder") != std::string::npos);
    CHECK(err.find("--allow-outside-uris") != std::string::npos);
    // With permission it gets as far as the size check of that buffer.
    LoadOptions o;
    o.allow_outside_uris = true;
    const std::string err2 = load_error(path, o);
    CHECK(err2.find("outside the scene's folder") == std::string::npos);
  }
  SUBCASE("a number beyond double's range names the JSON pointer") {
    // nlohmann's parser raises out_of_range (not parse_error) for these.
    std::string j = test::gltf_json(triangle(), R"({"pbrMetallicRoughness":{"baseColorFactor":[0.8,1e309,0.8,1]}})");
    expect("oor.gltf", j, ": JSON /materials/0/pbrMetallicRoughness/baseColorFactor/1: the number 1e309 is out of range");
    // RFC 6901 escapes in keys ('~' -> ~0, '/' -> ~1), and an element after
    // nested arrays and objects counts from 0 in its own array.
    j = test::gltf_json(triangle(), R"({"extras":{"a/b~c":[[1,2],{"x":[3]},-1e400]}})");
    expect("oor_key.gltf", j, ": JSON /materials/0/extras/a~1b~0c/2: the number -1e400 is out of range");
  }
  SUBCASE("a JSON syntax error is still named as one") {
    std::string j = test::gltf_json(triangle(), kMat);
    j.resize(j.size() - 1);
    expect("cut.gltf", j, ": invalid JSON: parse error at line 1");
  }
  SUBCASE("material index out of range") {
    std::string j = test::gltf_json(triangle(), kMat);
    j = std::regex_replace(j, std::regex(R"("material":0)"), R"("material":9)");
    expect("mat.gltf", j, "material 9 does not exist");
  }
}

TEST_CASE("buffer and image URIs: data URI sizes, absolute and remote URIs, no payload in errors") {
  test::TempDir dir("uris");
  const test::TestMesh m = triangle();
  std::string bin;
  test::append(bin, m.indices);
  test::append(bin, m.positions);
  test::append(bin, m.normals);
  const std::string json = test::gltf_json(m, kMat);
  auto one_short_line = [](const std::string& err) {
    CHECK(err.find('\n') == std::string::npos);
    CHECK(err.size() < 400);
    CHECK(err.find("AAAAAAAA") == std::string::npos);  // no base64 payload
  };
  SUBCASE("data URI shorter than byteLength: names the buffer and both sizes") {
    std::string big;
    for (int i = 0; i < 2000; ++i) big += bin;  // 240 KB of base64
    std::string j = std::regex_replace(json, std::regex("base64,[A-Za-z0-9+/=]*"), "base64," + test::base64(big));
    j = std::regex_replace(j, std::regex(R"("byteLength":)" + std::to_string(bin.size()) + R"(,"uri")"),
                           R"("byteLength":)" + std::to_string(big.size() + 4096) + R"(,"uri")");
    const std::string path = dir.write("short.gltf", j);
    const std::string err = load_error(path);
    INFO(err);
    CHECK(err == path + ": buffer 0: data URI holds " + std::to_string(big.size()) + " bytes, byteLength says " +
                     std::to_string(big.size() + 4096));
    one_short_line(err);
  }
  SUBCASE("absolute paths leave the folder unless allowed; then they are read") {
    const std::string abs = dir.write("elsewhere/mesh.bin", bin);
    for (const std::string& uri : {abs, "file://" + abs}) {
      INFO(uri);
      const std::string path = dir.write("scene/abs.gltf", externalise(json, uri));
      const std::string err = load_error(path);
      CHECK(err == path + ": buffer 0: URI '" + uri +
                       "' is an absolute path and points outside the scene's folder (pass --allow-outside-uris to "
                       "permit it)");
      LoadOptions o;
      o.allow_outside_uris = true;
      CHECK(load_error(path, o) == "");
      CHECK(load_gltf(path, o).meshes.size() == 1);
    }
  }
  SUBCASE("remote URIs are refused even when outside URIs are allowed") {
    const std::string path = dir.write("remote.gltf", externalise(json, "http://example.com/a.bin"));
    LoadOptions o;
    o.allow_outside_uris = true;
    CHECK(load_error(path, o) == path + ": buffer 0: URI 'http://example.com/a.bin' is not a local file (prism reads "
                                        "files, not remote URIs)");
  }
  SUBCASE("relative escapes name the buffer") {
    dir.write("out.bin", bin);
    const std::string path = dir.write("sub/esc.gltf", externalise(json, "..%2Fout.bin"));
    const std::string err = load_error(path);
    CHECK(err.find(": buffer 0: URI '..%2Fout.bin' (decoded '../out.bin') points outside the scene's folder") !=
          std::string::npos);
    LoadOptions o;
    o.allow_outside_uris = true;
    CHECK(load_error(path, o) == "");
  }
  SUBCASE("an image data URI of an unsupported type: header and length only") {
    std::string payload;
    for (int i = 0; i < 30000; ++i) payload += 'A';
    const std::string j = test::gltf_json(m, R"({"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}})",
                                          R"("textures":[{"source":0}],"images":[{"uri":"data:image/x-fancy;base64,)" +
                                              payload + R"("}])");
    const std::string path = dir.write("fancy.gltf", j);
    const std::string err = load_error(path);
    INFO(err);
    CHECK(err.rfind(path + ": image 0: unsupported data URI 'data:image/x-fancy;base64,...' (30026 characters)", 0) == 0);
    one_short_line(err);
  }
}
