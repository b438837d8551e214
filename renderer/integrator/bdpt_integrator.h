#pragma once
// Bidirectional path tracing (Veach 1997, ch. 10; pbrt-v4's BDPTIntegrator
// is the anchor for its structure): a camera subpath and a light subpath
// per camera sample, every connection strategy (s light vertices, t camera
// vertices) combined by multiple importance sampling with the power
// heuristic, the weights from the chain of forward and reverse area pdfs
// stored at each vertex (delta vertices remapped so that strategies
// connecting at them drop out). docs/bdpt.md has the conventions.
//
// Both subpaths carry the camera sample's 4 hero wavelengths. A dispersive
// refraction on either subpath ends the secondary wavelengths, as in the
// path tracer (path_integrator.cpp): the subpath keeps lane 0 only, and a
// path that has one is counted 4× in lane 0 once (the balance heuristic
// over the lanes). Connections never cross a dispersive transmission (its
// value depends on λ through the direction); MIS leaves those strategies
// out.
//
// Light tracing (t = 1) adds to the pixel the light vertex projects to:
// those splats go to a SplatBuffer (../film/splat_film.h) that the render
// loop adds into the film's exact sums, so images stay bitwise
// reproducible. Perspective cameras, pinhole or thin lens
// (camera_importance.h).
//
// Compare's channels and illuminants (bdpt_lanes.h): one set of subpaths
// for all of them, each lane (channel c under illuminant k) with its own
// throughput on both subpaths, its own splats; with one lane it is the
// single-spectrum integrator of `prism render`.
//
// Where no material can focus light, a light subpath is traced for only a
// share q of the camera samples, its strategies weighted with q in their
// pdfs (bdpt_subpath_rate.h).
//
// Determinism: all random numbers from the sample's PixelSampler, in
// fixed dimension blocks (camera bounce k: 1 + k, whether a sparse light
// subpath is traced: 998, light subpath: 999 and 1000 + k,
// the s = 1 connection to camera vertex t: 2000 + t, the aperture point
// of light vertex s's connection to a lens: 3000 + s).
#include <cstdint>

#include "renderer/base/sampler.h"
#include "renderer/base/wavelength_distribution.h"
#include "renderer/film/splat_film.h"
#include "renderer/integrator/bdpt_lanes.h"
#include "renderer/integrator/bdpt_lights.h"
#include "renderer/scene/camera_importance.h"
#include "renderer/scene/ray_tracer.h"

namespace prism::render {

class BdptIntegrator {
 public:
  // camera: the render's camera (supported() must hold); env_map: the
  // lights' environment map, or null. The scene's materials must not
  // change afterwards.
  BdptIntegrator(const Scene& scene, const RayTracer& tracer, const LightSet& lights, const SpectralContext& ctx,
                 const EnvironmentMap* env_map, const CameraImportance& camera, int max_depth);
  // Compare's form: up to 8 channels × 8 illuminants on one set of paths
  // (bdpt_lanes.h); channel 0's lights choose and sample the light points.
  // proxy_sampling: the proxy BSDF samples even for one channel (as
  // MultiChannelPathIntegrator's, so that a second pass takes the same
  // decisions); forced with several channels.
  BdptIntegrator(const Scene& scene, const RayTracer& tracer, std::vector<BdptLanes::Channel> channels,
                 std::vector<const EmissionSpectrum*> illuminants, const EnvironmentMap* env_map,
                 const CameraImportance& camera, int max_depth, bool proxy_sampling);

  int channels() const { return lanes_.channels(); }
  int illuminants() const { return lanes_.illuminants(); }
  const WavelengthDistribution& wavelengths() const { return wavelengths_; }
  // The estimate of the strategies with t ≥ 2 along camera ray `ray` (into
  // L[c * illuminants() + k] per lane); the light-tracing strategies
  // (t = 1) into `splats` (film c * illuminants() + k).
  void radiance(Ray ray, const Wavelengths& wl, PixelSampler& sampler, uint64_t& rays, Spectral* L,
                SplatBuffer& splats) const;

  // Tests: only strategy (s, t), with MIS weight 1 (s = -1: all, weighted).
  void only_strategy(int s, int t) {
    only_s_ = s;
    only_t_ = t;
  }
  // The probability q of tracing a light subpath per camera sample
  // (bdpt_subpath_rate.h; the constructor sets light_subpath_rate(scene)).
  // Outside (0, 1]: 1 (q = 0 would leave the strategies s >= 2 unsampled).
  float light_rate() const { return light_rate_; }
  void set_light_rate(float q) { light_rate_ = q > 0 && q < 1 ? q : 1.0f; }

