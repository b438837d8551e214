#pragma once
// The lights as the origins of light subpaths (bidirectional path tracing,
// bdpt_integrator.h): pbrt-v4's Light::SampleLe / PDF_Le for prism's lights.
//
// One selection pmf serves every strategy that starts a path on a light:
// the light subpath's first vertex, the s = 1 connection (next-event
// estimation inside BDPT) and the reverse pdf of an emitter a camera
// subpath hits, so the MIS weights of all strategies are computed from the
// same numbers (any consistent choice keeps the estimator unbiased). The
// classes of lights: the environment, the directional lights together,
// the rest (local lights). Without local lights each class gets LightSet's
// robust share, 1 / (classes). With them an infinite class gets the
// smaller of that and a defensive mixture, 1 - kRobust by power (pbrt-v4's
// PowerLightSampler and its estimates for infinite lights: 4π² R² × the
// environment's mean luminance, π R² × a directional light's illuminance,
// R the scene's bounding radius) and kRobust by the robust share; the
// local lights get the rest. So a dim environment around a lamp (the
// prism spectrum's room, 0.03) no longer takes half the light subpaths
// (which never reach the caustic: docs/measurements/bdpt.md), and a
// bright sky never takes more than its robust share from the lamps (a spot
// light under a sky would get a tenth of the samples by power). Within the
// local lights by power with LightSet's estimates (4π I max(colour); area
// × luminance × π, × 2 double-sided); directional lights equally.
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
// mixture: with probability 1 - a their own distribution above, else the
// aimed density of AimTargets (bdpt_aim.h): cones towards cells of those
// surfaces, weighted per light group (a punctual light, the triangles of
// one emissive mesh primitive) by the visibility the light has of them,
// traced once at construction (with a RayTracer; without one, the coarse
// cells uniformly). pdf_direction() is the mixture's density, so every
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
// quadrature of the aimed density: E_aim[own / aim]), and g, the share of
// aimed directions the light emits into at all (0 behind a single-sided
// lamp, outside a spot's cone). a = kAimMax × g × max(0, 1 - f' / kAimFull)
// with f' = f o / (f + o) when the light's group traced its visibility
// (else f' = f), o the share of the group's own emission whose first hit
// scatters (a surface neither a target nor absorbing; not the sky): a
// light whose own emission already sends a large share at the glass gains
// little from aiming and pays for it in work per sample and in fewer
// subpaths for the rest of its light (the liquid in glass:
// docs/measurements/bdpt.md), a small distant target gains the most, and
// where the rest of its light scatters nothing (o ≈ 0: a lamp in a black
// channel, the prism spectrum) aiming costs that rest nothing. Below
// kAimMin the share is 0.
//
// Lights are assumed outside every medium, like the camera.
#include <vector>

#include "renderer/integrator/bdpt_aim.h"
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
  // tracer (optional): the aimed cells are weighted by visibility through it.
  BdptLights(const Scene& scene, const LightSet& lights, const SpectralContext& ctx, const EnvironmentMap* env_map,
             const RayTracer* tracer = nullptr);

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
  // A light's aiming: its share a (header) and its group of AimTargets.
  struct Aim {
    float share = 0;
    int group = -1;
  };
  // The direction density of an emissive triangle's light subpaths at p
  // (normal n, the front face's) along unit w: what pdf_direction gives for
  // a triangle point. aim: the triangle's (aim_triangle).
  float pdf_triangle_direction(const Vec3f& p, const Vec3f& n, bool double_sided, const Vec3f& w, const Aim& aim) const;
  bool aims() const { return aims_; }
  // The aimed share a of a light (header); the aiming of the emissive triangle a ray hit.
  float aim_share(const Ref& r) const { return aim_of(r).share; }
  Aim aim_of(const Ref& r) const;
  Aim aim_triangle(int instance, int primitive, uint32_t tri) const;
  const AimTargets& aim_targets() const { return targets_; }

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
  static constexpr float kRobust = 0.1f;  // the robust shares' part of the selection pmf
  // Aimed emission: each light's share and group (over punctual_ then
  // tris_, as pmf_; share 0: not aimed).
  static constexpr float kAimMax = 0.5f, kAimFull = 0.1f, kAimMin = 0.02f;
  static constexpr int kAimPoints = 16;  // points of a triangle group tracing its visibility
  bool aims_ = false;
  std::vector<Aim> aim_;
  // Per group of targets_: o, the share of its own emission whose first
  // hit scatters (not a target, not absorbing, not the sky); -1 unknown.
  std::vector<float> group_other_;
  void trace_other(const Scene& scene, const RayTracer& tracer, int group, const std::vector<AimTargets::Origin>& points,
                   const PunctualLight* light);
  std::vector<int> punctual_slot_;  // scene light -> index into punctual_, or -1
  AimTargets targets_;
  void build_aim(const Scene& scene, const RayTracer* tracer);
  void choose_aim_shares();
  float mix(float own, const Vec3f& p, const Vec3f& w, const Aim& a) const {
    return a.share > 0 ? (1 - a.share) * own + a.share * targets_.pdf(a.group, p, w) : own;
  }
};

}  // namespace prism::render
