#pragma once
// Compare's uplift channels × illuminants on one set of bidirectional
// paths (bdpt_integrator.h; the path tracer's form is
// MultiChannelPathIntegrator, path_integrator.h). A lane is channel c under
// illuminant k, index c·K + k, as compare's films.
//
// Every lane follows the same camera and light subpaths with the same
// random numbers: directions, lobe choices and every pdf of the MIS
// weights come from one BSDF per vertex — the channel-independent proxy
// (base colour the RGB's luminance) when proxy sampling is on, which it is
// whenever there are several channels; the light choice, emission
// sampling and aimed share from BdptLights (RGB power, geometry). Russian
// roulette uses the largest throughput of any lane. Each lane weights the
// shared path by its own values: its channel's BSDFs (f / the shared pdf),
// its channel's media (Beer–Lambert), its channel's uplift of emissive
// colours and environment texels under its illuminant's SPD. So every
// lane's estimate is unbiased on its own, and the MIS weights (functions of
// the shared pdfs) are the same for all: lane differences show uplift and
// illuminant, not noise.
//
// SpectrumBundle holds the values: ChannelSpectra one per channel (BSDF
// values, media), LaneSpectra one per lane (throughputs, emission,
// contributions); a product of a LaneSpectra with a ChannelSpectra applies
// channel c to its K lanes. One lane (prism render) runs the same float
// operations as the former single-spectrum code, so its images are bitwise
// unchanged.
#include <algorithm>
#include <cmath>
#include <vector>

#include "renderer/base/deferred.h"
#include "renderer/base/spectral.h"
#include "renderer/bsdf/gltf_bsdf.h"
#include "renderer/integrator/bdpt_lights.h"
#include "renderer/shading/spectral_context.h"

namespace prism::render {

struct Material;
struct ShadingPoint;
class LightSet;

// n spectra in groups of `group` (a lane bundle: K lanes per channel; a
// channel bundle: 1). Storage is written only for the n entries in use.
template <int Max>
class SpectrumBundle {
 public:
  static constexpr int kMax = Max;
  SpectrumBundle() { s_[0] = Spectral(0); }  // empty (the first entry defined: copies read it)
  SpectrumBundle(int n, int group, const Spectral& v) { reset(n, group, v); }
  SpectrumBundle(const SpectrumBundle& o) : n_(o.n_), group_(o.group_) { copy(o); }
  SpectrumBundle& operator=(const SpectrumBundle& o) {
    n_ = o.n_, group_ = o.group_;
    copy(o);
    return *this;
  }
  // n entries of v (n >= 1).
  void reset(int n, int group, const Spectral& v) {
    n_ = n, group_ = group;
    s_[0] = v;
    if (n_ > 1) [[unlikely]]
      for (int i = 1; i < n_; ++i) s_[i] = v;
  }
  int size() const { return n_; }
  int group() const { return group_; }
  Spectral& operator[](int i) { return s_[i]; }
  const Spectral& operator[](int i) const { return s_[i]; }
  bool is_black() const {
    if (!s_[0].is_black()) return false;
    for (int i = 1; i < n_; ++i)
      if (!s_[i].is_black()) return false;
    return true;
  }
  // Some entry carries light (not black, first wavelength finite).
  bool alive() const {
    for (int i = 0; i < n_; ++i)
      if (!s_[i].is_black() && std::isfinite(s_[i][0])) return true;
    return false;
  }
  float max() const {
    float m = s_[0].max();
    for (int i = 1; i < n_; ++i) m = std::max(m, s_[i].max());
    return m;
  }
  SpectrumBundle& operator*=(float f) {
    s_[0] *= f;
    if (n_ > 1) [[unlikely]]
      for (int i = 1; i < n_; ++i) s_[i] *= f;
    return *this;
  }
  // Entry i times b's entry of its group (the same size: entry by entry).
  template <int M>
  SpectrumBundle& operator*=(const SpectrumBundle<M>& b) {
    s_[0] *= b[0];
    if (n_ > 1) [[unlikely]] {
      const int g = b.size() == n_ ? 1 : group_;
      for (int i = 1; i < n_; ++i) s_[i] *= b[i / g];
    }
    return *this;
  }

