// The glTF features of issue 6 one by one: KHR_texture_transform (the
// TextureTransformTest sample and the extension's own example), reused meshes
// as Embree instances, sparse accessors, strips and fans, two texture
// coordinate sets, orthographic cameras, alpha mask, emissive strength,
// KHR_lights_punctual range, and `prism render`'s refusal of URIs outside the
// scene folder without leaving output files.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "renderer/scene/camera.h"
#include "renderer/scene/ray_tracer.h"
#include "renderer/gltf/loader.h"
#include "renderer/film/image_io.h"
#include "renderer/lights/light_set.h"
#include "renderer/job/render_job.h"
#include "test_support.h"
#include "common/error.h"
#include "uplift/illuminant.h"

using namespace prism;
using namespace prism::render;
namespace fs = std::filesystem;

namespace {

const std::string kModels = std::string(PRISM_SOURCE_DIR) + "/tests/data/models/";

// A synthetic glTF with one embedded buffer: accessors are appended with
// add(), the JSON assembled by json().
struct GltfBuilder {
  std::string bin;
  std::vector<std::string> views, accessors;

  int view(const void* data, size_t bytes) {
    while (bin.size() % 4) bin.push_back('\0');
    views.push_back("{\"buffer\":0,\"byteOffset\":" + std::to_string(bin.size()) +
                    ",\"byteLength\":" + std::to_string(bytes) + "}");
    bin.append(static_cast<const char*>(data), bytes);
    return int(views.size()) - 1;
  }
  template <class T>
  int add(const std::vector<T>& v, int ctype, const char* type, size_t count, const std::string& extra = "") {
    const int bv = view(v.data(), v.size() * sizeof(T));
    accessors.push_back("{\"bufferView\":" + std::to_string(bv) + ",\"componentType\":" + std::to_string(ctype) +
                        ",\"count\":" + std::to_string(count) + ",\"type\":\"" + type + "\"" + extra + "}");
    return int(accessors.size()) - 1;
  }
  int floats(const std::vector<float>& v, const char* type, int ncomp) {
    return add(v, 5126, type, v.size() / size_t(ncomp));
  }
  std::string json(const std::string& primitives, const std::string& materials, const std::string& extra = "",
                   const std::string& nodes = R"([{"mesh":0}])", const std::string& scene_nodes = "[0]") const {
    auto join = [](const std::vector<std::string>& v) {
      std::string s;
      for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
      return s;
    };
    std::string j = "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":" + scene_nodes + "}],";
    j += "\"nodes\":" + nodes + ",\"meshes\":[{\"primitives\":[" + primitives + "]}],";
    j += "\"materials\":[" + materials + "],";
    j += "\"buffers\":[{\"byteLength\":" + std::to_string(bin.size()) +
         ",\"uri\":\"data:application/octet-stream;base64," + test::base64(bin) + "\"}],";
    j += "\"bufferViews\":[" + join(views) + "],\"accessors\":[" + join(accessors) + "]";
    if (!extra.empty()) j += "," + extra;
    return j + "}";
  }
};

const std::string kGrey = R"({"pbrMetallicRoughness":{"baseColorFactor":[0.5,0.5,0.5,1]}})";

// Finds the instances whose (single-primitive) mesh uses the material named `name`.
std::vector<size_t> instances_with_material(const Scene& s, const std::string& name) {
  std::vector<size_t> out;
  for (size_t i = 0; i < s.instances.size(); ++i) {
    const MeshPrimitive& p = s.meshes[size_t(s.instances[i].mesh)].primitives[0];
    if (p.material >= 0 && s.materials[size_t(p.material)].name == name) out.push_back(i);
  }
  return out;
}

// The mesh texture coordinate at a world point of an instance's plane (the
// sample's squares lie in z = const planes; barycentrics of the first
// triangle in xy, extended over the plane).
Vec2f uv_at(const Scene& s, size_t inst, Vec3f q) {
  const Instance& in = s.instances[inst];
  const MeshPrimitive& p = s.meshes[size_t(in.mesh)].primitives[0];
  const uint32_t i0 = p.indices[0], i1 = p.indices[1], i2 = p.indices[2];
  const Vec3f a = in.xf.point(p.positions[i0]), b = in.xf.point(p.positions[i1]), c = in.xf.point(p.positions[i2]);
  const float e1x = b.x - a.x, e1y = b.y - a.y, e2x = c.x - a.x, e2y = c.y - a.y;
  const float det = e1x * e2y - e2x * e1y;
  const float dx = q.x - a.x, dy = q.y - a.y;
  const float u = (dx * e2y - e2x * dy) / det, v = (e1x * dy - dx * e1y) / det;
  const Vec2f ta = p.uv[0][i0], tb = p.uv[0][i1], tc = p.uv[0][i2];
  return {ta.x + (tb.x - ta.x) * u + (tc.x - ta.x) * v, ta.y + (tb.y - ta.y) * u + (tc.y - ta.y) * v};
}

}  // namespace

