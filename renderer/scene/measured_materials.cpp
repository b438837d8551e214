#include "renderer/scene/measured_materials.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "common/error.h"
#include "uplift/spectra_csv.h"

namespace prism::render {
namespace {

namespace fs = std::filesystem;

// The JSON of a .gltf, or the JSON chunk of a .glb.
std::string gltf_json(const std::string& path) {
  const std::string bytes = read_text_file(path, size_t(2) << 30);
  if (bytes.size() >= 20 && std::memcmp(bytes.data(), "glTF", 4) == 0) {
    uint32_t len = 0, type = 0;
    std::memcpy(&len, bytes.data() + 12, 4);
    std::memcpy(&type, bytes.data() + 16, 4);
    if (type != 0x4E4F534A || size_t(len) > bytes.size() - 20) throw Error(path + ": malformed .glb JSON chunk");
    return bytes.substr(20, len);
  }
  return bytes;
}

}  // namespace

bool MeasuredMaterials::reflectance(int m, const Wavelengths& wl, Spectral& out) const {
  if (m < 0 || size_t(m) >= spectrum_of_material.size() || spectrum_of_material[size_t(m)] < 0) return false;
  const auto& s = spectra[size_t(spectrum_of_material[size_t(m)])];
  for (int j = 0; j < kSpectralSamples; ++j) {
    const float x = std::clamp(wl.lambda[j] - float(kLambdaMin), 0.0f, float(kGridCount - 1));
    const int i = std::min(int(x), kGridCount - 2);
    const float t = x - float(i);
    out[j] = s[size_t(i)] + t * (s[size_t(i) + 1] - s[size_t(i)]);
  }
  return true;
}

MeasuredMaterials load_measured_materials(const std::string& path, bool allow_outside) {
  MeasuredMaterials mm;
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(gltf_json(path));
  } catch (const nlohmann::json::exception& e) {
    throw Error(path + ": not valid JSON (" + e.what() + ")");
  }
  if (!doc.is_object() || !doc.contains("materials") || !doc["materials"].is_array()) return mm;
  const fs::path folder = fs::weakly_canonical(fs::absolute(fs::path(path)).parent_path());
  const auto& mats = doc["materials"];
  mm.spectrum_of_material.assign(mats.size(), -1);
  for (size_t i = 0; i < mats.size(); ++i) {
    const auto& m = mats[i];
    if (!m.is_object() || !m.contains("extras") || !m["extras"].is_object() ||
        !m["extras"].contains("prism:reflectance"))
      continue;
    const std::string where = path + ": material " + std::to_string(i) +
                              (m.contains("name") && m["name"].is_string() ? " ('" + m["name"].get<std::string>() + "')" : "");
    const auto& r = m["extras"]["prism:reflectance"];
    if (!r.is_object() || !r.contains("csv") || !r["csv"].is_string() || !r.contains("column") || !r["column"].is_string())
      throw Error(where + ": prism:reflectance needs string fields \"csv\" and \"column\"");
    const fs::path csv = fs::weakly_canonical(folder / r["csv"].get<std::string>());
    const std::string rel = fs::relative(csv, folder).string();
    if (!allow_outside && (rel.empty() || rel.rfind("..", 0) == 0))
      throw Error(where + ": spectrum file " + r["csv"].get<std::string>() +
                  " lies outside the scene's folder (--allow-outside-uris to permit)");
    const SpectraTable t = read_spectra_csv(csv.string(), SpectrumKind::Reflectance);
    const size_t col = t.column_index(r["column"].get<std::string>(), csv.string());
    const GridSpectrum g = t.spectrum(col).on_grid();
    std::array<float, kGridCount> s;
    for (int k = 0; k < kGridCount; ++k) s[size_t(k)] = float(std::clamp(g[size_t(k)], 0.0, 1.0));
    mm.spectrum_of_material[i] = int(mm.spectra.size());
    mm.spectra.push_back(s);
  }
  return mm;
}

}  // namespace prism::render
