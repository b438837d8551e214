#pragma once
// The lights as the origins of light subpaths (bidirectional path tracing,
// bdpt_integrator.h): pbrt-v4's Light::SampleLe / PDF_Le for prism's lights.
//
// One selection pmf serves every strategy that starts a path on a light:
// the light subpath's first vertex, the s = 1 connection (next-event
// estimation inside BDPT) and the reverse pdf of an emitter a camera
// subpath hits, so the MIS weights of all strategies are computed from the
// same numbers (any consistent choice keeps the estimator unbiased; this
// one is LightSet's shares without its spatial BVH, which needs a
// receiver): the infinite lights (environment, each directional light)
// 1 / (infinite + 1) each, the rest (point and spot lights, emissive
// triangles) share the remaining part by power, with LightSet's power
// estimates (4π I max(colour); area × luminance × π, × 2 double-sided).
//
// Emission sampling: a triangle uniformly by area, then cosine-weighted
// about its normal (a double-sided one picks its side with probability
// 1/2); a point light uniformly over the sphere, a spot light uniformly in
// its outer cone; the environment and directional lights a direction (the
// map's distribution, or uniform over the sphere for the uniform sky) and
// a point on the disk of the scene's bounding sphere facing it (pbrt's
// convention for infinite lights: their vertex pdf is the direction's, the
// next vertex's the disk's 1/(πR²) projected).
//
// Aimed emission (caustics): when the scene has smooth transmissive
// surfaces (glass, liquids: transmission > 0, roughness <= 0.3), triangle
// and punctual lights draw their light subpaths' directions from a
// mixture: with probability 1 - a their own distribution above, else
// uniformly in the cone that one of the target cells subtends from the
// light point (the cells: a grid of at most 4 along the longest side of
// the surfaces' bounds, each occupied cell a bounding sphere, chosen
// uniformly; the whole sphere of directions from inside one). pdf_direction() is the mixture's density, so every
// strategy's weight sees the density the light subpaths were drawn from.
// A direction the light does not emit into (behind a single-sided
// triangle, outside a spot's cone) ends the subpath (Le = 0 there). The
// photon map's "projection map" idea (Jensen 2001, 9.2) as an unbiased
// one-sample mixture.
//
// The aimed share a is each light's own (each emissive triangle's, each
// punctual light's), fixed at construction from geometry alone, so it is
// deterministic and the same for sampling and every pdf: f, the share of
// the light's own emission that already heads into the cells' cones (from
// the triangle's centroid or the light's position, by a fixed stratified
// set of aimed directions: E_aim[own / aim]), and g, the share of aimed
// directions the light emits into at all (0 behind a single-sided lamp,
// outside a spot's cone). a = kAimMax × g × max(0, 1 - f / kAimFull): a
// light whose own emission already sends a large share at the glass gains
// little from aiming and pays for it in work per sample (the liquid in
// glass: docs/measurements/bdpt.md), a small distant target gains the
// most. Below kAimMin the share is 0.
//
// Lights are assumed outside every medium, like the camera.
#include <vector>

#include "renderer/lights/light_set.h"

namespace prism::render {

class EnvironmentMap;

class BdptLights {
 public:
  enum Kind : uint8_t { kNone, kEnvironment, kDirectional, kPunctual, kTriangle };
  struct Ref {
    Kind kind = kNone;
    int index = 0;  // kDirectional / kPunctual: scene light; kTriangle: into tris_
  };
  BdptLights(const Scene& scene, const LightSet& lights, const SpectralContext& ctx, const EnvironmentMap* env_map);

  bool empty() const { return p_bvh_ == 0 && infinite_ == 0; }
  // A light by u: its reference and pmf (false: none).
  bool choose(float u, Ref& ref, float& pmf) const;
  float pmf_environment() const { return p_env_; }
  // The pmf of the emissive triangle a ray hit (0: not a light here).
  float pmf_triangle(int instance, int primitive, uint32_t tri) const;
  bool is_delta(const Ref& r) const { return r.kind == kDirectional || r.kind == kPunctual; }

  // The environment: radiance along d towards -d (LightSet::environment),
  // and the direction density of light subpaths / connections.
  bool has_environment() const { return p_env_ > 0; }
  Spectral environment(const Vec3f& d, const Wavelengths& wl, const Spectral& E) const {
    return lights_.environment(d, wl, E);
  }
  float environment_pdf(const Vec3f& d) const;
  Vec3f sample_environment(float u1, float u2, float& pdf) const;
  Vec3f scene_center() const { return center_; }
  float scene_radius() const { return radius_; }

