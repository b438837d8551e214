#include "renderer/gltf/spectral_extras.h"

#include <map>

#include "renderer/gltf/json_access.h"
#include "renderer/gltf/uris.h"
#include "renderer/scene/spectral_inputs.h"
#include "common/error.h"

namespace prism::render::gltf {

namespace {

// The file a "prism:..." string names, resolved like the document's URIs
// (FILE.csv:COLUMN keeps its column). Empty when the key is absent.
std::string named_file(const Document& doc, const Json& extras, const char* key, const std::string& what) {
  const Json* v = member(extras, key);
  if (!v) return "";
  if (!v->is_string() || v->get<std::string>().empty())
    doc.fail(what + ": \"" + key + "\" must be a file name (a non-empty string)");
  std::string uri = v->get<std::string>(), column;
  if (const size_t c = uri.rfind(".csv:"); c != std::string::npos) column = uri.substr(c + 4), uri = uri.substr(0, c + 4);
  const std::filesystem::path p = resolve_uri(doc.guard, uri, doc.file + ": " + what + " " + key);
  return p.string() + column;
}

struct Loader {
  const Document& doc;
  Scene& scene;
  std::shared_ptr<SpectralInputs> inputs = std::make_shared<SpectralInputs>();
  std::map<std::string, int> textures, spectra;

  int texture(const std::string& path) {
    if (auto it = textures.find(path); it != textures.end()) return it->second;
    inputs->textures.push_back(load_spectral_texture(path, scene.warnings));
    doc.files_read.push_back(path);
    return textures[path] = int(inputs->textures.size()) - 1;
  }
  int spectrum(const std::string& path) {
    if (auto it = spectra.find(path); it != spectra.end()) return it->second;
    inputs->spectra.push_back(load_emission_spectrum(path));
    inputs->spectrum_files.push_back(path);
    doc.files_read.push_back(path.substr(0, path.rfind(".csv:") != std::string::npos ? path.rfind(".csv:") + 4 : path.size()));
    return spectra[path] = int(inputs->spectra.size()) - 1;
  }
};

}  // namespace

void read_spectral_extras(const Document& doc, Scene& scene) {
  Loader l{doc, scene};
  const Json& mats = doc.array("materials");
  for (size_t i = 0; i < mats.size() && i < scene.materials.size(); ++i) {
    const Json* extras = mats[i].is_object() ? member(mats[i], "extras") : nullptr;
    if (!extras || !extras->is_object()) continue;
    Material& m = scene.materials[i];
    const std::string what = "material " + std::to_string(i) + (m.name.empty() ? "" : " ('" + printable(m.name, 60) + "')");
    if (const std::string f = named_file(doc, *extras, "prism:spectral_texture", what); !f.empty()) {
      m.spectral_texture = l.texture(f);
      const SpectralTexture& t = l.inputs->textures[size_t(m.spectral_texture)];
      m.extensions.push_back("prism:spectral_texture " + std::filesystem::path(f).filename().string() + " (" +
                             std::to_string(t.width) + "x" + std::to_string(t.height) + ", " +
                             std::to_string(t.bands.nm.size()) + " bands " + std::to_string(int(t.bands.nm.front())) + "-" +
                             std::to_string(int(t.bands.nm.back())) + " nm)");
    }
    if (const std::string f = named_file(doc, *extras, "prism:emission_spectrum", what); !f.empty()) {
      if (!m.is_emissive() && !m.unlit)
        doc.warn(what + ": prism:emission_spectrum on a material that does not emit (emissiveFactor is black, not unlit) is ignored");
      m.emission_spectrum = l.spectrum(f);
      m.extensions.push_back("prism:emission_spectrum " + std::filesystem::path(f).filename().string());
    }
  }
  const Json* ext = member(doc.json, "extensions");
  const Json* kl = ext && ext->is_object() ? member(*ext, "KHR_lights_punctual") : nullptr;
  const Json* list = kl && kl->is_object() ? member(*kl, "lights") : nullptr;
  if (list && list->is_array()) {
    std::vector<int> of_source(list->size(), -1);
    for (size_t i = 0; i < list->size(); ++i) {
      const Json& light = (*list)[i];
      const Json* extras = light.is_object() ? member(light, "extras") : nullptr;
      if (!extras || !extras->is_object()) continue;
      const std::string f = named_file(doc, *extras, "prism:emission_spectrum", "KHR_lights_punctual light " + std::to_string(i));
      if (!f.empty()) of_source[i] = l.spectrum(f);
    }
    for (PunctualLight& L : scene.lights)
      if (L.source >= 0 && size_t(L.source) < of_source.size()) L.emission_spectrum = of_source[size_t(L.source)];
  }
  if (!l.inputs->textures.empty() || !l.inputs->spectra.empty()) scene.spectral = std::move(l.inputs);
}

}  // namespace prism::render::gltf