TEST_CASE("TextureTransformTest: the arrows point at the markers labelled Correct") {
  const Scene s = load_gltf(kModels + "textureTransform/TextureTransformTest.gltf");
  const size_t rot = instances_with_material(s, "Rotation").at(0);
  const Material& rm = s.materials[size_t(s.meshes[size_t(s.instances[rot].mesh)].primitives[0].material)];
  REQUIRE(rm.base_color_texture.valid());
  // The arrow in texture space: its dark texels' centroid and its tip (the
  // dark texel furthest towards the bottom right, where Arrow.png points).
  const Image& arrow = s.images[size_t(rm.base_color_texture.image)];
  Vec2f tip{0, 0}, centroid{0, 0};
  float best = -1, dark = 0;
  for (int y = 0; y < arrow.height; ++y)
    for (int x = 0; x < arrow.width; ++x) {
      const Vec4f t = arrow.texel(size_t(x), size_t(y));
      if (!(t.w > 0.5f && t.x + t.y + t.z < 0.3f)) continue;
      const Vec2f c{(float(x) + 0.5f) / float(arrow.width), (float(y) + 0.5f) / float(arrow.height)};
      centroid.x += c.x, centroid.y += c.y, dark += 1;
      if (float(x + y) > best) best = float(x + y), tip = c;
    }
  REQUIRE(dark > 0);
  centroid.x /= dark, centroid.y /= dark;
  const float ax = tip.x - centroid.x, ay = tip.y - centroid.y, alen = std::sqrt(ax * ax + ay * ay);
  // Angle (degrees) between the arrow and the direction from its centroid to
  // texture point t, and how far beyond the tip t lies.
  auto aim = [&](Vec2f t, float& beyond) {
    const float dx = t.x - centroid.x, dy = t.y - centroid.y, l = std::sqrt(dx * dx + dy * dy);
    beyond = l - alen;
    return std::acos(std::clamp((dx * ax + dy * ay) / (l * alen), -1.0f, 1.0f)) * 180.0f / kPi;
  };
  struct Marker {
    Vec3f p;
    std::string kind;
  };
  std::vector<Marker> markers;
  for (const char* kind : {"Correct", "NotSupported", "Error"})
    for (size_t i : instances_with_material(s, kind)) markers.push_back({s.instances[i].xf.point({0, 0, 0}), kind});
  REQUIRE(markers.size() == 6);
  for (const char* square : {"Rotation", "Scale", "All"}) {
    INFO(std::string(square));
    const size_t inst = instances_with_material(s, square).at(0);
    const Material& m = s.materials[size_t(s.meshes[size_t(s.instances[inst].mesh)].primitives[0].material)];
    REQUIRE(!m.base_color_texture.transform.identity);
    const Vec3f centre = s.instances[inst].xf.point({0, 0, 0});
    int correct = 0;
    for (const Marker& k : markers) {
      if (std::abs(k.p.x - centre.x) > 0.55f || std::abs(k.p.y - centre.y) > 0.55f) continue;  // another square's
      INFO(k.kind);
      // Where the marker sits in the texture as the extension maps it, and
      // as a viewer ignoring the extension would.
      const Vec2f muv = uv_at(s, inst, k.p);
      float beyond = 0, beyond0 = 0;
      const float angle = aim(m.base_color_texture.transform.apply(muv), beyond);
      const float angle0 = aim(muv, beyond0);
      // "Pointed at": along the arrow, just beyond its tip.
      auto pointed = [](float a, float b) { return a < 4.0f && b > 0.0f && b < 0.2f; };
      if (k.kind == "Correct") {
        ++correct;
        CHECK(pointed(angle, beyond));
      } else {
        CHECK(!pointed(angle, beyond));
      }
      if (k.kind == "NotSupported") CHECK(pointed(angle0, beyond0));  // as without the extension
    }
    CHECK(correct == 1);
  }
  // The rendered texture goes through the same transform: a hit on the
  // Rotation square samples the arrow where the transform says.
  const Vec2f uv{0.3f, 0.6f};
  const Vec2f t = rm.base_color_texture.transform.apply(uv);
  const Vec4f direct = sample_texture(arrow, rm.base_color_texture, uv);
  TextureSlot plain = rm.base_color_texture;
  plain.transform = TextureTransform{};
  const Vec4f manual = sample_texture(arrow, plain, t);
  CHECK(direct.x == manual.x);
  CHECK(direct.w == manual.w);
}

