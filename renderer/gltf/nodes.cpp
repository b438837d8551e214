#include "renderer/gltf/nodes.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "renderer/gltf/accessors.h"
#include "renderer/gltf/json_access.h"

namespace prism::render::gltf {
namespace {

constexpr size_t kMaxInstances = size_t(1) << 20;
constexpr int kMaxNodeDepth = 1000;

Mat4 trs(const std::vector<double>& t, const std::vector<double>& r, const std::vector<double>& s) {
  return Mat4::translation(t[0], t[1], t[2]) * Mat4::rotation(r[0], r[1], r[2], r[3]) * Mat4::scale(s[0], s[1], s[2]);
}

class NodeWalker {
 public:
  NodeWalker(Document& doc, MeshReader& meshes, Scene& scene) : d_(doc), meshes_(meshes), s_(scene) {}
  void cameras();
  void read_lens_extras(const Json& extras, const std::string& what, CameraDesc& c);
  void lights();
  void check_graph();
  void visit(int node, const Mat4& parent, int depth);
  void finish();

 private:
  Mat4 local(const Json& n, const std::string& what) const;
  void place(int mesh, int node, const Mat4& world, const Mat4& local);
  void instanced(const Json& ext, int mesh, int node, const Mat4& world, const std::string& what);
  Document& d_;
  MeshReader& meshes_;
  Scene& s_;
  std::vector<CameraDesc> cameras_;
  std::vector<bool> placed_;
  std::vector<PunctualLight> lights_;
  std::vector<size_t> unknown_lights_;  // of a type prism does not know: placed nowhere
  std::vector<int> deformed_;           // meshes copied for a Deformer
};

// The thin lens of a camera's extras (scene.h, CameraDesc): bad values are
// refused like any other camera field, absent ones stay 0.
void NodeWalker::read_lens_extras(const Json& extras, const std::string& what, CameraDesc& c) {
  const std::string where = what + " extras";
  c.f_number = float(number(d_, extras, "prism:f_number", 0, where, 0, 1e6));
  c.focus_distance = float(number(d_, extras, "prism:focus_distance", 0, where, 0, 1e9));
  c.aperture_blades = int(number(d_, extras, "prism:aperture_blades", 0, where, 0, 64));
  c.aperture_rotation = float(number(d_, extras, "prism:aperture_rotation", 0, where, -1e6, 1e6));
  c.sensor_height = float(number(d_, extras, "prism:sensor_height", 0, where, 0, 1e4));
}

void NodeWalker::cameras() {
  const Json& list = d_.array("cameras");
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string what = "camera " + std::to_string(i);
    const Json& gc = d_.element("cameras", int64_t(i), what);
    CameraDesc c;
    c.name = string(d_, gc, "name", what, what);
    const std::string type = string(d_, gc, "type", "", what);
    if (type == "orthographic") {
      const Json* o = object_member(d_, gc, "orthographic", what);
      if (!o) d_.fail(what + ": orthographic camera without 'orthographic'");
      c.projection = Projection::Orthographic;
      c.xmag = float(std::abs(number(d_, *o, "xmag", 0, what)));
      c.ymag = float(std::abs(number(d_, *o, "ymag", 0, what)));
      c.znear = float(std::max(0.0, number(d_, *o, "znear", 0, what)));
      if (!(c.xmag > 0) || !(c.ymag > 0)) d_.fail(what + ": xmag and ymag must be non-zero");
    } else if (type == "perspective") {
      const Json* p = object_member(d_, gc, "perspective", what);
      if (!p) d_.fail(what + ": perspective camera without 'perspective'");
      c.yfov = float(number(d_, *p, "yfov", 0, what));
      if (!(c.yfov > 0)) d_.fail(what + ": yfov must be positive");
      if (c.yfov >= 3.1f) {
        d_.warn(what + ": yfov " + std::to_string(c.yfov) + " rad is not below pi; using 3.1");
        c.yfov = 3.1f;
      }
      c.aspect = float(std::max(0.0, number(d_, *p, "aspectRatio", 0, what)));
      c.znear = float(std::max(0.0, number(d_, *p, "znear", 0, what)));
      // zfar absent: an infinite projection; a path tracer has no far plane.
    } else {
      d_.warn(what + ": unknown type '" + printable(type, 20) + "' (neither perspective nor orthographic); not usable");
      c.usable = false;
    }
    // extras may hold any JSON value; only an object can carry prism's keys.
    if (const Json* extras = member(gc, "extras"); extras && extras->is_object()) read_lens_extras(*extras, what, c);
    cameras_.push_back(c);
  }
  placed_.assign(cameras_.size(), false);
}

void NodeWalker::lights() {
  const Json* ext = object_member(d_, d_.json, "extensions", "the root");
  const Json* kl = ext ? member(*ext, "KHR_lights_punctual") : nullptr;
  if (!kl) return;
  const Json* list = array_member(d_, *kl, "lights", "KHR_lights_punctual");
  if (!list) return;
  for (size_t i = 0; i < list->size(); ++i) {
    const std::string what = "light " + std::to_string(i);
    const Json& gl = (*list)[i];
    if (!gl.is_object()) d_.fail(what + " must be an object");
    PunctualLight L;
    const std::string type = string(d_, gl, "type", "", what);
    if (type == "directional") L.type = LightType::Directional;
    else if (type == "spot") L.type = LightType::Spot;
    else if (type == "point") L.type = LightType::Point;
    else {
      d_.warn(what + ": unknown type '" + printable(type, 20) + "'; ignored");
      L.intensity = 0;
      unknown_lights_.push_back(i);
    }
    const auto col = numbers(d_, gl, "color", 3, {1, 1, 1}, what);
    for (int c = 0; c < 3; ++c) L.color[c] = float(std::max(0.0, col[size_t(c)]));
    L.intensity = float(std::max(0.0, number(d_, gl, "intensity", 1, what)));
    const double range = number(d_, gl, "range", 0, what);
    L.range = range > 0 ? float(range) : 0.0f;
    if (const Json* spot = object_member(d_, gl, "spot", what)) {
      L.cos_inner = float(std::cos(std::clamp(number(d_, *spot, "innerConeAngle", 0, what), 0.0, 1.5707963)));
      L.cos_outer = float(std::cos(std::clamp(number(d_, *spot, "outerConeAngle", 0.7853981634, what), 0.0, 1.5707963)));
    }
    lights_.push_back(L);
  }
}

Mat4 NodeWalker::local(const Json& n, const std::string& what) const {
  Mat4 m;
  if (member(n, "matrix")) {
    const auto v = numbers(d_, n, "matrix", 16, {}, what);
    for (int i = 0; i < 16; ++i) m.m[i] = v[size_t(i)];
    return m;
  }
  return trs(numbers(d_, n, "translation", 3, {0, 0, 0}, what), numbers(d_, n, "rotation", 4, {0, 0, 0, 1}, what),
             numbers(d_, n, "scale", 3, {1, 1, 1}, what));
}

// Rejects child indices out of range and cycles (iterative DFS: a hostile
// file may nest a million nodes).
void NodeWalker::check_graph() {
  const Json& nodes = d_.array("nodes");
  const size_t n = nodes.size();
  s_.nodes.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const std::string what = "node " + std::to_string(i);
    const Json& node = d_.element("nodes", int64_t(i), what);
    SceneNode& sn = s_.nodes[i];
    if (const Json* c = array_member(d_, node, "children", what))
      for (const Json& k : *c) {
        if (!k.is_number_unsigned() || k.get<uint64_t>() >= n)
          d_.fail(what + ": child " + printable(k.dump(), 20) + " does not exist");
        sn.children.push_back(k.get<int>());
      }
    if (const Json* ext = object_member(d_, node, "extensions", what))
      if (const Json* vis = member(*ext, "KHR_node_visibility")) {
        if (!vis->is_object()) d_.fail(what + ": KHR_node_visibility must be an object");
        sn.visible = boolean(d_, *vis, "visible", true, what + " KHR_node_visibility");
      }
    sn.has_matrix = member(node, "matrix") != nullptr;
    if (sn.has_matrix) {
      sn.matrix = local(node, what);
    } else {
      const auto t = numbers(d_, node, "translation", 3, {0, 0, 0}, what);
      const auto r = numbers(d_, node, "rotation", 4, {0, 0, 0, 1}, what);
      const auto sc = numbers(d_, node, "scale", 3, {1, 1, 1}, what);
      std::copy(t.begin(), t.end(), sn.translation);
      std::copy(r.begin(), r.end(), sn.rotation);
      std::copy(sc.begin(), sc.end(), sn.scale);
    }
  }
  const auto& children = s_.nodes;
  std::vector<uint8_t> state(n, 0);  // 0 new, 1 on stack, 2 done
  for (size_t root = 0; root < n; ++root) {
    if (state[root]) continue;
    std::vector<std::pair<size_t, size_t>> stack{{root, 0}};
    state[root] = 1;
    while (!stack.empty()) {
      auto& [node, next] = stack.back();
      if (next == children[node].children.size()) {
        state[node] = 2;
        stack.pop_back();
        continue;
      }
      const size_t c = size_t(children[node].children[next++]);
      if (state[c] == 1)
        d_.fail("node " + std::to_string(c) + " is its own ancestor (recursive node hierarchy via node " +
                std::to_string(node) + ")");
      if (state[c] == 0) {
        state[c] = 1;
        stack.push_back({c, 0});
      }
    }
  }
}

