// Skins and morph targets (issue 33): a two-bone cylinder bent 90° has its
// vertices and normals where the joint matrices say, renders as the same
// mesh posed by hand, and un-normalised weights are normalised with a
// warning; morph targets at weights 0, 0.5 and 1, the mesh's and the
// node's default weights, and animated weights through a sequence.
#include <doctest/doctest.h>

#include <cmath>

#include "common/error.h"
#include "gltf_writer.h"
#include "renderer/gltf/loader.h"
#include "renderer/job/render_job.h"
#include "renderer/scene/animation.h"
#include "renderer/scene/ray_tracer.h"
#include "test_render_job.h"
#include "test_support.h"

using namespace prism::render;
using prism::test::GltfWriter;

namespace {

constexpr int kRings = 9, kSegments = 12;
constexpr float kRadius = 0.2f;

// Joint 1's weight along the cylinder: 0 below y = 0.75, 1 above 1.25.
float upper_weight(float y) { return std::clamp((y - 0.75f) / 0.5f, 0.0f, 1.0f); }

struct Cylinder {
  std::vector<float> pos, nrm, tan;
  std::vector<uint32_t> idx;
  std::vector<uint8_t> joints;
  std::vector<float> weights;
};

// Rings at y = 0, 0.25, ..., 2 about the y axis, faces outward (CCW).
Cylinder cylinder(float weight_scale = 1) {
  Cylinder c;
  for (int k = 0; k < kRings; ++k)
    for (int s = 0; s < kSegments; ++s) {
      const float phi = 2 * float(M_PI) * float(s) / kSegments, y = 0.25f * float(k);
      c.pos.insert(c.pos.end(), {kRadius * std::cos(phi), y, kRadius * std::sin(phi)});
      c.nrm.insert(c.nrm.end(), {std::cos(phi), 0, std::sin(phi)});
      c.tan.insert(c.tan.end(), {-std::sin(phi), 0, std::cos(phi), -1});
      const float w = upper_weight(y);
      c.joints.insert(c.joints.end(), {0, 1, 0, 0});
      c.weights.insert(c.weights.end(), {(1 - w) * weight_scale, w * weight_scale, 0, 0});
    }
  for (int k = 0; k + 1 < kRings; ++k)
    for (int s = 0; s < kSegments; ++s) {
      const uint32_t a = uint32_t(k * kSegments + s), b = uint32_t(k * kSegments + (s + 1) % kSegments);
      c.idx.insert(c.idx.end(), {a, a + kSegments, b, b, a + kSegments, b + kSegments});
    }
  return c;
}

// v' = (1 − w) v + w (c + R_z(θ)(v − c)), c = (0, 1, 0): joint 1 turned by θ
// about z at its bind position, joint 0 at rest.
Vec3f bent(Vec3f v, float w, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  const double x = v.x, y = v.y - 1;
  const double rx = c * x - s * y, ry = s * x + c * y + 1;
  return {float((1 - w) * v.x + w * rx), float((1 - w) * v.y + w * ry), v.z};
}

// The shot both renders use: the camera at (0, 1, 5), a sun along −z.
const char* kShot =
    R"("cameras":[{"type":"perspective","perspective":{"yfov":0.8,"aspectRatio":1,"znear":0.01}}],)"
    R"("extensionsUsed":["KHR_lights_punctual","KHR_materials_specular"],)"
    R"("extensions":{"KHR_lights_punctual":{"lights":[{"type":"directional","intensity":3}]}},)"
    R"("materials":[{"pbrMetallicRoughness":{"baseColorFactor":[0.8,0.8,0.8,1],"metallicFactor":0},)"
    R"("extensions":{"KHR_materials_specular":{"specularFactor":0}}}],)";

// The skinned cylinder with an animation turning joint 1 by 90° over 1 s.
std::string skinned_gltf(float weight_scale = 1) {
  const Cylinder c = cylinder(weight_scale);
  GltfWriter g;
  const int pos = g.floats(c.pos, "VEC3", true), nrm = g.floats(c.nrm, "VEC3"), idx = g.uints(c.idx);
  const int jnt = g.ubytes(c.joints, "VEC4"), wgt = g.floats(c.weights, "VEC4"), tan = g.floats(c.tan, "VEC4");
  const int ibm = g.floats({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1,  //
                            1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1},
                           "MAT4");
  const float s = float(std::sin(M_PI / 4));
  const int times = g.floats({0, 1}, "SCALAR", true, 1), rot = g.floats({0, 0, 0, 1, 0, 0, s, s}, "VEC4");
  auto n = [](int i) { return std::to_string(i); };
  return g.json(std::string(kShot) + R"("scene":0,"scenes":[{"nodes":[0,1,3,4]}],)"
                R"("nodes":[{"mesh":0,"skin":0},{"children":[2]},{"translation":[0,1,0]},)"
                R"({"camera":0,"translation":[0,1,5]},{"extensions":{"KHR_lights_punctual":{"light":0}}}],)"
                R"("skins":[{"joints":[1,2],"inverseBindMatrices":)" + n(ibm) + "}]," +
                R"("meshes":[{"primitives":[{"attributes":{"POSITION":)" + n(pos) + R"(,"NORMAL":)" + n(nrm) +
                R"(,"TANGENT":)" + n(tan) + R"(,"JOINTS_0":)" + n(jnt) + R"(,"WEIGHTS_0":)" + n(wgt) + R"(},"indices":)" + n(idx) +
                R"(,"material":0}]}],)"
                R"("animations":[{"name":"bend","samplers":[{"input":)" + n(times) + R"(,"output":)" + n(rot) +
                R"(}],"channels":[{"sampler":0,"target":{"node":2,"path":"rotation"}}]}])");
}

// The same cylinder posed by hand at θ = 90° (closed form), no skin.
std::string posed_by_hand_gltf() {
  Cylinder c = cylinder();
  for (size_t v = 0; v < c.pos.size() / 3; ++v) {
    const Vec3f p{c.pos[3 * v], c.pos[3 * v + 1], c.pos[3 * v + 2]};
    const float w = upper_weight(p.y);
    const Vec3f q = bent(p, w, M_PI / 2);
    c.pos[3 * v] = q.x, c.pos[3 * v + 1] = q.y, c.pos[3 * v + 2] = q.z;
    // Normals: the blended linear part A = (1 − w) I + w R_z(90°) =
    // [[a, −b, 0], [b, a, 0], [0, 0, 1]] (a = 1 − w, b = w) has the cofactor
    // matrix [[a, −b, 0], [b, a, 0], [0, 0, a² + b²]] (the inverse transpose
    // times det A), which takes the rest normal to the skinned one.
    const double a = 1 - w, b = w;
    const double nx = c.nrm[3 * v], ny = c.nrm[3 * v + 1], nz = c.nrm[3 * v + 2];
    const double mx = a * nx - b * ny, my = b * nx + a * ny, mz = (a * a + b * b) * nz;
    const double l = std::sqrt(mx * mx + my * my + mz * mz);
    c.nrm[3 * v] = float(mx / l), c.nrm[3 * v + 1] = float(my / l), c.nrm[3 * v + 2] = float(mz / l);
    // Tangents: A itself, renormalised, w kept.
    const double tx = c.tan[4 * v], ty = c.tan[4 * v + 1], tz = c.tan[4 * v + 2];
    const double ux = a * tx - b * ty, uy = b * tx + a * ty, uz = tz, ul = std::sqrt(ux * ux + uy * uy + uz * uz);
    c.tan[4 * v] = float(ux / ul), c.tan[4 * v + 1] = float(uy / ul), c.tan[4 * v + 2] = float(uz / ul);
  }
  GltfWriter g;
  const int pos = g.floats(c.pos, "VEC3", true), nrm = g.floats(c.nrm, "VEC3"), idx = g.uints(c.idx);
  const int tan = g.floats(c.tan, "VEC4");
  auto n = [](int i) { return std::to_string(i); };
  return g.json(std::string(kShot) + R"("scene":0,"scenes":[{"nodes":[0,1,2]}],)"
                R"("nodes":[{"mesh":0},{"camera":0,"translation":[0,1,5]},)"
                R"({"extensions":{"KHR_lights_punctual":{"light":0}}}],)"
                R"("meshes":[{"primitives":[{"attributes":{"POSITION":)" + n(pos) + R"(,"NORMAL":)" + n(nrm) +
                R"(,"TANGENT":)" + n(tan) + R"(},"indices":)" + n(idx) + R"(,"material":0}]}])");
}

Film render(const std::string& path, double time, const prism::Uplifter& up, const std::string& out) {
  return run_render_job(prism::test::animation_test_job(path, 40, 40, 16, up, time, out)).film;
}

// Mean |Y_a − Y_b| over the image, relative to the mean Y of a.
double relative_difference(const Film& a, const Film& b) {
  double d = 0, m = 0;
  for (size_t i = 1; i < a.xyz.size(); i += 3) d += std::abs(a.xyz[i] - b.xyz[i]), m += a.xyz[i];
  return d / m;
}

}  // namespace

