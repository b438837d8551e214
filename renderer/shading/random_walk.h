#pragma once
// Volume scattering inside a closed mesh (KHR_materials_volume_scatter):
// the pieces of a random walk, written for any integrator (the path
// tracer today, bdpt later). docs/materials.md, "Subsurface scattering".
//
// A scattering medium is homogeneous: extinction σ_t(λ) (KHR_materials_volume's
// −ln c(λ) / attenuationDistance) and single-scatter albedo ρ(λ), so
// σ_s = ρ σ_t and σ_a = (1 − ρ) σ_t; Henyey–Greenstein phase with g.
//
// Free flight with hero wavelengths: the distance is drawn from the
// mixture of the 4 lanes' exponentials (a lane chosen uniformly, then
// t ~ σ_t,j exp(−σ_t,j t)), and every lane is weighted by its own
// density over the mixture's (one-sample MIS with the balance heuristic
// over wavelengths, as pbrt-v4's spectral MIS), so no lane is dropped and
// no decision depends on λ alone. Several uplift channels share the
// decision: the mixture uses the channels' mean σ_t, each channel its own
// σ_t, σ_s in the weight.
#include "renderer/base/math.h"
#include "renderer/base/spectral.h"

namespace prism::render {

// The single-scatter albedo that gives multi-scatter albedo A (the colour a
// thick slab of the medium shows) under anisotropy g: the inversion of the
// KHR_materials_scatter draft (PR #2579), after Kulla & Conty 2017,
//   s = 4.09712 + 4.20863 A − √(9.59217 + 41.6808 A + 17.7126 A²),
//   ρ = (1 − s²) / (1 − g s²)    (g = 0: the 1 − s² of the Khronos sample renderer),
// A clamped to [0, 1]; A = 0 gives ρ = 0 (s = 1).
float single_scatter_albedo(float multiscatter, float g);

// Henyey–Greenstein: the density over directions of scattering by the
// angle θ between the incoming propagation direction and the new one
// (cos θ = dot(d_in, d_out); g > 0 forward).
float hg_phase(float cos_theta, float g);
// A new propagation direction for a ray travelling along d (unit); the
// phase function is its own pdf, so the weight is 1.
Vec3f sample_hg(Vec3f d, float g, float u0, float u1);

// One homogeneous scattering medium for up to kMaxChannels channels.
struct ScatteringMedium {
  static constexpr int kMaxChannels = 8;
  Spectral sigma_t[kMaxChannels], sigma_s[kMaxChannels];
  Spectral sigma_t_mean;  // over the channels: the free-flight mixture
  float g = 0;
};

// One free flight from the ray's origin towards a surface t_surface away
// (INFINITY: none). Returns true and the distance *t when it scatters
// before the surface; else the ray reaches it. beta[0..channels) is
// multiplied by the lane weights (scatter: σ_s T / p; pass: T / P).
//
// Spectral MIS over the whole path, not per event: `lanes` is the path's
// posterior over which lane draws its distances (start every path at
// Spectral(0.25f)). Choosing the lane by it at each event and weighting by
// the mixture p = Σ lanes_k p_k(d) is the same as choosing one lane per
// path (proposal: the mean over lanes of each lane's whole-path density),
// so a path's weight stays ≤ 4 f; per-event mixtures multiply event ratios
// up to 4 each, a heavy tail that left a non-absorbing slab of optical
// depth 6 at R + T = 0.74 ± 0.04 with another random stream.
bool sample_free_flight(const ScatteringMedium& m, int channels, float t_surface, float u_lane, float u_dist,
                        Spectral& lanes, Spectral* beta, float* t);

}  // namespace prism::render
