#pragma once
// Arbitrary output variables (issue 17): a separate first-hit pass, not part
// of the path loop. Per pixel it replays the beauty pass's camera samples
// (PixelSampler(seed, pixel, k), the same jitter and hero wavelength), finds
// each camera ray's first hit through the RayTracer (the same alpha / back-
// face filters) and shades it with `shade()` (the same textures, vertex
// colours and normal mapping), then averages per pixel. Deterministic for
// any thread count, and a pure function of (seed, pixel, samples). The means
// run over samples [0, spp); partial renders (partial_exr.h) would need the
// per-range sums and hit counts instead (not done yet).
//
// Layers (EXR channel names as Blender / Nuke / OIDN name them):
//   albedo.R/G/B  base colour × texture × vertex colour, linear RGB of the
//                 output space (denoiser albedo); mean over all samples, 0 for
//                 samples that hit nothing
//   N.X/Y/Z       world-space shading normal (normal-mapped, facing the
//                 camera); mean over all samples, not renormalised
//   Z             planar depth along the view direction; mean over the
//                 samples that hit, 1e10 where none did (Blender's background)
//   P.X/Y/Z       world-space position; mean over the hits, 0 where none
//   UV.U/V        TEXCOORD_0; mean over the hits, 0 where none
//   IndexMA.X     material index (glTF order; -1: nothing hit or the default
//                 material); the most frequent over the samples (ties: the
//                 smaller); names in the header as string attributes
//                 `material.<id>`
//   IndexOB.X     instance index (a mesh placed in the world), the same way;
//                 names `instance.<id>` (the mesh's name)
#include <string>
#include <vector>

#include "uplift/vec3.h"

namespace prism::render {

class Camera;
class RayTracer;
struct Scene;
struct SpectralContext;
struct RenderSettings;
struct ExrOutput;

struct AovSet {
  bool albedo = false, normal = false, depth = false, position = false, uv = false, material = false, instance = false;
  bool any() const { return albedo || normal || depth || position || uv || material || instance; }
  // "albedo,normal,depth,position,uv,material,instance" (any subset);
  // throws prism::Error("--aov: …") for an unknown name.
  static AovSet parse(const std::string& list);
};

struct AovImages {
  int width = 0, height = 0;
  AovSet set;
  std::vector<float> albedo, normal, depth, position, uv, material, instance;  // 3/3/1/3/2/1/1 per pixel
  std::vector<std::string> material_names, instance_names;                     // by id
  size_t bytes() const;
};

// to_output: linear scene RGB -> output RGB (identity unless the EXR is XYZ).
AovImages render_aovs(const Scene& scene, const RayTracer& tracer, const Camera& camera, const SpectralContext& ctx,
                      const RenderSettings& settings, const AovSet& set, const Mat3& to_output);

// Adds the layers and the id name tables to an EXR being assembled (the
// images must outlive the write). half: 16-bit albedo / normal.
void add_aov_layers(ExrOutput& out, const AovImages& aov, bool half);

}  // namespace prism::render
