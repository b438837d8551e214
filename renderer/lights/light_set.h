#pragma once
// The lights next-event estimation can sample: KHR_lights_punctual lights,
// emissive triangles, and the environment (uniform radiance of the chosen
// illuminant, or an equirectangular map, renderer/lights/environment_map.h).
//
// Selection (pbrt-v4's BVHLightSampler): the infinite lights (the
// environment, each directional light) and the light BVH over all other
// lights (point and spot lights, emissive triangles) share u0 equally:
// 1 / (infinite lights + 1 if the BVH is not empty) each. Inside the BVH a
// light is picked by spatial importance (renderer/lights/light_bvh.h) or, with
// LightSelection::Power, by power alone (for comparison). A triangle is
// then sampled uniformly by area; the environment map by its texel
// distribution, the uniform environment cosine-weighted about the normal.
// The pdf used for MIS of a BSDF-sampled hit is exactly this selection pmf
// × the area/solid-angle pdf.
//
// Units: spectra are the illuminant's unit-luminance SPD E(λ) times the
// photometric quantity: a point light of I cd gives radiant intensity I·E(λ),
// a directional light of L lux gives irradiance L·E(λ), an emissive surface
// of emissive rgb e gives radiance E(λ)·max(e)·uplift(e/max(e)), the
// uniform environment radiance env_strength·E(λ) (a white diffuser under
// it has Y = env_strength), an environment-map texel of rgb t radiance
// E(λ)·strength·max(t)·uplift(t/max(t)) (luminance in nits when the map's
// Y is).
#include <string>
#include <vector>

#include "renderer/lights/light_bvh.h"
#include "renderer/shading/material.h"
#include "renderer/scene/scene.h"

namespace prism::render {

struct LightSample {
  Vec3f wi;             // unit, from the shading point to the light
  float distance = 0;   // INFINITY for directional / environment
  Spectral Li;          // incident radiance (or irradiance-like for delta lights)
  float pdf = 0;        // selection × solid-angle pdf; for delta lights the selection pmf
  bool delta = false;   // punctual: no MIS
  // The shadow ray's Embree mask: all bits, or ~Instance::shadow_bit when
  // the light's own mesh cannot block the segment (mesh_topology.h).
  uint32_t shadow_mask = ~0u;
  // Left by sample_direction() for resolve(): Li = emitted_spectrum(rgb,
  // scale) × factor[0] × factor[1] (an uplift), when `pending`.
  bool pending = false;
  float rgb[3] = {0, 0, 0};
  float scale = 0, factor[2] = {1, 1};
  // The emitter's own SPD (scene/spectral_inputs.h; -1: the illuminant's),
  // and a spectral environment map's texel spectra (resolved at wi).
  int spectrum = -1;
  bool env_spectral = false;
};

class EnvironmentMap;

enum class LightSelection : uint8_t { Bvh, Power };
// "bvh" | "power" (any case); throws prism::Error naming --light-sampler.
LightSelection parse_light_selection(const std::string& name);

class LightSet {
 public:
  // env_map (optional, outlives the set): the environment's radiance
  // (strength and rotation applied by the map); env_strength then only
  // gates it. env_hidden: camera rays that escape see black.
  // viewer (optional): the camera's position. A double-sided, opaque,
  // closed convex emitter of a large mesh (SelfShadow NeverFacingOut /
  // NeverFacingIn) with the viewer outside its bounds shows no path its
  // inner side: no ray from outside can pass its opaque shell. Its
  // triangles then enter the light BVH one-sided, facing out, so that a
  // receiver outside draws none behind the body (a Blender UV sphere's
  // default: docs/measurements/light-sampling.md, "Blender's sphere").
  LightSet(const Scene& scene, const SpectralContext& ctx, bool environment, float env_strength,
           const EnvironmentMap* env_map = nullptr, bool env_hidden = false,
           LightSelection selection = LightSelection::Bvh, const Vec3f* viewer = nullptr);

  // p: shading point, n: geometric normal on the side of the viewer (the
  // environment is sampled cosine-weighted around it).
  // E: unit_emission(ctx, wl) (constant along a path).
  bool sample(const Vec3f& p, const Vec3f& n, const Wavelengths& wl, const Spectral& E, float u0, float u1,
              float u2, LightSample& out) const {
    return sample_direction(p, n, wl, E, u0, u1, u2, out) && resolve(out, wl, E);
  }
  // sample() in two steps, so that a sample the BSDF or the shadow ray
  // discards costs no uplift: sample_direction() sets everything but Li
  // when Li needs an uplift (emissive triangles, punctual lights) and
  // returns false where sample() does, except for a non-black emissive RGB
  // whose spectrum at the 4 wavelengths is black, which resolve() (Li,
  // false when black) catches. Both together give sample()'s values exactly.
  bool sample_direction(const Vec3f& p, const Vec3f& n, const Wavelengths& wl, const Spectral& E, float u0,
                        float u1, float u2, LightSample& out) const {
    return sample_direction(choose(p, n, u0), p, n, wl, E, u1, u2, out);
  }
  bool resolve(LightSample& s, const Wavelengths& wl, const Spectral& E) const;