TEST_CASE("a two-bone cylinder bent 90 degrees has its vertices, normals and tangents where the joint matrices say") {
  prism::test::TempDir dir("skin");
  Scene scene = load_gltf(dir.write("skinned.gltf", skinned_gltf()));
  REQUIRE(scene.deformers.size() == 1);
  REQUIRE(scene.skins.size() == 1);
  const Deformer& d = scene.deformers[0];
  CHECK(scene.instances[size_t(d.instance)].deforms);
  const Cylinder rest = cylinder();
  for (double t : {0.0, 0.5, 1.0}) {
    pose_scene(scene, 0, t);
    const double theta = t * M_PI / 2;  // slerp from 0 to 90 degrees: linear in angle
    INFO("t = " << t);
    // A skinned mesh is placed by the identity (the node's transform is ignored).
    const Mat4& xf = scene.instances[size_t(d.instance)].to_world;
    for (int k = 0; k < 16; ++k) CHECK(xf.m[k] == (k % 5 == 0 ? 1.0 : 0.0));
    const MeshPrimitive& p = scene.meshes[size_t(d.mesh)].primitives[0];
    double worst = 0, worst_normal = 0, worst_tangent = 0;
    for (size_t v = 0; v < p.positions.size(); ++v) {
      const Vec3f r{rest.pos[3 * v], rest.pos[3 * v + 1], rest.pos[3 * v + 2]};
      const float w = upper_weight(r.y);
      const Vec3f want = bent(r, w, theta);
      worst = std::max(worst, double(length(p.positions[v] - want)));
      if (w == 0 || w == 1) {  // rigid rings: normal and tangent turn with their joint, w kept
        const double a = w * theta;
        const Vec3f n{float(std::cos(a) * rest.nrm[3 * v]), float(std::sin(a) * rest.nrm[3 * v]), rest.nrm[3 * v + 2]};
        worst_normal = std::max(worst_normal, double(length(p.normals[v] - n)));
        const Vec3f tv{float(std::cos(a) * rest.tan[4 * v]), float(std::sin(a) * rest.tan[4 * v]), rest.tan[4 * v + 2]};
        const Vec4f& got = p.tangents[v];
        worst_tangent = std::max(worst_tangent, double(length(Vec3f{got.x, got.y, got.z} - tv)));
        CHECK(got.w == -1);
      }
    }
    CHECK(worst < 1e-5);
    CHECK(worst_normal < 1e-5);
    CHECK(worst_tangent < 1e-5);
  }
  // The top ring at 90 degrees: (x, 2, z) -> (-1, 1 + x, z).
  const MeshPrimitive& p = scene.meshes[size_t(d.mesh)].primitives[0];
  const size_t top = size_t((kRings - 1) * kSegments);
  CHECK(p.positions[top].x == doctest::Approx(-1).epsilon(1e-6));
  CHECK(p.positions[top].y == doctest::Approx(1 + kRadius).epsilon(1e-6));
  // The BVH follows: a ray down the bent arm's axis at x = -0.5 hits it.
  RayTracer tracer(scene);
  Hit hit;
  CHECK(tracer.intersect(Ray{{-0.5f, 1.0f, 3.0f}, {0, 0, -1}}, hit));
  pose_scene(scene, 0, 0.0);
  tracer.update_transforms();  // refit to the straight cylinder: the arm is gone
  CHECK_FALSE(tracer.intersect(Ray{{-0.5f, 1.0f, 3.0f}, {0, 0, -1}}, hit));
  CHECK(tracer.intersect(Ray{{0.0f, 1.5f, 3.0f}, {0, 0, -1}}, hit));
}

