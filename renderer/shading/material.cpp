#include "renderer/shading/material.h"

#include "renderer/shading/shading_inputs.h"
#include "renderer/scene/spectral_inputs.h"
#include "common/hot_text.h"
#include "uplift/uplifter.h"

namespace prism::render {

Spectral unit_emission(const SpectralContext& ctx, const Wavelengths& wl) {
  Spectral E;
  for (int i = 0; i < kSpectralSamples; ++i) E[i] = ctx.emission->at(wl.lambda[i]);
  return E;
}

PRISM_HOT Spectral emitted_spectrum(const SpectralContext& ctx, const float rgb[3], float scale, const Wavelengths& wl,
                                    const Spectral& E) {
  const float m = std::max(std::max(rgb[0], rgb[1]), rgb[2]);
  if (!(m > 0) || !(scale > 0)) return Spectral(0);
  const float tint[3] = {std::max(0.0f, rgb[0] / m), std::max(0.0f, rgb[1] / m), std::max(0.0f, rgb[2] / m)};
  Spectral t;
  if (tint[0] == 1 && tint[1] == 1 && tint[2] == 1)
    t = Spectral(1);  // white emits the illuminant exactly
  else
    t = uplift_reflectance(*ctx.uplifter, tint, wl);
  return t * E * (m * scale);
}

PRISM_HOT void emissive_rgb(const Scene& scene, const SurfacePoint& sp, float out[3], TextureLookup* lookup) {
  const Material& m = *sp.material;
  for (int c = 0; c < 3; ++c) out[c] = m.emissive[c];
  if (m.emissive_texture.valid()) {
    const Image& im = scene.images[size_t(m.emissive_texture.image)];
    const Vec2f uv = sp.uv[m.emissive_texture.texcoord];
    const Vec4f t = lookup ? lookup->sample(im, m.emissive_texture, uv) : sample_texture(im, m.emissive_texture, uv);
    out[0] *= t.x, out[1] *= t.y, out[2] *= t.z;
  }
}

// A spectral texture (scene/spectral_inputs.h) in place of the base-colour
// texture: its reflectance at the base-colour slot's UV set, sampler and
// transform (TEXCOORD_0 and the default sampler without a base-colour
// texture), times the uplifted factor × vertex colour (exactly 1 for white).
void spectral_base_color(const Scene& scene, const SpectralContext& ctx, const Material& m, const SurfacePoint& sp,
                         const float rgb[3], const Wavelengths& wl, ShadingInputs& e) {
  const SpectralTexture& t = scene.spectral->textures[size_t(m.spectral_texture)];
  static const TextureSlot kDefaultSlot{};
  const TextureSlot& slot = m.base_color_texture.valid() ? m.base_color_texture : kDefaultSlot;
  Spectral R = t.sample(texel_footprint(t.width, t.height, slot, sp.uv[slot.texcoord]), wl);
  if (!(rgb[0] == 1 && rgb[1] == 1 && rgb[2] == 1)) {
    const float c[3] = {std::clamp(rgb[0], 0.0f, 1.0f), std::clamp(rgb[1], 0.0f, 1.0f), std::clamp(rgb[2], 0.0f, 1.0f)};
    R *= uplift_reflectance(*ctx.uplifter, c, wl);
  }
  e.spectral_base = true;
  e.base_spectrum = R;
}

PRISM_HOT ShadingPoint shade(const Scene& scene, const SpectralContext& ctx, const SurfacePoint& sp, Vec3f wo,
                             const Wavelengths& wl, const Spectral& E, const Spectral* eta) {
  const Material& m = *sp.material;
  const bool front = dot(sp.ng, wo) >= 0;
  // Double-sided materials (and back faces that get here at all, e.g.
  // through precision) are shaded from the side of the viewer.
  const float side = front ? 1.0f : -1.0f;
  const Vec3f ng = sp.ng * side;
  Vec3f n = sp.ns * side;

  TextureLookup tex;
  // The textures of a material are mostly large and sampled at one uv:
  // start all their cache misses at once.
  const bool emits_here = m.is_emissive() && (front || m.double_sided);
  for (const TextureSlot* slot : {&m.base_color_texture, &m.metallic_roughness_texture, &m.normal_texture,
                                  &m.emissive_texture})
    if (slot->valid() && (slot != &m.emissive_texture || emits_here) && (slot != &m.normal_texture || sp.tangent.w != 0))
      tex.prefetch(scene.images[size_t(slot->image)], *slot, sp.uv[slot->texcoord]);
  float rgb[3] = {m.base_color[0] * sp.color.x, m.base_color[1] * sp.color.y, m.base_color[2] * sp.color.z};
  if (m.base_color_texture.valid() && m.spectral_texture < 0) {
    const Vec4f t = tex.sample(scene.images[size_t(m.base_color_texture.image)], m.base_color_texture,
                               sp.uv[m.base_color_texture.texcoord]);
    rgb[0] *= t.x, rgb[1] *= t.y, rgb[2] *= t.z;
  }
  float metallic = m.metallic, roughness = m.roughness;
  if (m.metallic_roughness_texture.valid()) {
    const Vec4f t = tex.sample(scene.images[size_t(m.metallic_roughness_texture.image)],
                               m.metallic_roughness_texture, sp.uv[m.metallic_roughness_texture.texcoord]);
    roughness *= t.y;
    metallic *= t.z;
  }

  Frame frame;
  if (m.normal_texture.valid() && sp.tangent.w != 0) {
    const Vec4f t = tex.sample(scene.images[size_t(m.normal_texture.image)], m.normal_texture,
                               sp.uv[m.normal_texture.texcoord]);
    const Vec3f tn{(2 * t.x - 1) * m.normal_scale, (2 * t.y - 1) * m.normal_scale, 2 * t.z - 1};
    const Frame tbn0 = Frame::from_normal_tangent(sp.ns, {sp.tangent.x, sp.tangent.y, sp.tangent.z});
    const Vec3f b = tbn0.t * sp.tangent.w;
    const Vec3f mapped = normalize(tbn0.s * tn.x + b * tn.y + tbn0.n * tn.z);
    if (finite(mapped)) n = mapped * side;
  }
  // A shading normal facing away from the viewer would make the BSDF black;
  // fall back to the geometric normal there.
  if (dot(n, wo) <= 1e-4f) n = ng;
  frame = sp.tangent.w != 0 ? Frame::from_normal_tangent(n, {sp.tangent.x, sp.tangent.y, sp.tangent.z})
                            : Frame::from_normal(n);

  const bool listed = sp.material >= scene.materials.data() && sp.material < scene.materials.data() + scene.materials.size();
  const int index = listed ? int(sp.material - scene.materials.data()) : -1;
  const bool extended = !m.unlit && m.extended();
  Deferred<ShadingInputs> in;
  if (extended) {
    ShadingInputs& e = in.emplace();
    for (int c = 0; c < 3; ++c) e.rgb[c] = rgb[c];
    e.metallic = metallic;
    e.roughness = roughness;
    e.specular = m.specular;
    read_extensions(scene, m, sp, side, wl, eta, tex, frame, e);
    if (m.spectral_texture >= 0) spectral_base_color(scene, ctx, m, sp, rgb, wl, e);
  }
  ShadingPoint out(
      frame, ng,
      [&] {
        return m.unlit      ? GltfBsdf(Spectral(0), 0, 1, 0)
               : extended ? make_bsdf(*in, &ctx, index, wl)
                          : GltfBsdf(base_reflectance(ctx, index, rgb, wl), metallic, roughness, m.specular);
      },
      in);
  for (int c = 0; c < 3; ++c) out.rgb[c] = rgb[c];
  out.metallic = metallic;
  out.roughness = roughness;
  out.specular = m.specular;
  out.material = index;
  if (m.unlit) {
    // KHR_materials_unlit: the base colour is emitted radiance (under the
    // illuminant, or the material's own prism:emission_spectrum, like an
    // emissive colour); nothing scatters.
    for (int c = 0; c < 3; ++c) out.emissive[c] = rgb[c];
    out.emitted = emitted_spectrum(ctx, rgb, 1.0f, wl, emitter_emission(scene.spectral.get(), m.emission_spectrum, wl, E));
    out.rgb[0] = out.rgb[1] = out.rgb[2] = 0;
    out.specular = 0;
    return out;
  }
  surface_emission(scene, ctx, sp, wo, wl, E, out.emissive, out.emitted, &tex);
  return out;
}

PRISM_HOT void surface_emission(const Scene& scene, const SpectralContext& ctx, const SurfacePoint& sp, Vec3f wo,
                                const Wavelengths& wl, const Spectral& E, float emissive[3], Spectral& emitted,
                                TextureLookup* lookup) {
  const Material& m = *sp.material;
  const bool front = dot(sp.ng, wo) >= 0;
  if (m.unlit) {
    for (int c = 0; c < 3; ++c) emissive[c] = m.base_color[c] * (c == 0 ? sp.color.x : c == 1 ? sp.color.y : sp.color.z);
    if (m.base_color_texture.valid()) {
      const Image& im = scene.images[size_t(m.base_color_texture.image)];
      const Vec2f uv = sp.uv[m.base_color_texture.texcoord];
      const Vec4f t = lookup ? lookup->sample(im, m.base_color_texture, uv) : sample_texture(im, m.base_color_texture, uv);
      emissive[0] *= t.x, emissive[1] *= t.y, emissive[2] *= t.z;
    }
    emitted = emitted_spectrum(ctx, emissive, 1.0f, wl, emitter_emission(scene.spectral.get(), m.emission_spectrum, wl, E));
    return;
  }
  if (m.is_emissive() && (front || m.double_sided)) {
    emissive_rgb(scene, sp, emissive, lookup);
    emitted = emitted_spectrum(ctx, emissive, 1.0f, wl, emitter_emission(scene.spectral.get(), m.emission_spectrum, wl, E));
  } else {
    emissive[0] = emissive[1] = emissive[2] = 0;
    emitted = Spectral(0);
  }
}

}  // namespace prism::render