TEST_CASE("KHR_texture_transform: offset, rotation and scale compose as the extension defines") {
  const Scene s = load_gltf(kModels + "textureTransform/TextureTransformTest.gltf");
  auto slot = [&](const char* name) {
    const size_t i = instances_with_material(s, name).at(0);
    return s.materials[size_t(s.meshes[size_t(s.instances[i].mesh)].primitives[0].material)].base_color_texture;
  };
  const Vec2f uv{0.25f, 0.75f};
  const Vec2f ou = slot("Offset U").transform.apply(uv), ov = slot("Offset V").transform.apply(uv);
  CHECK(ou.x == doctest::Approx(0.75f));
  CHECK(ou.y == doctest::Approx(0.75f));
  CHECK(ov.x == doctest::Approx(0.25f));
  CHECK(ov.y == doctest::Approx(1.25f));
  // "All": offset (-0.2, -0.1), rotation 0.3, scale 1.5, i.e.
  // uv' = T R S uv with R = [cos sin; -sin cos].
  const float c = std::cos(0.3f), sn = std::sin(0.3f);
  const Vec2f a = slot("All").transform.apply(uv);
  const float sx = 1.5f * uv.x, sy = 1.5f * uv.y;
  CHECK(a.x == doctest::Approx(c * sx + sn * sy - 0.2f));
  CHECK(a.y == doctest::Approx(-sn * sx + c * sy - 0.1f));
  // The extension's example: offset (0, 1), rotation pi/2, scale 0.5 maps
  // (1, 0) -> (0, 0.5) and (0, 1) -> (0.5, 1). Loaded from a copy of the
  // sample with its first transform replaced.
  test::TempDir dir("khr_tt");
  for (const auto& e : fs::directory_iterator(kModels + "textureTransform"))
    fs::copy_file(e.path(), dir.path / e.path().filename());
  std::ifstream in(dir.path / "TextureTransformTest.gltf");
  std::string j((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::regex first(R"("offset": \[\s*0\.5,\s*0\.0\s*\])");
  REQUIRE(std::regex_search(j, first));
  j = std::regex_replace(j, first, R"("offset": [0, 1], "rotation": 1.57079632679, "scale": [0.5, 0.5])",
                         std::regex_constants::format_first_only);
  const Scene e = load_gltf(dir.write("example.gltf", j));
  const size_t i = instances_with_material(e, "Offset U").at(0);
  const TextureTransform& t =
      e.materials[size_t(e.meshes[size_t(e.instances[i].mesh)].primitives[0].material)].base_color_texture.transform;
  const Vec2f p = t.apply({1, 0}), q = t.apply({0, 1});
  CHECK(p.x == doctest::Approx(0.0f).epsilon(1e-5));
  CHECK(std::abs(p.x) < 1e-5f);
  CHECK(p.y == doctest::Approx(0.5f));
  CHECK(q.x == doctest::Approx(0.5f));
  CHECK(q.y == doctest::Approx(1.0f));
}

TEST_CASE("meshes placed more than once become Embree instances and are hit through them") {
  const Scene s = load_gltf(kModels + "textureTransform/TextureTransformTest.gltf");
  // The Correct marker mesh is placed 3 times, the NotSupported one twice;
  // the 7 other meshes once.
  CHECK(s.meshes.size() == 9);
  CHECK(s.instances.size() == 12);
  const RayTracer tracer(s);
  CHECK(tracer.embree_instances() == 5);
  for (size_t i : instances_with_material(s, "Correct")) {
    const Vec3f c = s.instances[i].xf.point({0, 0, 0});
    Ray r;
    r.o = {c.x + 0.01f, c.y - 0.01f, 5};
    r.d = {0, 0, -1};
    Hit h;
    REQUIRE(tracer.intersect(r, h));
    CHECK(h.instance == int(i));
    CHECK(h.t == doctest::Approx(5 - c.z));
    const SurfacePoint sp = surface_point(s, h.instance, h.primitive, h.triangle, h.u, h.v);
    CHECK(sp.material->name == "Correct");
    CHECK(sp.p.x == doctest::Approx(r.o.x));
  }
  const RayTracer baked(load_gltf(kModels + "BoxTextured-glTF/BoxTextured.gltf"));
  CHECK(baked.embree_instances() == 0);
}

TEST_CASE("sparse accessors, triangle strips and fans, two texture coordinate sets") {
  test::TempDir dir("features");
  SUBCASE("sparse POSITION with a bufferView, and sparse without one") {
    GltfBuilder g;
    const std::vector<float> base = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const int pos = int(g.accessors.size());
    const int bv = g.view(base.data(), base.size() * 4);
    const std::vector<uint16_t> idx = {2, 0};
    const std::vector<float> val = {0, 5, 0, -1, 0, 0};
    const int iv = g.view(idx.data(), idx.size() * 2), vv = g.view(val.data(), val.size() * 4);
    const std::string sparse = ",\"sparse\":{\"count\":2,\"indices\":{\"bufferView\":" + std::to_string(iv) +
                               ",\"componentType\":5123},\"values\":{\"bufferView\":" + std::to_string(vv) + "}}";
    g.accessors.push_back("{\"bufferView\":" + std::to_string(bv) +
                          ",\"componentType\":5126,\"count\":3,\"type\":\"VEC3\"" + sparse + "}");
    // Without a bufferView: zeros, then the sparse values.
    g.accessors.push_back("{\"componentType\":5126,\"count\":3,\"type\":\"VEC3\"" + sparse + "}");
    const std::string j = g.json("{\"attributes\":{\"POSITION\":" + std::to_string(pos) + "}},{\"attributes\":{\"POSITION\":" +
                                     std::to_string(pos + 1) + "}}",
                                 kGrey);
    const Scene s = load_gltf(dir.write("sparse.gltf", j));
    REQUIRE(s.meshes.size() == 1);
    REQUIRE(s.meshes[0].primitives.size() == 2);
    const auto& p = s.meshes[0].primitives[0].positions;
    CHECK(p[0].x == -1);
    CHECK(p[1].x == 1);
    CHECK(p[2].y == 5);
    const auto& z = s.meshes[0].primitives[1].positions;
    CHECK(z[0].x == -1);
    CHECK(z[1].x == 0);
    CHECK(z[1].y == 0);
    CHECK(z[2].y == 5);
  }
  SUBCASE("strips and fans become the spec's triangles") {
    GltfBuilder g;
    const int pos = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 2, 0, 0}, "VEC3", 3);
    const std::string prims = "{\"attributes\":{\"POSITION\":" + std::to_string(pos) + "},\"mode\":5}," +
                              "{\"attributes\":{\"POSITION\":" + std::to_string(pos) + "},\"mode\":6}";
    const Scene s = load_gltf(dir.write("strips.gltf", g.json(prims, kGrey)));
    REQUIRE(s.meshes[0].primitives.size() == 2);
    // Strip: {0 1 2}, {1 3 2}, {2 3 4}; fan: {1 2 0}, {2 3 0}, {3 4 0}.
    CHECK(s.meshes[0].primitives[0].indices == std::vector<uint32_t>{0, 1, 2, 1, 3, 2, 2, 3, 4});
    CHECK(s.meshes[0].primitives[1].indices == std::vector<uint32_t>{1, 2, 0, 2, 3, 0, 3, 4, 0});
  }
  SUBCASE("TEXCOORD_1 is read and chosen by texCoord") {
    GltfBuilder g;
    const int pos = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const int uv0 = g.floats({0, 0, 1, 0, 0, 1}, "VEC2", 2);
    const int uv1 = g.floats({0.5f, 0.5f, 0.75f, 0.5f, 0.5f, 0.75f}, "VEC2", 2);
    // A 1x1 red PNG as the texture.
    write_png((dir.path / "red.png").string(), 1, 1, {1, 0, 0}, 0, &srgb_encode);
    const std::string prims = "{\"attributes\":{\"POSITION\":" + std::to_string(pos) + ",\"TEXCOORD_0\":" +
                              std::to_string(uv0) + ",\"TEXCOORD_1\":" + std::to_string(uv1) + "},\"material\":0}";
    const std::string mat = R"({"pbrMetallicRoughness":{"baseColorTexture":{"index":0,"texCoord":1}}})";
    const Scene s = load_gltf(
        dir.write("uv1.gltf", g.json(prims, mat, R"("textures":[{"source":0}],"images":[{"uri":"red.png"}])")));
    CHECK(s.materials[0].base_color_texture.texcoord == 1);
    const SurfacePoint sp = surface_point(s, 0, 0, 0, 1.0f / 3, 1.0f / 3);
    CHECK(sp.uv[0].x == doctest::Approx(1.0f / 3));
    CHECK(sp.uv[1].x == doctest::Approx(0.5f + 0.25f / 3));
    CHECK(sp.uv[1].y == doctest::Approx(0.5f + 0.25f / 3));
    const Vec4f t = sample_texture(s.images[0], s.materials[0].base_color_texture, sp.uv[1]);
    CHECK(t.x == doctest::Approx(1.0f));
    CHECK(t.y == doctest::Approx(0.0f));
  }
}