void NodeWalker::place(int mesh, int node, const Mat4& world, const Mat4& local) {
  if (s_.instances.size() >= kMaxInstances) d_.fail("more than " + std::to_string(kMaxInstances) + " mesh instances");
  Instance inst;
  inst.mesh = mesh;
  inst.node = node;
  inst.local = local;
  inst.set_transform(world * local);
  s_.instances.push_back(inst);
}

// EXT_mesh_gpu_instancing: one instance per element of the TRANSLATION /
// ROTATION / SCALE accessors, each applied before the node's own transform.
void NodeWalker::instanced(const Json& ext, int mesh, int node, const Mat4& world, const std::string& what0) {
  const std::string what = what0 + " EXT_mesh_gpu_instancing";
  const Json* attrs = object_member(d_, ext, "attributes", what);
  if (!attrs) d_.fail(what + ": has no attributes");
  size_t count = 0;
  Elements t, r, s;
  for (auto [name, elems, type] : {std::tuple{"TRANSLATION", &t, "VEC3"}, {"ROTATION", &r, "VEC4"}, {"SCALE", &s, "VEC3"}}) {
    const int acc = index_into(d_, *attrs, name, "accessors", what);
    if (acc < 0) continue;
    *elems = read_accessor(d_, acc, what + " " + name, {type});
    if (count && elems->count != count)
      d_.fail(what + ": " + name + " has " + std::to_string(elems->count) + " instances, another attribute " +
              std::to_string(count));
    count = elems->count;
  }
  if (!count) d_.fail(what + ": needs TRANSLATION, ROTATION or SCALE");
  if (s_.instances.size() + count > kMaxInstances)
    d_.fail(what + ": " + std::to_string(count) + " instances exceed the limit of " + std::to_string(kMaxInstances));
  for (size_t i = 0; i < count; ++i) {
    std::vector<double> tv{0, 0, 0}, rv{0, 0, 0, 1}, sv{1, 1, 1};
    for (int c = 0; c < 3 && t.count; ++c) tv[size_t(c)] = t.values[3 * i + size_t(c)];
    for (int c = 0; c < 4 && r.count; ++c) rv[size_t(c)] = r.values[4 * i + size_t(c)];
    for (int c = 0; c < 3 && s.count; ++c) sv[size_t(c)] = s.values[3 * i + size_t(c)];
    for (double v : tv) if (!std::isfinite(v)) d_.fail(what + ": instance " + std::to_string(i) + " is not finite");
    place(mesh, node, world, trs(tv, rv, sv));
  }
  ++s_.info.gpu_instanced_nodes;
}

