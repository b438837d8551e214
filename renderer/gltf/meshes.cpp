#include "renderer/gltf/meshes.h"

#include <cmath>

#include "renderer/gltf/accessors.h"
#include "renderer/gltf/draco.h"
#include "renderer/gltf/json_access.h"

namespace prism::render::gltf {
namespace {

enum Mode : int64_t { kPoints = 0, kLines = 1, kLineLoop = 2, kLineStrip = 3, kTriangles = 4, kStrip = 5, kFan = 6 };

// Declared min/max must bound the data (the validator's rule). They are in
// the accessor's own component domain: raw integers for normalized
// (quantized) accessors. Float rounding is tolerated.
void check_bounds(const Document& doc, const AccessorInfo& a, const Elements& e, const std::string& what) {
  if (a.min.size() != 3 || a.max.size() != 3) return;
  double scale = 1;
  if (a.normalized)
    switch (a.component_type) {
      case kByte: scale = 127; break;
      case kUnsignedByte: scale = 255; break;
      case kShort: scale = 32767; break;
      case kUnsignedShort: scale = 65535; break;
      default: break;
    }
  for (int c = 0; c < 3; ++c) {
    const double lo = a.min[size_t(c)], hi = a.max[size_t(c)];
    const double tol = 1e-4 * std::max({1.0, std::abs(lo), std::abs(hi)});
    for (size_t i = 0; i < e.count; ++i) {
      const double raw = double(e.values[i * 3 + size_t(c)]) * scale;  // tol covers the float rounding
      if (raw < lo - tol || raw > hi + tol)
        doc.fail(what + ": vertex " + std::to_string(i) + " component " + std::to_string(c) + " (" +
                 std::to_string(raw) + (scale != 1 ? " before normalisation" : "") +
                 ") lies outside the accessor's min/max [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
  }
}

}  // namespace

void generate_tangents(MeshPrimitive& p, int uvset) {
  const auto& uv = p.uv[uvset];
  std::vector<Vec3f> tan(p.positions.size()), bit(p.positions.size());
  for (size_t t = 0; t < p.triangle_count(); ++t) {
    const uint32_t i0 = p.indices[3 * t], i1 = p.indices[3 * t + 1], i2 = p.indices[3 * t + 2];
    const Vec3f e1 = p.positions[i1] - p.positions[i0], e2 = p.positions[i2] - p.positions[i0];
    const float du1 = uv[i1].x - uv[i0].x, dv1 = uv[i1].y - uv[i0].y;
    const float du2 = uv[i2].x - uv[i0].x, dv2 = uv[i2].y - uv[i0].y;
    const float det = du1 * dv2 - du2 * dv1;
    if (!(std::abs(det) > 1e-20f)) continue;
    const float r = 1.0f / det;
    const Vec3f tv = (e1 * dv2 - e2 * dv1) * r, bv = (e2 * du1 - e1 * du2) * r;
    if (!finite(tv) || !finite(bv)) continue;
    for (uint32_t i : {i0, i1, i2}) tan[i] += tv, bit[i] += bv;
  }
  p.tangents.resize(p.positions.size());
  for (size_t i = 0; i < p.positions.size(); ++i) {
    const Vec3f n = p.normals[i];
    Vec3f t = tan[i] - n * dot(n, tan[i]);
    if (!(length(t) > 1e-12f)) t = Frame::from_normal(n).s;
    t = normalize(t);
    const float w = dot(cross(n, t), bit[i]) < 0 ? -1.0f : 1.0f;
    p.tangents[i] = {t.x, t.y, t.z, w};
  }
}

int MeshReader::material_of(const Json& p, const std::string& what) const {
  int material = index_into(doc_, p, "material", "materials", what);
  const Json* ext = object_member(doc_, p, "extensions", what);
  const Json* kv = ext ? member(*ext, "KHR_materials_variants") : nullptr;
  if (!kv) return material;
  const std::string vwhat = what + " KHR_materials_variants";
  const Json* mappings = array_member(doc_, *kv, "mappings", vwhat);
  if (!mappings) return material;
  for (size_t k = 0; k < mappings->size(); ++k) {
    const Json& m = (*mappings)[k];
    const std::string mwhat = vwhat + " mapping " + std::to_string(k);
    if (!m.is_object()) doc_.fail(mwhat + " must be an object");
    const int mat = index_into(doc_, m, "material", "materials", mwhat);
    if (mat < 0) doc_.fail(mwhat + ": has no material");
    const Json* vs = array_member(doc_, m, "variants", mwhat);
    if (!vs) doc_.fail(mwhat + ": has no variants");
    for (const Json& v : *vs) {
      if (!v.is_number_unsigned() || v.get<uint64_t>() >= scene_.info.variants.size())
        doc_.fail(mwhat + ": variant " + printable(v.dump(), 20) + " does not exist (the file has " +
                  std::to_string(scene_.info.variants.size()) + " variants)");
      if (variant_ >= 0 && v.get<uint64_t>() == uint64_t(variant_)) material = mat;
    }
  }
  return material;
}

void MeshReader::primitive(const Json& p, const std::string& what, Mesh& mesh, Deformable& def) {
  if (!p.is_object()) doc_.fail(what + " must be an object");
  const int64_t mode = integer(doc_, p, "mode", kTriangles, what);
  if (mode > kFan) doc_.fail(what + ": unknown mode " + std::to_string(mode));
  if (mode < kTriangles) {
    doc_.warn(what + ": points and lines are not rendered; skipped");
    return;
  }
  const Json* attrs = object_member(doc_, p, "attributes", what);
  if (!attrs) doc_.fail(what + ": has no attributes");
  if (!member(*attrs, "POSITION")) {
    doc_.warn(what + ": has no POSITION attribute (the spec: not rendered); skipped");
    return;
  }
  MeshPrimitive out;
  out.material = material_of(p, what);
  const int indices = index_into(doc_, p, "indices", "accessors", what);

  // Attributes come from a Draco payload when the primitive has one.
  const Json* ext = object_member(doc_, p, "extensions", what);
  const Json* draco = ext ? member(*ext, "KHR_draco_mesh_compression") : nullptr;
  DracoPrimitive decoded;
  if (draco) {
    if (!draco->is_object()) doc_.fail(what + ": KHR_draco_mesh_compression must be an object");
    decoded = decode_draco(doc_, *draco, *attrs, indices, what);
  }
  auto attribute = [&](const char* name, std::initializer_list<const char*> types) -> Elements {
    if (auto it = decoded.attributes.find(name); it != decoded.attributes.end()) {
      // The Draco output has the accessor's component count: check it as
      // read_accessor checks a plain accessor's type (a VEC2 "POSITION"
      // read 3 floats per vertex past the end; found by fuzz_gltf).
      bool ok = false;
      for (const char* t : types) ok |= it->second.components == (t[0] == 'S' ? 1 : t[3] - '0');
      if (!ok)
        doc_.fail(what + " " + name + " (KHR_draco_mesh_compression): " + std::to_string(it->second.components) +
                  " components per element, which this attribute cannot have");
      return std::move(it->second);
    }
    const int acc = index_into(doc_, *attrs, name, "accessors", what + " attributes");
    if (acc < 0) return {};
    return read_accessor(doc_, acc, what + " " + name, types);
  };

  const int pos_acc = index_into(doc_, *attrs, "POSITION", "accessors", what + " attributes");
  const AccessorInfo pos_info = accessor_info(doc_, pos_acc, what + " POSITION");
  const std::string pos_what = what + " POSITION (accessor " + std::to_string(pos_acc) + ")";
  if (pos_info.component_type != kFloat && !doc_.uses("KHR_mesh_quantization"))
    doc_.fail(pos_what + ": component type " + std::to_string(pos_info.component_type) +
              " is not FLOAT (5126), as glTF requires for positions without KHR_mesh_quantization");
  const Elements pos = attribute("POSITION", {"VEC3"});
  const size_t n = pos.count;
  out.positions.resize(n);
  for (size_t i = 0; i < n; ++i) {
    out.positions[i] = {pos.values[3 * i], pos.values[3 * i + 1], pos.values[3 * i + 2]};
    if (!finite(out.positions[i]))
      doc_.fail(pos_what + ": vertex " + std::to_string(i) + " is not finite (NaN or Inf)");
    mesh.bounds.extend(out.positions[i]);
  }
  if (!draco) check_bounds(doc_, pos_info, pos, pos_what);
  auto checked = [&](const char* name, std::initializer_list<const char*> types) -> Elements {
    Elements e = attribute(name, types);
    if (e.count && e.count != n)
      doc_.fail(what + " " + name + ": " + std::to_string(e.count) + " elements but POSITION has " + std::to_string(n));
    for (float v : e.values)
      if (!std::isfinite(v)) doc_.fail(what + " " + name + ": contains a NaN or Inf");
    return e;
  };
  if (Elements e = checked("NORMAL", {"VEC3"}); e.count) {
    out.normals.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const Vec3f v{e.values[3 * i], e.values[3 * i + 1], e.values[3 * i + 2]};
      out.normals[i] = length(v) > 0 ? normalize(v) : Vec3f{0, 0, 1};
    }
  }
  if (Elements e = checked("TANGENT", {"VEC4"}); e.count && !out.normals.empty()) {
    out.tangents.resize(n);
    for (size_t i = 0; i < n; ++i) {
      Vec3f t{e.values[4 * i], e.values[4 * i + 1], e.values[4 * i + 2]};
      t = length(t) > 0 ? normalize(t) : Frame::from_normal(out.normals[i]).s;
      out.tangents[i] = {t.x, t.y, t.z, e.values[4 * i + 3] < 0 ? -1.f : 1.f};
    }
  }
  for (int set = 0; set < kUvSets; ++set) {
    const std::string name = "TEXCOORD_" + std::to_string(set);
    if (Elements e = checked(name.c_str(), {"VEC2"}); e.count) {
      out.uv[set].resize(n);
      for (size_t i = 0; i < n; ++i) out.uv[set][i] = {e.values[2 * i], e.values[2 * i + 1]};
    }
  }
  if (Elements e = checked("COLOR_0", {"VEC3", "VEC4"}); e.count) {
    out.colors.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const float* v = &e.values[i * size_t(e.components)];
      out.colors[i] = {v[0], v[1], v[2], e.components == 4 ? v[3] : 1.0f};
    }
  }

