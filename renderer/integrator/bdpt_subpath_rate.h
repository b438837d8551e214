#pragma once
// How often bidirectional path tracing traces a light subpath
// (bdpt_integrator.h; docs/bdpt.md, "Sparse light subpaths").
//
// The strategies with s >= 2 light vertices (light tracing, t = 1, and the
// connections of light vertices to camera vertices) are what bdpt adds to a
// path tracer. They pay where light reaches a diffuse surface over smooth
// ones: caustics, which only a subpath from the light samples well. Where
// no surface can focus light, the camera's strategies (s = 0: a camera
// path that hits the light; s = 1: next-event estimation) already sample
// every path with finite variance, and the light subpath costs about half
// of a bdpt sample for a few per cent of its variance (Cornell box,
// DamagedHelmet under a sky: docs/measurements/bdpt.md). There a light
// subpath is traced with probability q per camera sample. Its strategies'
// pdfs carry q (in their MIS weights and as 1/q on their contributions),
// so the estimator stays unbiased with weights that sum to 1.
//
// q is a function of the scene's materials alone, so it is the same for
// every sample, thread count, pass and split: 1 when some material is
// smooth (roughness factor <= kSmoothRoughness) and refracts
// (transmission > 0) or is a metal (metallic > 0), else kSparseRate. Only
// the factors count: a roughness texture that makes a metal smooth in
// places does not (bdpt stays unbiased there; its reflective caustics are
// noisier). Smooth dielectric reflection (F0 ~ 4%) and clear coats count as
// rough: their caustics are faint.
#include "renderer/scene/scene.h"

namespace prism::render {

constexpr float kSparseRate = 0.1f;
constexpr float kSmoothRoughness = 0.3f;

// Whether a material can throw a caustic a camera path finds badly.
inline bool focuses_light(const Material& m) {
  if (m.is_emissive() || m.roughness > kSmoothRoughness) return false;
  return m.transmission > 0 || m.metallic > 0;
}

// q: the probability of tracing a light subpath per camera sample.
inline float light_subpath_rate(const Scene& scene) {
  for (const Material& m : scene.materials)
    if (focuses_light(m)) return 1.0f;
  return kSparseRate;
}

}  // namespace prism::render
