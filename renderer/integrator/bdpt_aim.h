#pragma once
// Where aimed light subpaths go (bdpt_lights.h, docs/bdpt.md "Aimed light
// subpaths"): the smooth transmissive surfaces of the scene (glass,
// liquids: transmission > 0, roughness <= 0.3) as a set of spheres, each
// the bounding sphere of a grid cell those surfaces occupy, and a
// direction density over them: a one-sample mixture, each sphere chosen
// with its weight, then a direction uniform in the cone it subtends (the
// whole sphere of directions from inside it).
//
// The coarse cells: a grid of at most kCells along the longest side of the
// surfaces' bounds. Without a ray tracer every occupied coarse cell has
// weight 1 (one shared group). With one, each group of light points (a
// punctual light; the triangles of one emissive mesh primitive) gets its
// own cells, weighted by the visibility the light really has: v, the
// share of test rays from the group's points into the cell's cone (only
// directions the light emits into) whose first hit is such a surface. A
// cell with v = 0 is dropped; one with v < kSplitBelow is split into its
// occupied octants (to kLevels below the coarse grid), each tested again,
// so that an occluder with a narrow opening (a slit in a black wall
// before a prism) leaves small cells whose cones pass through it. A
// leaf's weight is v × its volume as a fraction of a coarse cell: a
// scene without occluders keeps (about) the coarse cells' equal weights.
// The test rays are a fixed stratified set: the weights depend on the
// scene alone (deterministic for any thread count), and the density the
// mixture is sampled from is the one pdf() evaluates. At most kRayBudget
// test rays in all (a few seconds at worst on one core): past it cells
// are no longer split, and further groups get the shared one.
//
// The cells of a group form a tree (a child's sphere lies inside its
// parent's); pdf() skips a subtree whose sphere's cone does not contain
// the direction, so the cost stays near that of the coarse cells.
#include <algorithm>
#include <cmath>
#include <vector>

#include "renderer/scene/scene.h"

namespace prism::render {

// A uniform direction on the unit sphere (AimTargets' visibility rays and
// BdptLights' point lights share it).
inline Vec3f uniform_sphere(float u1, float u2) {
  const float z = 1.0f - 2.0f * u1, r = std::sqrt(std::max(0.0f, 1.0f - z * z)), phi = 2.0f * kPi * u2;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

class RayTracer;

class AimTargets {
 public:
  static constexpr int kCells = 4;            // coarse cells along the targets' longest side
  static constexpr int kLevels = 3;           // octant splits below a coarse cell
  static constexpr float kSplitBelow = 0.5f;  // split a cell whose visibility is below this
  static constexpr float kOccluded = 0.25f;   // ... and at least this share of its rays is blocked before it
  static constexpr int kRaysPerCell = 64;     // visibility test rays per cell and group (about)
  static constexpr int kMaxGroups = 64;       // beyond: one shared group without visibility
  static constexpr long kRayBudget = 4000000; // test rays in all: then no more splits, then the shared group

  static bool is_target(const Material& m) {
    return m.transmission > 0 && !(m.roughness > 0.3f) && !m.is_emissive();
  }
  // A surface that scatters nothing (black, no specular layer, no
  // transmission or other lobes): light subpaths end there.
  static bool absorbs(const Material& m);
  // The material a test ray from an emitter point p (ng: its triangle's
  // normal, 0 for a punctual light) in direction w hits first, and the
  // distance t (null: nothing).
  static const Material* first_hit(const Scene& scene, const RayTracer& tracer, const Vec3f& p, const Vec3f& ng,
                                   const Vec3f& w, float& t);
  // The targets' cells (false: the scene has none).
  bool build(const Scene& scene);
  bool empty() const { return coarse_.empty(); }

  // A point a light emits from: ng (0 for punctual lights) is the
  // triangle's geometric normal, one_sided: it emits on ng's side only;
  // cos_outer > -1: only inside the cone about axis (spot lights).
  struct Origin {
    Vec3f p, ng;
    bool one_sided = false;
    Vec3f axis;
    float cos_outer = -2;
    bool emits(const Vec3f& w) const;
  };
  // The group every light uses without visibility (the coarse cells, weight 1 each).
  int shared_group();
  bool is_shared(int group) const { return group >= 0 && group == shared_; }
  // A group for these points, weighted by their visibility through tracer
  // (the shared group when the group budget is spent). Returns its index.
  int add_group(const Scene& scene, const RayTracer& tracer, const std::vector<Origin>& points);

  // The mixture's solid-angle density at p along unit w.
  float pdf(int group, const Vec3f& p, const Vec3f& w) const;
  // A direction from p: leaf by u0 (its weight), the cone by (u1, u2).
  bool sample(int group, const Vec3f& p, float u0, float u1, float u2, Vec3f& w) const;
  // The leaves of a group and their normalised weights (the shares' quadrature).
  struct Leaf {
    Vec3f c;
    float r;
    float weight;  // normalised: the leaves' weights sum to 1
  };
  const std::vector<Leaf>& leaves(int group) const { return groups_[size_t(group)].leaves; }
  size_t group_count() const { return groups_.size(); }
  // A direction uniform in the cone the sphere (c, r) subtends from p.
  static bool cone_direction(const Vec3f& c, float r, const Vec3f& p, float u1, float u2, Vec3f& w);

 private:
  struct Node {
    Vec3f c;
    float r = 0;
    int first = -1, count = 0;  // children in nodes (count 0: a leaf)
    float weight = 0;           // leaves: normalised
  };
  struct Group {
    std::vector<Node> nodes;
    std::vector<int> roots;
    std::vector<Leaf> leaves;
    std::vector<float> cdf;  // over leaves, inclusive, last = 1
  };
  // Occupancy per level (0: coarse), cells x + n.x (y + n.y z).
  struct Level {
    int nx = 0, ny = 0, nz = 0;
    float cell = 0;
    std::vector<char> occupied;
    bool at(int x, int y, int z) const { return occupied[size_t((z * ny + y) * nx + x)] != 0; }
  };
  Bounds3f bounds_;
  std::vector<Level> levels_;
  struct Coarse {
    int x, y, z;
  };
  std::vector<Coarse> coarse_;
  std::vector<Group> groups_;
  int shared_ = -1;
  long rays_ = 0;  // test rays traced so far
  void finish(Group& g) const;
  Vec3f centre(int level, int x, int y, int z) const;
  float radius(int level) const { return 0.5f * 1.7320508f * levels_[size_t(level)].cell; }
};

}  // namespace prism::render