TEST_CASE("orthographic camera: parallel rays over ymag x aspect") {
  const Scene s = load_gltf(kModels + "cameras/Cameras.gltf");
  const CameraDesc& d = s.cameras.at(1);
  REQUIRE(d.projection == Projection::Orthographic);
  const Camera cam(d, 200, 100);
  const Ray tl = cam.generate(0, 0), br = cam.generate(200, 100), c = cam.generate(100, 50);
  for (const Ray& r : {tl, br, c}) {
    CHECK(r.d.x == doctest::Approx(0).epsilon(1e-6));
    CHECK(r.d.z == doctest::Approx(-1));
  }
  CHECK(c.o.x == doctest::Approx(0.5));
  CHECK(c.o.y == doctest::Approx(0.5));
  CHECK(br.o.x - tl.o.x == doctest::Approx(2 * d.ymag * 2.0f));  // width from the image aspect
  CHECK(tl.o.y - br.o.y == doctest::Approx(2 * d.ymag));
  // The perspective camera of the same file, and the look-at camera.
  const Camera p(s.cameras[0], 100, 100);
  const Ray pc = p.generate(50, 50);
  CHECK(pc.o.z == doctest::Approx(3.0));
  const CameraDesc la = look_at_camera({0, 0, 3.2f}, {0, 0, 0}, {0, 1, 0}, 0.4f);
  const Ray lr = Camera(la, 64, 36).generate(32, 18);
  CHECK(lr.d.z == doctest::Approx(-1));
  CHECK(lr.o.z == doctest::Approx(3.2f));
  CHECK_THROWS_AS(look_at_camera({0, 0, 1}, {0, 0, 1}, {0, 1, 0}, 0.4f), Error);
  CHECK_THROWS_AS(look_at_camera({0, 0, 1}, {0, 0, 0}, {0, 0, 1}, 0.4f), Error);
}