  std::vector<uint32_t> idx;
  if (draco) {
    idx = std::move(decoded.indices);
  } else if (indices >= 0) {
    idx = read_indices(doc_, indices, what + " indices");
  } else {
    idx.resize(n);
    for (size_t i = 0; i < n; ++i) idx[i] = uint32_t(i);
  }
  for (size_t i = 0; i < idx.size(); ++i)
    if (idx[i] >= n)
      doc_.fail(what + " indices (accessor " + std::to_string(indices) + "): index " + std::to_string(idx[i]) +
                " at position " + std::to_string(i) + " is not below the vertex count " + std::to_string(n));
  if (mode == kTriangles) {
    if (idx.size() % 3)
      doc_.warn(what + ": index count " + std::to_string(idx.size()) + " is not a multiple of 3; extra indices ignored");
    idx.resize(idx.size() / 3 * 3);
    out.indices = std::move(idx);
  } else if (idx.size() >= 3) {
    out.indices.reserve((idx.size() - 2) * 3);
    for (size_t i = 0; i + 2 < idx.size(); ++i) {
      if (mode == kStrip)  // glTF: p_i = {v_i, v_{i+(1+i%2)}, v_{i+(2-i%2)}}
        out.indices.insert(out.indices.end(), {idx[i], idx[i + 1 + i % 2], idx[i + 2 - i % 2]});
      else
        out.indices.insert(out.indices.end(), {idx[i + 1], idx[i + 2], idx[0]});
    }
  }
  if (out.indices.empty()) {
    doc_.warn(what + ": no triangles; skipped");
    return;
  }
  const Material& mat = scene_.material(out.material);
  for (const auto& [name, slot] : texture_slots(mat))
    if (slot->valid() && out.uv[slot->texcoord].empty())
      doc_.warn(what + ": its material's " + name + " reads TEXCOORD_" + std::to_string(slot->texcoord) +
                ", which the primitive does not have; UV (0, 0) is used");
  // Normal maps need tangents: generate them when the file has none.
  for (const TextureSlot* normal_map : {&mat.normal_texture, &mat.clearcoat_normal_texture}) {
    if (!normal_map->valid()) continue;
    const int set = normal_map->texcoord;
    if (out.normals.empty() || out.uv[set].empty())
      doc_.warn(what + ": normal map ignored (needs NORMAL and TEXCOORD_" + std::to_string(set) + ")");
    else if (out.tangents.empty())
      generate_tangents(out, set);
  }
  PrimitiveRest rest;
  if (!draco) deform_data(p, *attrs, what, out, rest, def);
  else if (member(p, "targets") || member(*attrs, "JOINTS_0"))
    doc_.warn(what + ": morph targets and skins of a Draco-compressed primitive are not read; rendered at rest");
  def.rest.push_back(std::move(rest));
  mesh.primitives.push_back(std::move(out));
}

// Morph-target deltas (POSITION, NORMAL, TANGENT: VEC3 each) and skin
// influences (every JOINTS_n / WEIGHTS_n set, weights normalised).
void MeshReader::deform_data(const Json& p, const Json& attrs, const std::string& what, MeshPrimitive& out,
                             PrimitiveRest& rest, Deformable& def) {
  const size_t n = out.positions.size();
  auto read_vec3 = [&](const Json& obj, const char* name, const std::string& w) -> std::vector<Vec3f> {
    const int acc = index_into(doc_, obj, name, "accessors", w);
    if (acc < 0) return {};
    const Elements e = read_accessor(doc_, acc, w + " " + name, {"VEC3"});
    if (e.count != n)
      doc_.fail(w + " " + name + ": " + std::to_string(e.count) + " elements but POSITION has " + std::to_string(n));
    std::vector<Vec3f> v(n);
    for (size_t i = 0; i < n; ++i) {
      v[i] = {e.values[3 * i], e.values[3 * i + 1], e.values[3 * i + 2]};
      if (!finite(v[i])) doc_.fail(w + " " + name + ": contains a NaN or Inf");
    }
    return v;
  };
  if (const Json* targets = array_member(doc_, p, "targets", what)) {
    scene_.info.morph_targets += targets->size();
    for (size_t t = 0; t < targets->size(); ++t) {
      const std::string tw = what + " target " + std::to_string(t);
      const Json& tg = (*targets)[t];
      if (!tg.is_object()) doc_.fail(tw + " must be an object");
      PrimitiveRest::Target target;
      target.positions = read_vec3(tg, "POSITION", tw);
      if (!out.normals.empty()) target.normals = read_vec3(tg, "NORMAL", tw);
      if (!out.tangents.empty()) target.tangents = read_vec3(tg, "TANGENT", tw);
      rest.targets.push_back(std::move(target));
    }
    def.targets = std::max(def.targets, targets->size());
  }
  int sets = 0;
  while (member(attrs, ("JOINTS_" + std::to_string(sets)).c_str()) && member(attrs, ("WEIGHTS_" + std::to_string(sets)).c_str()) &&
         sets < 16)
    ++sets;
  if (!sets) return;
  rest.influences = 4 * sets;
  rest.joints.assign(n * size_t(rest.influences), 0);
  rest.weights.assign(n * size_t(rest.influences), 0.0f);
  for (int s = 0; s < sets; ++s) {
    const std::string jn = "JOINTS_" + std::to_string(s), wn = "WEIGHTS_" + std::to_string(s);
    const int ja = index_into(doc_, attrs, jn.c_str(), "accessors", what + " attributes");
    const int wa = index_into(doc_, attrs, wn.c_str(), "accessors", what + " attributes");
    const AccessorInfo ji = accessor_info(doc_, ja, what + " " + jn);
    if (ji.component_type != kUnsignedByte && ji.component_type != kUnsignedShort)
      doc_.fail(what + " " + jn + ": component type " + std::to_string(ji.component_type) +
                " is not UNSIGNED_BYTE or UNSIGNED_SHORT");
    if (ji.normalized) doc_.fail(what + " " + jn + ": joint indices must not be normalized");
    const Elements j = read_accessor(doc_, ja, what + " " + jn, {"VEC4"});
    const Elements w = read_accessor(doc_, wa, what + " " + wn, {"VEC4"});
    if (j.count != n || w.count != n)
      doc_.fail(what + " " + jn + "/" + wn + ": " + std::to_string(j.count) + " and " + std::to_string(w.count) +
                " elements but POSITION has " + std::to_string(n));
    for (size_t i = 0; i < n; ++i)
      for (int k = 0; k < 4; ++k) {
        const size_t dst = i * size_t(rest.influences) + size_t(4 * s + k);
        const float jv = j.values[4 * i + size_t(k)], wv = w.values[4 * i + size_t(k)];
        if (!std::isfinite(wv) || wv < 0) doc_.fail(what + " " + wn + ": vertex " + std::to_string(i) + " has a negative or non-finite weight");
        rest.joints[dst] = uint16_t(jv);
        rest.weights[dst] = wv;
        if (wv > 0) def.max_joint = std::max(def.max_joint, uint16_t(jv));
      }
  }
  // The spec asks for weights summing to 1; others are normalised here
  // (all zero: the first joint alone), with one warning per primitive.
  size_t off = 0;
  for (size_t i = 0; i < n; ++i) {
    float* wv = &rest.weights[i * size_t(rest.influences)];
    double sum = 0;
    for (int k = 0; k < rest.influences; ++k) sum += wv[k];
    if (std::abs(sum - 1) <= 2e-3) continue;
    ++off;
    if (sum > 0)
      for (int k = 0; k < rest.influences; ++k) wv[k] = float(wv[k] / sum);
    else
      wv[0] = 1, def.max_joint = std::max(def.max_joint, rest.joints[i * size_t(rest.influences)]);
  }
  if (off)
    doc_.warn(what + ": the skin weights of " + std::to_string(off) + " of " + std::to_string(n) +
              " vertices do not sum to 1; normalised");
  def.joints = true;
}

int MeshReader::mesh(int index, const std::string& what) {
  if (auto it = meshes_.find(index); it != meshes_.end()) return it->second;
  const std::string mwhat = "mesh " + std::to_string(index);
  const Json& gm = doc_.element("meshes", index, what);
  Mesh mesh;
  mesh.name = string(doc_, gm, "name", "", mwhat);
  const Json* prims = array_member(doc_, gm, "primitives", mwhat);
  if (!prims) doc_.fail(mwhat + ": has no primitives");
  Deformable def;
  for (size_t i = 0; i < prims->size(); ++i) primitive((*prims)[i], mwhat + " primitive " + std::to_string(i), mesh, def);
  const int ours = mesh.primitives.empty() ? -1 : int(scene_.meshes.size());
  if (ours >= 0 && (def.targets || def.joints)) {
    // The rest attributes, kept beside the primitives that will be deformed.
    for (size_t i = 0; i < mesh.primitives.size(); ++i) {
      def.rest[i].positions = mesh.primitives[i].positions;
      def.rest[i].normals = mesh.primitives[i].normals;
      def.rest[i].tangents = mesh.primitives[i].tangents;
    }
    def.weights = std::vector<float>(def.targets, 0.0f);
    if (member(gm, "weights")) {
      const auto w = numbers(doc_, gm, "weights", def.targets, {}, mwhat);
      for (size_t t = 0; t < def.targets; ++t) def.weights[t] = float(w[t]);
    }
    deformable_[ours] = std::move(def);
  }
  if (ours >= 0) scene_.meshes.push_back(std::move(mesh));
  meshes_[index] = ours;
  return ours;
}

}  // namespace prism::render::gltf