  // sample_direction() in two steps. choose() takes the light's share and
  // its BVH descent (u0) and asks for the chosen record's cache line, so
  // that a caller can shade the point while it arrives: a dense emissive
  // mesh's triangles are drawn at random from megabytes of records, one
  // cache miss per sample. sample_direction(choice, ...) with the same p and
  // n completes it, with sample_direction()'s values exactly.
  // A BVH light chosen for (p, n): punctual_[punctual], or the triangle
  // of record tris_[tri]; with its selection pmf.
  struct BvhChoice {
    int punctual = -1, tri = -1;
    float pmf = 0;
  };
  struct Choice {
    enum Kind : uint8_t { kNone, kEnvironment, kDirectional, kBvh } kind = kNone;
    int directional = 0;     // kDirectional: directional_[directional]
    LightBvh::Descent leaf;  // kBvh, BVH selection: the leaf, its alias table still to draw
    BvhChoice light;         // kBvh, power selection: the light
  };
  Choice choose(const Vec3f& p, const Vec3f& n, float u0) const;
  bool sample_direction(const Choice& c, const Vec3f& p, const Vec3f& n, const Wavelengths& wl, const Spectral& E,
                        float u1, float u2, LightSample& out) const;

  // MIS pdfs of directions the BSDF found from a point p_ref with normal
  // n_ref (the p and n given to sample()).
  float pdf_environment(const Vec3f& n, const Vec3f& wi) const;
  float pdf_triangle(int instance, int primitive, uint32_t tri, const Vec3f& p_ref, const Vec3f& n_ref,
                     const SurfacePoint& sl) const;

  bool has_environment() const { return env_; }
  // The environment map lighting the scene (null: none, or the uniform one).
  const EnvironmentMap* environment_map() const { return env_ ? env_map_ : nullptr; }
  // Whether a camera ray that escapes sees the environment (--env-hidden).
  bool environment_visible() const { return env_ && !env_hidden_; }
  // Radiance of the environment arriving along -d (d: the ray direction).
  Spectral environment(const Vec3f& d, const Wavelengths& wl, const Spectral& E) const;
  // The environment's mean luminance over the sphere (0: none), for
  // selection by power (bidirectional path tracing's light subpaths).
  float environment_mean_luminance() const;
  size_t triangle_count() const { return triangles_; }
  // Selection pmf of BVH light i (punctual point/spot lights first, then
  // triangles) for a receiver (p, n), and the count (for tests).
  size_t bvh_light_count() const { return bvh_power_.size(); }
  float bvh_light_pmf(const Vec3f& p, const Vec3f& n, int i) const;
  float bvh_share() const { return p_bvh_; }

 private:
  // A BVH light for (p, n) in two steps: the descent (or power's search),
  // then the leaf's alias table.
  bool start_bvh(const Vec3f& p, const Vec3f& n, float u, Choice& c) const;
  void finish_bvh(const Choice& c, BvhChoice& out) const;
  bool sample_triangle(size_t k, const Vec3f& p, float pmf, float u1, float u2, LightSample& out) const;
  bool sample_punctual(const PunctualLight& L, const Vec3f& p, float pmf, LightSample& out) const;
  const Scene& scene_;
  SpectralContext ctx_;
  bool env_;
  float env_strength_;
  const EnvironmentMap* env_map_;
  bool env_hidden_;
  LightSelection selection_;
  float p_env_ = 0, p_directional_ = 0, p_bvh_ = 0;  // per infinite light; the BVH's share
  std::vector<int> directional_;  // scene light indices
  std::vector<int> punctual_;     // BVH lights [0, size): scene light indices of point / spot lights
  // A BVH light slot in one cache line: an emissive triangle in world
  // space with all that sampling it needs (surface_point only for an
  // emissive texture), and the slot's entry of its leaf's alias table. A
  // dense emissive mesh's triangles are drawn at random; this way a draw
  // costs one cache miss (two when the alias table redirects), not one for
  // the table and one for the triangle.
  struct alignas(64) TriLight {
    Vec3f p0, e1, e2;     // p0 + b1 e1 + b2 e2: e1, e2 as surface_point's edges
    int32_t emitter = 0;  // index into emitters_; -1 - k: punctual_[k]
    uint32_t tri = 0;
    float q = 1;          // alias (LightBvh::alias): keep when frac(u·count) < q,
    int32_t other = 0;    // else slot `other`
    float share = 0;      // the light's probability inside its leaf
  };
  // What the triangles of one emissive primitive share.
  struct Emitter {
    float rgb[3];  // emissive factor × strength (textured: × the texture at the point)
    int instance, primitive;
    bool double_sided, textured;
    bool mirrored;  // the instance mirrors: the front face is -e1 × e2
    SelfShadow self_shadow;  // of its mesh
    uint32_t shadow_bit;     // of its instance
    // A closed convex mesh (self_shadow NeverFacingOut / NeverFacingIn):
    // its instance's world bounds, a little enlarged. A receiver outside
    // them is outside the body, so a triangle whose inner side faces it is
    // hidden behind the body's near side (sample_triangle).
    Bounds3f body;
    // Double-sided with an opaque shell: its near side blocks every ray to
    // its far side (sample_triangle skips those rays).
    bool blocks_far_side = false;
    int spectrum = -1;  // Material::emission_spectrum
  };
  std::vector<Emitter> emitters_;
  // Power selection: triangle k is BVH light punctual_.size() + k. Light
  // BVH: in the BVH's leaf order (slot s holds light order()[s], unused for
  // punctual slots), so that the triangles of a leaf are sampled from
  // neighbouring memory.
  std::vector<TriLight> tris_;
  size_t triangles_ = 0;
  LightBvh bvh_;
  std::vector<float> bvh_power_;       // power pmf, per light
  // LightSelection::Power: inclusive prefix sums of power over the lights
  // with power > 0, and those lights' indices.
  std::vector<double> power_cdf_;
  std::vector<int32_t> power_light_;
  // (instance, primitive) -> first index into tris_, or -1
  std::vector<std::vector<int>> tri_base_;
};

}  // namespace prism::render