 private:
  // The first entry inline; the others only with several (compare's
  // lanes): one lane costs what one Spectral did.
  void copy(const SpectrumBundle& o) {
    s_[0] = o.s_[0];
    if (n_ > 1) [[unlikely]]
      for (int i = 1; i < n_; ++i) s_[i] = o.s_[i];
  }
  int n_ = 0, group_ = 1;
  union {
    Spectral s_[Max];
  };
};

constexpr int kMaxBdptChannels = 8, kMaxBdptIlluminants = 8;
using ChannelSpectra = SpectrumBundle<kMaxBdptChannels>;
using LaneSpectra = SpectrumBundle<kMaxBdptChannels * kMaxBdptIlluminants>;

template <int Max>
inline SpectrumBundle<Max> operator*(SpectrumBundle<Max> a, float f) {
  a *= f;
  return a;
}
template <int Max>
inline SpectrumBundle<Max> operator/(SpectrumBundle<Max> a, float f) {
  a *= 1.0f / f;
  return a;
}
// A lane bundle times a channel bundle (either order: float products
// commute exactly), or two bundles of one size.
inline LaneSpectra operator*(LaneSpectra a, const ChannelSpectra& b) {
  a *= b;
  return a;
}
inline LaneSpectra operator*(const ChannelSpectra& b, LaneSpectra a) {
  a *= b;
  return a;
}
inline LaneSpectra operator*(LaneSpectra a, const LaneSpectra& b) {
  a *= b;
  return a;
}
inline ChannelSpectra operator*(ChannelSpectra a, const ChannelSpectra& b) {
  a *= b;
  return a;
}

// The channels and illuminants of one bdpt pass, and everything a lane
// computes differently: emission, BSDFs, media.
class BdptLanes {
 public:
  struct Channel {
    SpectralContext ctx;  // uplifter (+ measured spectra); ctx.emission unused
    const LightSet* lights;  // its environment's uplift
  };
  // proxy: sample with the proxy BSDF (forced with several channels).
  // Throws std::invalid_argument outside 1..8 channels and illuminants.
  BdptLanes(const Scene& scene, std::vector<Channel> channels, std::vector<const EmissionSpectrum*> illuminants,
            bool proxy);

  int channels() const { return c_; }
  int illuminants() const { return k_; }
  int lanes() const { return c_ * k_; }
  bool proxy() const { return proxy_; }
  const SpectralContext& ctx(int c) const { return channels_[size_t(c)].ctx; }
  const LightSet& lights(int c) const { return *channels_[size_t(c)].lights; }
  const std::vector<const EmissionSpectrum*>& illuminant_spectra() const { return illuminants_; }

  LaneSpectra lanes_of(const Spectral& v) const { return {lanes(), illuminants(), v}; }
  ChannelSpectra channels_of(const Spectral& v) const { return {channels(), 1, v}; }
  // E[k]: illuminant k's unit-luminance SPD at the 4 wavelengths.
  void illuminants_at(const Wavelengths& wl, Spectral* E) const;

  // Emission per lane; lane 0 is given (channel 0 under illuminant 0, as
  // BdptLights or shade() computed it), the others are computed the same
  // way with their own channel and illuminant.
  // A light point (BdptLights::Point's colour record) times its factor
  // (BdptLights::emission_factor).
  LaneSpectra light(const BdptLights::Point& pt, float factor, const Spectral& lane0, const Wavelengths& wl,
                    const Spectral* E) const;
  // The environment along d (towards -d).
  LaneSpectra environment(const Vec3f& d, const Spectral& lane0, const Wavelengths& wl, const Spectral* E) const;
  // An emissive surface a camera subpath hit (sh: shaded from the viewer's side).
  LaneSpectra surface(const ShadingPoint& sh, const Material& m, const Wavelengths& wl, const Spectral* E) const;

  // The BSDFs of a shading point from sh's side for proxy sampling: the
  // proxy (samples, pdfs) and channel c >= 1's own (channel 0's is sh.bsdf).
  struct Bsdfs {
    Deferred<GltfBsdf> proxy;
    Deferred<GltfBsdf> own[kMaxBdptChannels];  // [0] unused
    void reset() {
      proxy.reset();
      for (auto& o : own) o.reset();
    }
  };
  void build(const ShadingPoint& sh, const Wavelengths& wl, Bsdfs& out) const;

  // Absorption of a material's medium per channel (false: it does not absorb).
  bool absorption(const Material& m, const Wavelengths& wl, ChannelSpectra& sigma) const;

 private:
  const Scene& scene_;
  std::vector<Channel> channels_;
  std::vector<const EmissionSpectrum*> illuminants_;
  bool proxy_;
  int c_, k_;
};

}  // namespace prism::render