void NodeWalker::visit(int index, const Mat4& parent, int depth) {
  if (depth > kMaxNodeDepth) d_.fail("node hierarchy deeper than " + std::to_string(kMaxNodeDepth) + " levels");
  const std::string what = "node " + std::to_string(index);
  const Json& n = d_.element("nodes", index, what);
  const Mat4 world = parent * local(n, what);
  const Json* ext = object_member(d_, n, "extensions", what);
  const int mesh_index = index_into(d_, n, "mesh", "meshes", what);
  if (mesh_index >= 0) {
    const int mesh = meshes_.mesh(mesh_index, what);
    const Json* gpu = ext ? member(*ext, "EXT_mesh_gpu_instancing") : nullptr;
    const int skin = index_into(d_, n, "skin", "skins", what);
    const MeshReader::Deformable* def = mesh >= 0 ? meshes_.deformable(mesh) : nullptr;
    if (mesh >= 0 && def) {
      SceneNode& sn = s_.nodes[size_t(index)];
      sn.weights = def->weights;
      const bool own = member(n, "weights") != nullptr;
      if (own) {
        const auto w = numbers(d_, n, "weights", def->targets, {}, what);
        for (size_t t = 0; t < def->targets; ++t) sn.weights[t] = float(w[t]);
      }
      if (skin >= 0 && def->joints && size_t(def->max_joint) >= s_.skins[size_t(skin)].joints.size())
        d_.fail(what + ": mesh " + std::to_string(mesh_index) + " names joint " + std::to_string(def->max_joint) +
                " but skin " + std::to_string(skin) + " has " + std::to_string(s_.skins[size_t(skin)].joints.size()));
      if (gpu && (def->targets || skin >= 0))
        d_.warn(what + ": skins and morph targets of an EXT_mesh_gpu_instancing node are not applied (rest shape)");
      if (!gpu && (def->targets || (skin >= 0 && def->joints))) {
        // A private copy of the mesh, deformed for this node (deform.h).
        Deformer d;
        d.node = index;
        d.mesh = int(s_.meshes.size());
        d.skin = skin >= 0 && def->joints ? skin : -1;
        d.rest = def->rest;
        d.targets = def->targets;
        d.gltf_mesh = mesh_index;
        d.own_weights = own;
        Mesh copy = s_.meshes[size_t(mesh)];
        s_.meshes.push_back(std::move(copy));
        place(d.mesh, index, world, Mat4{});
        d.instance = int(s_.instances.size()) - 1;
        s_.deformers.push_back(std::move(d));
        deformed_.push_back(mesh);
        gpu = nullptr;
      } else if (gpu) {
        instanced(*gpu, mesh, index, world, what);
      } else {
        place(mesh, index, world, Mat4{});
      }
    } else if (mesh >= 0 && gpu) {
      instanced(*gpu, mesh, index, world, what);
    } else if (mesh >= 0) {
      if (skin >= 0) d_.warn(what + ": skin ignored (its mesh has no JOINTS_0 / WEIGHTS_0)");
      place(mesh, index, world, Mat4{});
    }
    // A shadow catcher node (docs/compositing.md): its mesh's materials catch.
    const Json* extras = member(n, "extras");
    if (mesh >= 0 && extras && extras->is_object() && boolean(d_, *extras, "prism:shadow_catcher", false, what + " extras"))
      for (const MeshPrimitive& p : s_.meshes[size_t(mesh)].primitives)
        if (p.material >= 0 && size_t(p.material) < s_.materials.size()) s_.materials[size_t(p.material)].shadow_catcher = true;
  }
  const int camera = index_into(d_, n, "camera", "cameras", what);
  if (camera >= 0 && !placed_[size_t(camera)]) {
    placed_[size_t(camera)] = true;
    cameras_[size_t(camera)].placed = true;
    cameras_[size_t(camera)].to_world = world;
    cameras_[size_t(camera)].node = index;
  }
  if (const Json* kl = ext ? member(*ext, "KHR_lights_punctual") : nullptr) {
    const int64_t li = integer(d_, *kl, "light", -1, what + " KHR_lights_punctual");
    if (li < 0 || size_t(li) >= lights_.size())
      d_.fail(what + ": KHR_lights_punctual light " + std::to_string(li) + " does not exist");
    const bool known = std::find(unknown_lights_.begin(), unknown_lights_.end(), size_t(li)) == unknown_lights_.end();
    if (known) {
      PunctualLight L = lights_[size_t(li)];
      L.node = index;
      L.source = int(li);
      L.position = world.point({0, 0, 0});
      L.direction = normalize(world.vector({0, 0, -1}));
      if (!finite(L.position) || !finite(L.direction)) d_.fail("light " + std::to_string(li) + ": not finite");
      s_.lights.push_back(L);
    }
  }
  for (int c : s_.nodes[size_t(index)].children) visit(c, world, depth + 1);
}