TEST_CASE("skin weights that do not sum to 1 are normalised, with a warning") {
  prism::test::TempDir dir("skin_weights");
  Scene half = load_gltf(dir.write("half.gltf", skinned_gltf(0.5f)));
  Scene whole = load_gltf(dir.write("whole.gltf", skinned_gltf(1.0f)));
  bool warned = false;
  for (const std::string& w : half.warnings) warned |= w.find("do not sum to 1; normalised") != std::string::npos;
  CHECK(warned);
  for (const std::string& w : whole.warnings) CHECK(w.find("do not sum to 1") == std::string::npos);
  pose_scene(half, 0, 1.0);
  pose_scene(whole, 0, 1.0);
  const auto& a = half.meshes[size_t(half.deformers[0].mesh)].primitives[0].positions;
  const auto& b = whole.meshes[size_t(whole.deformers[0].mesh)].primitives[0].positions;
  double worst = 0;
  for (size_t v = 0; v < a.size(); ++v) worst = std::max(worst, double(length(a[v] - b[v])));
  CHECK(worst < 1e-6);
}

TEST_CASE("a skinned render agrees with the same mesh posed by hand") {
  prism::test::TempDir dir("skin_render");
  prism::test::SmoothUplifter up;
  const std::string skinned = dir.write("skinned.gltf", skinned_gltf());
  const std::string by_hand = dir.write("by_hand.gltf", posed_by_hand_gltf());
  const Film a = render(skinned, 1.0, up, (dir.path / "a.exr").string());
  const Film b = render(by_hand, NAN, up, (dir.path / "b.exr").string());
  const Film straight = render(skinned, 0.0, up, (dir.path / "c.exr").string());
  const double same = relative_difference(b, a), other = relative_difference(b, straight);
  INFO("skinned vs by hand " << same << ", straight vs by hand " << other);
  // The same seed through the same triangles up to float rounding (one is
  // an Embree instance, the other baked).
  CHECK(same < 1e-3);
  CHECK(other > 0.3);  // the comparison can fail
}