  // A point on a light for a connection (s = 1) or a light subpath's start.
  struct Point {
    Vec3f p, n;          // n: surface lights' normal (front face), else 0
    Vec3f d;             // infinite lights: the direction the light travels (-towards the light)
    Spectral Le;         // radiance (triangle, environment), intensity (punctual), irradiance (directional)
    float pdf_pos = 0;   // area density (triangle), 1 (punctual), disk density (infinite)
    bool infinite = false, delta_position = false, delta_direction = false;
    bool double_sided = false;
    int instance = -1, primitive = -1;  // triangle lights
    // What Le is made of, for compare's other channels and illuminants
    // (bdpt_lanes.h): emitted_spectrum(ctx, rgb, scale, wl,
    // emitter_emission(spectral, spectrum, wl, E)) × emission_factor().
    // Emissive RGB (scale 1) or the lamp's colour and intensity; not for
    // the environment.
    float rgb[3] = {0, 0, 0};
    float scale = 0;
    int spectrum = -1;
  };
  // The light's point for a receiver (s = 1): triangles by area (u1, u2).
  // False only where the light has no point there or its colour is black:
  // a Le black at the 4 wavelengths is a sample (other channels and
  // illuminants of compare's lanes may see it; the caller checks).
  bool sample_point(const Ref& r, float u1, float u2, const Wavelengths& wl, const Spectral& E, Point& out) const;
  // Emitted towards unit w from a triangle point (0 behind a single-sided one).
  Spectral triangle_Le(const Point& pt, const Vec3f& w, const Wavelengths& wl, const Spectral& E) const;
  // Punctual emission towards unit w (leaving the light) at distance dist:
  // intensity × the spot falloff × the range window.
  Spectral punctual_Le(const Ref& r, const Vec3f& w, float dist, const Wavelengths& wl, const Spectral& E) const;
  // What triangle_Le and punctual_Le multiply the point's emitted spectrum
  // by towards unit w (leaving the light) at distance dist: 0 behind a
  // single-sided triangle, a spot's falloff × the range window, else 1.
  float emission_factor(const Ref& r, const Point& pt, const Vec3f& w, float dist) const;
  // Direction density of light subpaths leaving the point along unit w
  // (solid angle; 1 for a delta direction).
  float pdf_direction(const Ref& r, const Point& pt, const Vec3f& w) const;
  // A light subpath's first ray: point (u1, u2), direction (u3, u4, u5);
  // Le already as it leaves (spot falloff in it), pdf_dir its density.
  // u6 chooses between the light's own directions and the aimed cone.
  // As sample_point, a black Le is returned (the caller checks).
  bool sample_Le(const Ref& r, float u1, float u2, float u3, float u4, float u5, float u6, const Wavelengths& wl,
                 const Spectral& E, Point& pt, Vec3f& dir, float& pdf_dir) const;
  // The direction density of an emissive triangle's light subpaths at p
  // (normal n, the front face's) along unit w: what pdf_direction gives for
  // a triangle point.
  // share: the triangle's aimed share (aim_share_triangle).
  float pdf_triangle_direction(const Vec3f& p, const Vec3f& n, bool double_sided, const Vec3f& w, float share) const;
  bool aims() const { return aims_; }
  // The aimed share a of a light (header) / of the emissive triangle a ray hit.
  float aim_share(const Ref& r) const;
  float aim_share_triangle(int instance, int primitive, uint32_t tri) const;

 private:
  struct Tri {
    int instance, primitive;
    uint32_t tri;
    bool double_sided;
  };
  const Scene& scene_;
  const LightSet& lights_;
  SpectralContext ctx_;
  const EnvironmentMap* env_map_;
  float p_env_ = 0, p_directional_ = 0, p_bvh_ = 0;
  int infinite_ = 0;
  std::vector<int> directional_, punctual_;
  std::vector<Tri> tris_;
  std::vector<double> cdf_;   // over punctual_ then tris_, inclusive
  std::vector<float> pmf_;    // the same lights' power pmf
  std::vector<std::vector<int>> tri_base_;  // (instance, primitive) -> first index into tris_, or -1
  Vec3f center_;
  float radius_ = 1;
  // Aimed emission: each light's share (over punctual_ then tris_, as
  // pmf_; 0: not aimed) and the cells' spheres, each of weight 1 / their
  // number.
  static constexpr int kAimCells = 4;  // cells along the targets' longest side
  static constexpr float kAimMax = 0.5f, kAimFull = 0.1f, kAimMin = 0.02f;
  struct AimCell {
    Vec3f c;
    float r;
  };
  bool aims_ = false;
  std::vector<float> aim_share_;
  std::vector<int> punctual_slot_;  // scene light -> index into punctual_, or -1
  std::vector<AimCell> aim_cells_;
  void build_aim(const Scene& scene);
  void choose_aim_shares();
  float aim_pdf(const Vec3f& p, const Vec3f& w) const;  // the cones' mixture density at p along w
  bool aim_sample(const Vec3f& p, float u0, float u1, float u2, Vec3f& w) const;
  float mix(float own, const Vec3f& p, const Vec3f& w, float a) const {
    return a > 0 ? (1 - a) * own + a * aim_pdf(p, w) : own;
  }
};

}  // namespace prism::render