  // Tests: light tracing without the split subpaths after a dispersive
  // refraction (lane 0 counted 4×, as the other strategies).
  void split_dispersion(bool on) { split_lanes_ = on; }

  struct Vertex;

 private:
  struct Walk;
  // E: each illuminant's SPD at the wavelengths (BdptLanes::illuminants_at).
  int random_walk(Ray ray, const LaneSpectra& beta, float pdf_dir, bool from_infinite, Vertex* path, int max_vertices,
                  bool adjoint, const Wavelengths& wl, const Spectral* E, PixelSampler& sampler, uint32_t block,
                  uint64_t& rays) const;
  // Strategy (s, t): its unweighted contribution; t = 1 also its pixel.
  // The solid-angle pdfs a connection computes with the BSDF values, for
  // its MIS weight (-1: not computed): the camera vertex sampling the
  // connection from its wo, the light vertex sampling its wo from the
  // connection.
  struct Pdfs {
    float camera = -1, light = -1;
  };
  LaneSpectra connect(Vertex* light, int s, Vertex* camera, int t, const Wavelengths& wl, const Spectral* E,
                      PixelSampler& sampler, uint64_t& rays, Vertex& sampled, float& px, float& py, Pdfs& pdfs) const;
  float mis_weight(Vertex* light, int s, Vertex* camera, int t, Vertex& sampled, const Pdfs& pdfs) const;
  // The radiance BSDF of each channel, and the sampling pdf of w_in from w_out.
  ChannelSpectra eval(const Vertex& v, const Vec3f& w_out, const Vec3f& w_in, float& pdf) const;
  float pdf(const Vertex& v, const Vec3f& w_from, const Vec3f& w_to) const;     // sampling pdf, solid angle
  const struct ShadingPoint& side_of(const Vertex& v, const Vec3f& w) const;  // the BSDF from w's frame
  // The BSDF from w's frame that samples and gives pdfs (the proxy, or
  // channel 0's own), or channel c's (c >= 0).
  const GltfBsdf& bsdf_of(const Vertex& v, const Vec3f& w, int c = -1) const;
  // A light vertex towards w_out; pdf_wo: the BSDF's pdf of sampling v.wo from w_out.
  ChannelSpectra light_factor(const Vertex& v, const Vec3f& w_out, float* pdf_wo = nullptr) const;
  // The area pdf of `next` sampled from `v` (previous vertex `prev`, or null).
  float pdf_area(const Vertex& v, const Vertex* prev, const Vertex& next) const;
  float pdf_light(const Vertex& v, const Vertex& next) const;
  // The first light vertex with a dispersive BSDF, when the subpath can
  // be split there (-1: not); and light tracing (t = 1) of the split
  // subpaths of the secondary wavelengths (docs/bdpt.md, "Spectral").
  int dispersion_split(const Vertex* light, int nl) const;
  void trace_split_lanes(Vertex* light, Vertex* camera, int m, const Wavelengths& wl, PixelSampler& sampler, uint64_t& rays,
                         SplatBuffer& splats) const;
  float pdf_light_origin(const Vertex& v) const;
  bool visible(const Vertex& a, const Vertex& b, uint64_t& rays) const;
  ChannelSpectra transmittance(const Vertex& v, const Vec3f& w, float distance) const;
  // Every lane's emission of light point pt towards unit w (leaving it),
  // lane 0 given (what emitters_ computed).
  LaneSpectra light_lanes(const BdptLights::Ref& r, const BdptLights::Point& pt, const Vec3f& w, float dist,
                          const Spectral& lane0, const Wavelengths& wl, const Spectral* E) const;
  void clear(Vertex& v) const;

  const Scene& scene_;
  const RayTracer& tracer_;
  BdptLanes lanes_;
  const LightSet& lights_;  // channel 0's
  SpectralContext ctx_;     // channel 0's, under illuminant 0
  BdptLights emitters_;
  CameraImportance camera_;
  WavelengthDistribution wavelengths_;
  int max_depth_;
  int only_s_ = -1, only_t_ = -1;
  float light_rate_ = 1;
  bool split_lanes_ = true;
};

}  // namespace prism::render