namespace {

// A quad with two morph targets: target 0 lifts vertex 2 by +z (and tilts
// its normal), target 1 lowers vertex 0 by -z. `weights` channel 0 -> (1, 0.5) over 1 s.
std::string morph_gltf(const std::string& mesh_weights, const std::string& node_weights) {
  GltfWriter g;
  const int pos = g.floats({-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0}, "VEC3", true);
  const int nrm = g.floats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3");
  const int tan = g.floats({1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1}, "VEC4");
  const int idx = g.uints({0, 1, 2, 0, 2, 3});
  const int t0 = g.floats({0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0}, "VEC3", true);
  const int dt0 = g.floats({0, 0, 0, 0, 0, 0, 0, 0, -0.5f, 0, 0, 0}, "VEC3");
  const int n0 = g.floats({0, 0, 0, 0, 0, 0, 0.5f, 0, 0, 0, 0, 0}, "VEC3");
  const int t1 = g.floats({0, 0, -1, 0, 0, 0, 0, 0, 0, 0, 0, 0}, "VEC3", true);
  const int times = g.floats({0, 1}, "SCALAR", true, 1), w = g.floats({0, 0, 1, 0.5f}, "SCALAR");
  auto n = [](int i) { return std::to_string(i); };
  return g.json(R"("scene":0,"scenes":[{"nodes":[0,1]}],)"
                R"("cameras":[{"type":"perspective","perspective":{"yfov":0.8,"aspectRatio":1,"znear":0.01}}],)"
                R"("nodes":[{"mesh":0)" + node_weights + R"(},{"camera":0,"translation":[0.3,0.2,5]}],)"
                R"("meshes":[{"primitives":[{"attributes":{"POSITION":)" + n(pos) + R"(,"NORMAL":)" + n(nrm) +
                R"(,"TANGENT":)" + n(tan) + R"(},"indices":)" + n(idx) + R"(,"targets":[{"POSITION":)" + n(t0) +
                R"(,"NORMAL":)" + n(n0) + R"(,"TANGENT":)" + n(dt0) +
                R"(},{"POSITION":)" + n(t1) + R"(}]}])" + mesh_weights + R"(}],)"
                R"("animations":[{"samplers":[{"input":)" + n(times) + R"(,"output":)" + n(w) +
                R"(}],"channels":[{"sampler":0,"target":{"node":0,"path":"weights"}}]}])");
}

}  // namespace

