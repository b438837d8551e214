#include "renderer/gltf/textures.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <cstring>

#include "renderer/gltf/json_access.h"
#include "common/error.h"
#include "uplift/rgb_space.h"

namespace prism::render::gltf {
namespace {

Wrap wrap_mode(int64_t gl) {
  switch (gl) {
    case 33071: return Wrap::Clamp;   // CLAMP_TO_EDGE
    case 33648: return Wrap::Mirror;  // MIRRORED_REPEAT
    default: return Wrap::Repeat;     // REPEAT (10497)
  }
}

std::string image_format(const Bytes& b) {
  if (b.size >= 8 && b.data[0] == 0x89 && b.data[1] == 'P' && b.data[2] == 'N' && b.data[3] == 'G') return "PNG";
  if (b.size >= 3 && b.data[0] == 0xFF && b.data[1] == 0xD8 && b.data[2] == 0xFF) return "JPEG";
  if (b.size >= 12 && std::memcmp(b.data, "RIFF", 4) == 0 && std::memcmp(b.data + 8, "WEBP", 4) == 0) return "WebP";
  if (b.size >= 12 && b.data[0] == 0xAB && b.data[1] == 'K' && b.data[2] == 'T' && b.data[3] == 'X') return "KTX2";
  return "unknown";
}

// The image a texture shows: EXT_texture_webp's source (decoded), else the
// core `source`; KHR_texture_basisu without a core source cannot be shown.
int texture_source(const Document& d, const Json& t, const std::string& what, int index) {
  const std::string twhat = "texture " + std::to_string(index);
  if (const Json* ext = object_member(d, t, "extensions", twhat)) {
    if (const Json* webp = member(*ext, "EXT_texture_webp")) {
      const int s = index_into(d, *webp, "source", "images", twhat + " EXT_texture_webp");
      if (s >= 0) return s;
    }
    const int core = index_into(d, t, "source", "images", twhat);
    if (core >= 0) return core;
    for (const char* name : {"KHR_texture_basisu", "EXT_texture_avif", "MSFT_texture_dds"})
      if (member(*ext, name)) {
        d.warn(what + ": " + twhat + " has only a " + name +
               " image, which prism cannot decode (no fallback source); texture ignored");
        return -1;
      }
  }
  const int core = index_into(d, t, "source", "images", twhat);
  if (core < 0) d.warn(what + ": " + twhat + " has no source image; texture ignored");
  return core;
}

}  // namespace

int TextureReader::image(int index, bool colour, const std::string& what) {
  if (auto it = images_.find({index, colour}); it != images_.end()) return it->second;
  const Json& gi = doc_.element("images", index, what);
  const std::string base = "image " + std::to_string(index);
  const Json* uri = member(gi, "uri");
  const std::string shown = uri && uri->is_string() && !is_data_uri(uri->get<std::string>())
                                ? base + " '" + printable(uri->get<std::string>()) + "'"
                                : base;
  Pending job;
  job.what = doc_.file + ": " + shown;
  job.colour = colour;
  SceneInfo::ImageSource info;
  info.gltf_index = index;
  info.name = string(doc_, gi, "name", "", base);
  info.colour = colour;
  const int view = index_into(doc_, gi, "bufferView", "bufferViews", base);
  if (view >= 0) {
    job.bytes = doc_.view(view, base);
    info.source = "bufferView " + std::to_string(view);
  } else if (uri) {
    if (!uri->is_string()) doc_.fail(base + ": uri must be a string");
    const std::string& u = uri->get_ref<const std::string&>();
    try {
      job.owned = read_uri(doc_, u, base, UriUse::Image);
    } catch (const Error& e) {
      // "cannot be read (no such file)" reads better with the image's name.
      const std::string m = e.what();
      if (m.find("cannot be read") != std::string::npos && !is_data_uri(u))
        doc_.fail(shown + " cannot be read" + m.substr(m.find("cannot be read") + 14));
      throw;
    }
    job.bytes = {job.owned.data(), job.owned.size()};
    info.source = is_data_uri(u) ? "data URI" : "file " + describe_uri(u);
  } else {
    doc_.fail(base + ": has neither a uri nor a bufferView");
  }
  info.format = image_format(job.bytes);
  info.encoded_bytes = job.bytes.size;
  const int ours = int(scene_.images.size());
  scene_.images.emplace_back();
  scene_.info.images.push_back(info);
  pending_.push_back(std::move(job));
  images_[{index, colour}] = ours;
  return ours;
}

TextureSlot TextureReader::slot(const Json& info, const std::string& what, bool colour) {
  TextureSlot slot;
  if (!info.is_object()) doc_.fail(what + " must be an object");
  const int index = index_into(doc_, info, "index", "textures", what);
  if (index < 0) doc_.fail(what + ": has no texture index");
  const Json& t = doc_.element("textures", index, what);
  const int source = texture_source(doc_, t, what, index);
  if (source < 0) return slot;
  const int sampler = index_into(doc_, t, "sampler", "samplers", "texture " + std::to_string(index));
  if (sampler >= 0) {
    const std::string swhat = "sampler " + std::to_string(sampler);
    const Json& s = doc_.element("samplers", sampler, swhat);
    slot.wrap_s = wrap_mode(integer(doc_, s, "wrapS", 10497, swhat));
    slot.wrap_t = wrap_mode(integer(doc_, s, "wrapT", 10497, swhat));
    slot.nearest = integer(doc_, s, "magFilter", 9729, swhat) == 9728;  // NEAREST
  }
  slot.texcoord = int(integer(doc_, info, "texCoord", 0, what));
  if (const Json* ext = object_member(doc_, info, "extensions", what))
    if (const Json* tt = member(*ext, "KHR_texture_transform")) {
      const std::string xwhat = what + " KHR_texture_transform";
      if (!tt->is_object()) doc_.fail(xwhat + " must be an object");
      const auto offset = numbers(doc_, *tt, "offset", 2, {0, 0}, xwhat);
      const auto scale = numbers(doc_, *tt, "scale", 2, {1, 1}, xwhat);
      const double rot = number(doc_, *tt, "rotation", 0, xwhat);
      slot.texcoord = int(integer(doc_, *tt, "texCoord", slot.texcoord, xwhat));
      // M = T * R * S with R = [cos sin; -sin cos] (the extension's definition).
      slot.transform.offset[0] = float(offset[0]), slot.transform.offset[1] = float(offset[1]);
      slot.transform.scale[0] = float(scale[0]), slot.transform.scale[1] = float(scale[1]);
      slot.transform.rotation = rot;
      slot.transform.rebuild();
    }
  if (slot.texcoord >= kUvSets) {
    doc_.warn(what + ": TEXCOORD_" + std::to_string(slot.texcoord) + " is beyond the " + std::to_string(kUvSets) +
              " sets prism reads; using TEXCOORD_0");
    slot.texcoord = 0;
  }
  slot.image = image(source, colour, what);
  return slot;
}

void TextureReader::decode_all() {
  const RgbSpace* colour_space = space_ ? space_ : &rgb_space(RgbSpaceId::SRGB);
  std::vector<std::string> errors(pending_.size());
  tbb::parallel_for(size_t(0), pending_.size(), [&](size_t i) {
    try {
      const Pending& p = pending_[i];
      scene_.images[i] = decode_image(p.bytes.data, p.bytes.size, p.what, p.colour ? colour_space : nullptr);
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
  });
  for (const std::string& e : errors)
    if (!e.empty()) throw Error(e);
  pending_.clear();
}

}  // namespace prism::render::gltf
