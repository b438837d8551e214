// Issue 33 §7: transmission without KHR_materials_volume on closed meshes
// (renderer/scene/closed_transmission.h) and the lamp units of Blender's
// exports (renderer/job/blender_export.h).
#include <doctest/doctest.h>

#include "renderer/gltf/loader.h"
#include "renderer/job/blender_export.h"
#include "renderer/scene/closed_transmission.h"
#include "renderer/scene/mesh_topology.h"

using namespace prism::render;

namespace {

// A unit cube (closed: 12 triangles) or its top face alone (open).
MeshPrimitive box(bool closed, int material) {
  MeshPrimitive p;
  for (int i = 0; i < 8; ++i) p.positions.push_back({float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1)});
  const uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int f = closed ? 0 : 1; f < (closed ? 6 : 2); ++f)
    for (uint32_t k : {faces[f][0], faces[f][1], faces[f][2], faces[f][0], faces[f][2], faces[f][3]}) p.indices.push_back(k);
  p.material = material;
  return p;
}

Scene glass_scene() {
  Scene s;
  Material glass;
  glass.name = "glass";
  glass.transmission = 1;  // no volume: thin walled
  Material paint;
  paint.name = "paint";
  Material thick = glass;
  thick.name = "thick";
  thick.thin_walled = false, thick.thickness = 1;  // KHR_materials_volume: already solid
  s.materials = {glass, paint, thick};
  for (auto [closed, mat] : {std::pair{true, 0}, std::pair{false, 0}, std::pair{true, 1}, std::pair{true, 2}}) {
    Mesh m;
    m.name = std::string(closed ? "closed" : "open") + std::to_string(mat);
    m.primitives.push_back(box(closed, mat));
    s.meshes.push_back(std::move(m));
  }
  return s;
}

}  // namespace

TEST_CASE("closed transmission: found on closed meshes only; solid makes them bound a volume, open uses stay thin") {
  Scene s = glass_scene();
  const std::vector<ThinOnClosed> found = thin_transmission_on_closed_meshes(s);
  REQUIRE(found.size() == 1);  // not the opaque paint, not the glass that already has a volume
  CHECK(found[0].material == 0);
  CHECK(found[0].meshes == std::vector<int>{0});
  CHECK(found[0].also_open);
  CHECK(describe(s, found) == "'glass' (material 0) on mesh 'closed0'");

  make_closed_transmission_solid(s, found);
  mark_open_volumes(s);
  REQUIRE(s.materials.size() == 4);  // a solid copy for the closed mesh; the open quad keeps the original
  CHECK(s.materials[3].name == "glass (solid)");
  CHECK(s.materials[3].bounds_volume());
  CHECK(!s.materials[0].bounds_volume());
  CHECK(s.meshes[0].primitives[0].material == 3);
  CHECK(s.meshes[1].primitives[0].material == 0);
  CHECK(!s.meshes[0].primitives[0].open_volume);

  // Used by closed meshes only: the material itself turns solid.
  Scene t = glass_scene();
  t.meshes.erase(t.meshes.begin() + 1);
  const auto only_closed = thin_transmission_on_closed_meshes(t);
  REQUIRE(only_closed.size() == 1);
  CHECK(!only_closed[0].also_open);
  make_closed_transmission_solid(t, only_closed);
  CHECK(t.materials.size() == 3);
  CHECK(t.materials[0].bounds_volume());
}

TEST_CASE("Blender's glass scene: named by the loader, solid on request") {
  const std::string path = std::string(PRISM_SOURCE_DIR) + "/scenes/materials/blender-glass/blender-glass.gltf";
  const Scene thin = load_gltf(path, {});
  CHECK(thin.info.thin_glass_on_closed.find("'clear glass' (material 1) on mesh 'Sphere'") != std::string::npos);
  CHECK(!thin.info.closed_transmission_solid);
  CHECK(closed_glass_note(thin.info).find("--closed-transmission solid renders it as Cycles does") != std::string::npos);
  for (const Material& m : thin.materials) CHECK(!m.bounds_volume());
  LoadOptions o;
  o.closed_transmission_solid = true;
  const Scene solid = load_gltf(path, o);
  int volumes = 0;
  for (const Material& m : solid.materials) volumes += m.bounds_volume();
  CHECK(volumes == 3);  // clear glass, rough glass, water
  CHECK(solid.materials.size() == thin.materials.size());
  CHECK(solid.info.closed_transmission_solid);
  // the volume version of the scene has nothing to report
  const Scene vol = load_gltf(std::string(PRISM_SOURCE_DIR) + "/scenes/materials/blender-glass/blender-glass-volume.gltf", {});
  CHECK(vol.info.thin_glass_on_closed.empty());
}

TEST_CASE("lighting mode auto: Blender's Standard for Blender's exports, photometric otherwise, explicit wins") {
  SceneInfo blender, other;
  blender.generator = "Khronos glTF Blender I/O v3.4.50";
  other.generator = "glTF-Transform v4.1.0";
  CHECK(written_by_blender(blender));
  CHECK(!written_by_blender(other));
  CHECK(resolve_lighting_mode("auto", blender) == "standard");
  CHECK(resolve_lighting_mode("auto", other) == "photometric");
  CHECK(resolve_lighting_mode("photometric", blender) == "photometric");
  CHECK(resolve_lighting_mode("Raw", other) == "raw");
  Scene s;
  s.info = blender;
  CHECK(lighting_mode_note("auto", s).empty());  // no lamps: nothing to say
  s.lights.emplace_back();
  CHECK(lighting_mode_note("auto", s).find("Standard") != std::string::npos);
  CHECK(lighting_mode_note("photometric", s).empty());
}