TEST_CASE("morph targets: positions, normals and tangents at weights 0, 0.5 and 1; default weights of the mesh and the node") {
  prism::test::TempDir dir("morph");
  Scene s = load_gltf(dir.write("morph.gltf", morph_gltf(R"(,"weights":[0.5,0])", "")));
  REQUIRE(s.deformers.size() == 1);
  const Deformer& d = s.deformers[0];
  const MeshPrimitive& p = s.meshes[size_t(d.mesh)].primitives[0];
  // At rest: the mesh's weights (0.5, 0).
  CHECK(p.positions[2].z == doctest::Approx(0.5));
  CHECK(p.positions[0].z == doctest::Approx(0));
  for (double t : {0.0, 0.5, 1.0}) {
    pose_scene(s, 0, t);
    INFO("t = " << t);
    CHECK(p.positions[2].z == doctest::Approx(t));         // w0 = t
    CHECK(p.positions[0].z == doctest::Approx(-0.5 * t));  // w1 = t / 2
    CHECK(p.positions[1].z == 0);
    // The normal: normalize((0, 0, 1) + t (0.5, 0, 0)).
    const double l = std::sqrt(1 + 0.25 * t * t);
    CHECK(p.normals[2].x == doctest::Approx(0.5 * t / l));
    CHECK(p.normals[2].z == doctest::Approx(1 / l));
    // The tangent: normalize((1, 0, 0) + t (0, 0, -0.5)), handedness kept.
    CHECK(p.tangents[2].x == doctest::Approx(1 / l));
    CHECK(p.tangents[2].z == doctest::Approx(-0.5 * t / l));
    CHECK(p.tangents[2].w == 1);
  }
  // The node's own weights replace the mesh's.
  Scene own = load_gltf(dir.write("own.gltf", morph_gltf(R"(,"weights":[0.5,0])", R"(,"weights":[0.25,1])")));
  const MeshPrimitive& q = own.meshes[size_t(own.deformers[0].mesh)].primitives[0];
  CHECK(q.positions[2].z == doctest::Approx(0.25));
  CHECK(q.positions[0].z == doctest::Approx(-1));
}