TEST_CASE("alpha mask cuts geometry by the cutoff; emissive strength scales the emission") {
  test::TempDir dir("alpha");
  auto scene_with = [&](const std::string& name, const std::string& material) {
    return load_gltf(dir.write(name, test::gltf_json(test::quad(1), material,
                                                     R"("extensionsUsed":["KHR_materials_emissive_strength"])")));
  };
  Ray down;
  down.o = {0.1f, 5, 0.2f};
  down.d = {0, -1, 0};
  Hit h;
  {
    const Scene s = scene_with("masked.gltf", R"({"alphaMode":"MASK","alphaCutoff":0.5,"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,0.3]}})");
    CHECK(!RayTracer(s).intersect(down, h));
    CHECK(!RayTracer(s).occluded(down));
  }
  {
    const Scene s = scene_with("kept.gltf", R"({"alphaMode":"MASK","alphaCutoff":0.5,"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,0.7]}})");
    CHECK(RayTracer(s).intersect(down, h));
  }
  {
    // Opaque ignores alpha.
    const Scene s = scene_with("opaque.gltf", R"({"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,0.1]}})");
    CHECK(RayTracer(s).intersect(down, h));
  }
  {
    const Scene s = scene_with("emissive.gltf",
                               R"({"emissiveFactor":[0.5,0.25,1],"extensions":{"KHR_materials_emissive_strength":{"emissiveStrength":8}}})");
    CHECK(s.materials[0].emissive[0] == doctest::Approx(4));
    CHECK(s.materials[0].emissive[1] == doctest::Approx(2));
    CHECK(s.materials[0].emissive[2] == doctest::Approx(8));
    // And the emitted radiance: white emits E(λ) × strength × factor.
    test::SmoothUplifter up;
    const Illuminant il = illuminant("D65");
    const EmissionSpectrum em(il);
    const SpectralContext ctx{&up, &em};
    const Wavelengths wl = Wavelengths::sample(0.3f);
    const float white[3] = {8, 8, 8};
    const Spectral L = emitted_spectrum(ctx, white, 1.0f, wl);
    for (int j = 0; j < kSpectralSamples; ++j) CHECK(L[j] == doctest::Approx(8 * em.at(wl.lambda[j])));
  }
}