void NodeWalker::finish() {
  // A mesh every placement of which was deformed from a copy holds only
  // the rest shape, which the deformers keep: free its vertices.
  for (int m : deformed_) {
    bool used = false;
    for (const Instance& inst : s_.instances) used |= inst.mesh == m;
    if (!used) s_.meshes[size_t(m)].primitives.clear();
  }
  for (size_t i = 0; i < cameras_.size(); ++i) {
    // Keep indices stable: an unplaced camera sits at the origin.
    if (!placed_[i]) d_.warn("camera " + std::to_string(i) + " is not placed by any node of the scene; it sits at the origin");
    s_.cameras.push_back(cameras_[i]);
  }
}

}  // namespace

void read_nodes(Document& doc, MeshReader& meshes, int scene_index, Scene& scene) {
  NodeWalker w(doc, meshes, scene);
  w.cameras();
  w.lights();
  w.check_graph();
  const Json& scenes = doc.array("scenes");
  const int64_t dflt = integer(doc, doc.json, "scene", -1, "the root");
  if (scenes.empty()) {
    if (scene_index > 0) doc.fail("has no scenes, so --scene " + std::to_string(scene_index) + " does not exist");
    // No scene: the spec allows it; render every root node.
    const Json& nodes = doc.array("nodes");
    std::vector<bool> child(nodes.size(), false);
    for (const Json& n : nodes)
      if (const Json* c = member(n, "children"))
        for (const Json& k : *c) child[k.get<size_t>()] = true;
    for (size_t i = 0; i < nodes.size(); ++i)
      if (!child[i]) scene.roots.push_back(int(i)), w.visit(int(i), Mat4{}, 0);
  } else {
    const int64_t s = scene_index >= 0 ? scene_index : std::max<int64_t>(0, dflt);
    if (uint64_t(s) >= scenes.size())
      doc.fail("scene " + std::to_string(s) + " does not exist (the file has " + std::to_string(scenes.size()) + ")");
    const std::string what = "scene " + std::to_string(s);
    const Json& sc = doc.element("scenes", s, what);
    if (const Json* roots = array_member(doc, sc, "nodes", what))
      for (const Json& r : *roots) {
        if (!r.is_number_unsigned() || r.get<uint64_t>() >= doc.array("nodes").size())
          doc.fail(what + ": node " + printable(r.dump(), 20) + " does not exist");
        scene.roots.push_back(r.get<int>());
        w.visit(r.get<int>(), Mat4{}, 0);
      }
  }
  w.finish();
}

}  // namespace prism::render::gltf