TEST_CASE("animated morph weights through a sequence: each frame equals its own render, and frames differ") {
  prism::test::TempDir dir("morph_seq");
  prism::test::SmoothUplifter up;
  RenderJob job;
  job.scene_path = dir.write("morph.gltf", morph_gltf("", ""));
  job.settings.width = 24, job.settings.height = 24;
  job.settings.spp = 4;
  job.settings.threads = 2;
  job.uplifter_override = &up;
  job.png = false;
  std::vector<FrameRequest> frames;
  for (double t : {0.0, 0.5, 1.0}) frames.push_back({t, (dir.path / ("f" + std::to_string(frames.size()) + ".exr")).string()});
  std::vector<Film> films;
  run_render_sequence(job, frames, [&](size_t, const RenderOutcome& out) { films.push_back(out.film); });
  REQUIRE(films.size() == 3);
  for (size_t i = 0; i < frames.size(); ++i) {
    RenderJob one = job;
    one.frame_time = frames[i].time;
    one.output = (dir.path / "one.exr").string();
    CHECK(run_render_job(one).film.xyz == films[i].xyz);
  }
  CHECK(films[0].xyz != films[1].xyz);
  CHECK(films[1].xyz != films[2].xyz);
}

TEST_CASE("a large emitter that deforms per frame is never skipped by its own shadow rays") {
  // A convex emissive sphere would get a shadow-ray mask bit (mesh_topology.h);
  // skinned to a moving joint it may stop being convex, so it must not.
  const prism::test::TestMesh m = prism::test::uv_sphere(1, 64, 40);  // 5120 triangles: above kMinShadowSkipTriangles
  const size_t nv = m.positions.size() / 3;
  GltfWriter g;
  const int pos = g.floats(m.positions, "VEC3", true), nrm = g.floats(m.normals, "VEC3"), idx = g.uints(m.indices);
  const int jnt = g.ubytes(std::vector<uint8_t>(4 * nv, 0), "VEC4");
  std::vector<float> w(4 * nv, 0.0f);
  for (size_t v = 0; v < nv; ++v) w[4 * v] = 1;
  const int wgt = g.floats(w, "VEC4");
  const int times = g.floats({0, 1}, "SCALAR", true, 1), tr = g.floats({0, 0, 0, 0, 1, 0}, "VEC3");
  auto n = [](int i) { return std::to_string(i); };
  auto gltf = [&](bool animated) {
    return g.json(R"("scene":0,"scenes":[{"nodes":[0,1]}],"nodes":[{"mesh":0,"skin":0},{}],"skins":[{"joints":[1]}],)"
                  R"("materials":[{"emissiveFactor":[1,1,1]}],)"
                  R"("meshes":[{"primitives":[{"attributes":{"POSITION":)" + n(pos) + R"(,"NORMAL":)" + n(nrm) +
                  R"(,"JOINTS_0":)" + n(jnt) + R"(,"WEIGHTS_0":)" + n(wgt) + R"(},"indices":)" + n(idx) +
                  R"(,"material":0}]}])" +
                  (animated ? R"(,"animations":[{"samplers":[{"input":)" + n(times) + R"(,"output":)" + n(tr) +
                                  R"(}],"channels":[{"sampler":0,"target":{"node":1,"path":"translation"}}]}])"
                            : std::string()));
  };
  prism::test::TempDir dir("skin_emitter");
  const Scene still = load_gltf(dir.write("still.gltf", gltf(false)));
  const Scene moving = load_gltf(dir.write("moving.gltf", gltf(true)));
  REQUIRE(still.deformers.size() == 1);
  REQUIRE(moving.deformers.size() == 1);
  // The control: the same sphere with a still skin keeps its bit.
  CHECK(still.instances[size_t(still.deformers[0].instance)].shadow_bit != 0);
  CHECK(moving.instances[size_t(moving.deformers[0].instance)].deforms);
  CHECK(moving.instances[size_t(moving.deformers[0].instance)].shadow_bit == 0);
  CHECK(moving.meshes[size_t(moving.deformers[0].mesh)].self_shadow == SelfShadow::Possible);
}