TEST_CASE("KHR_lights_punctual range: the recommended window, zero beyond the range") {
  test::TempDir dir("range");
  const std::string nodes =
      R"([{"mesh":0},{"translation":[0,2,0],"extensions":{"KHR_lights_punctual":{"light":0}}}])";
  std::string json = test::gltf_json(
      test::quad(1), kGrey,
      R"("extensionsUsed":["KHR_lights_punctual"],"extensions":{"KHR_lights_punctual":{"lights":[{"type":"point","intensity":10,"range":4}]}})",
      nodes);
  json = std::regex_replace(json, std::regex(R"("scenes":\[\{"nodes":\[0\]\}\])"), R"("scenes":[{"nodes":[0,1]}])");
  const Scene s = load_gltf(dir.write("range.gltf", json));
  REQUIRE(s.lights.size() == 1);
  CHECK(s.lights[0].range == doctest::Approx(4));
  test::SmoothUplifter up;
  const Illuminant il = illuminant("D65");
  const EmissionSpectrum em(il);
  const SpectralContext ctx{&up, &em};
  const LightSet lights(s, ctx, false, 0);
  const Wavelengths wl = Wavelengths::sample(0.4f);
  const Spectral E = unit_emission(ctx, wl);
  for (float d : {1.0f, 2.0f, 3.5f, 4.5f}) {
    LightSample ls;
    const bool ok = lights.sample({0, 2 - d, 0}, {0, 1, 0}, wl, E, 0.5f, 0.5f, 0.5f, ls);
    const float window = std::max(0.0f, 1.0f - std::pow(d / 4, 4.0f));
    INFO("distance " << d);
    if (window == 0) {
      CHECK(!ok);
    } else {
      REQUIRE(ok);
      CHECK(ls.Li[0] == doctest::Approx(10 * E[0] * window / (d * d)));
    }
  }
}

TEST_CASE("prism render refuses a URI outside the scene folder and leaves no output file") {
  test::TempDir dir("outside_job");
  dir.write("outside.bin", std::string(200, '\0'));
  std::string j = test::gltf_json(test::quad(1), kGrey);
  j = std::regex_replace(j, std::regex("data:application/octet-stream;base64,[A-Za-z0-9+/=]*"), "../outside.bin");
  test::SmoothUplifter up;
  RenderJob job;
  job.scene_path = dir.write("scene/escape.gltf", j);
  job.output = (dir.path / "out" / "image.exr").string();
  fs::create_directories(dir.path / "out");
  job.settings.width = 8, job.settings.height = 8, job.settings.spp = 1;
  job.uplifter_override = &up;
  std::string err;
  try {
    run_render_job(job);
  } catch (const Error& e) {
    err = e.what();
  }
  CHECK(err.rfind(job.scene_path + ": ", 0) == 0);
  CHECK(err.find("outside the scene's folder") != std::string::npos);
  CHECK(err.find('\n') == std::string::npos);
  CHECK(fs::is_empty(dir.path / "out"));  // no .exr, no .png, no temporary
  // A scene that loads renders to both files.
  job.scene_path = dir.write("scene/ok.gltf", test::gltf_json(test::quad(1), kGrey));
  const RenderOutcome out = run_render_job(job);
  CHECK(fs::exists(dir.path / "out" / "image.exr"));
  CHECK(fs::exists(dir.path / "out" / "image.png"));
  CHECK(out.texture_bytes == 0);
  CHECK(out.geometry_bytes == 4 * 12 + 4 * 12 + 6 * 4);
}
