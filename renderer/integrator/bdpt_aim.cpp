#include "renderer/integrator/bdpt_aim.h"

#include <algorithm>
#include <cmath>

#include "renderer/scene/ray_tracer.h"

namespace prism::render {

namespace {

constexpr int kMaxNodes = 4096;  // per group: no splits beyond

// The cone a sphere (c, r) subtends from p: cos of its half-angle (-1: p
// inside, the whole sphere of directions).
float cone_cos(const Vec3f& c, float r, const Vec3f& p, float& d2) {
  const Vec3f d = c - p;
  d2 = dot(d, d);
  const float r2 = r * r;
  return d2 <= r2 ? -1.0f : std::sqrt(std::max(0.0f, 1.0f - r2 / d2));
}

bool in_cone(const Vec3f& c, float r, const Vec3f& p, const Vec3f& w, float& density) {
  float d2 = 0;
  const float cm = cone_cos(c, r, p, d2);
  if (cm < 0) {
    density = 1.0f / (4.0f * kPi);
    return true;
  }
  if (dot(w, c - p) < cm * std::sqrt(d2)) return false;
  density = 1.0f / (2.0f * kPi * std::max(1e-7f, 1.0f - cm));
  return true;
}

bool cone_sample(const Vec3f& c, float r, const Vec3f& p, float u1, float u2, Vec3f& w) {
  float d2 = 0;
  const float cm = cone_cos(c, r, p, d2);
  if (cm < 0) {
    w = uniform_sphere(u1, u2);
    return true;
  }
  const float z = 1.0f - u1 * (1.0f - cm), s = std::sqrt(std::max(0.0f, 1.0f - z * z)), phi = 2.0f * kPi * u2;
  w = normalize(Frame::from_normal((c - p) / std::sqrt(d2)).to_world({s * std::cos(phi), s * std::sin(phi), z}));
  return finite(w);
}

}  // namespace

bool AimTargets::cone_direction(const Vec3f& c, float r, const Vec3f& p, float u1, float u2, Vec3f& w) {
  return cone_sample(c, r, p, u1, u2, w);
}

bool AimTargets::absorbs(const Material& m) {
  return !m.base_color_texture.valid() && std::max({m.base_color[0], m.base_color[1], m.base_color[2]}) <= 0 &&
         m.metallic <= 0 && m.specular <= 0 && !m.specular_texture.valid() && m.transmission <= 0 &&
         m.diffuse_transmission <= 0 && m.clearcoat <= 0 && m.sheen_color[0] <= 0 && m.sheen_color[1] <= 0 &&
         m.sheen_color[2] <= 0 && !m.is_emissive();
}

const Material* AimTargets::first_hit(const Scene& scene, const RayTracer& tracer, const Vec3f& p, const Vec3f& ng,
                                      const Vec3f& w, float& t) {
  Ray ray;
  ray.o = dot(ng, ng) > 0 ? offset_origin(p, ng, w) : p;
  ray.d = w;
  Hit hit;
  if (!tracer.intersect(ray, hit)) return nullptr;
  t = hit.t;
  const Mesh& mesh = scene.meshes[size_t(scene.instances[size_t(hit.instance)].mesh)];
  return &scene.material(mesh.primitives[size_t(hit.primitive)].material);
}

bool AimTargets::Origin::emits(const Vec3f& w) const {
  if (one_sided && !(dot(ng, w) > 0)) return false;
  return !(cos_outer > -1) || dot(axis, w) >= cos_outer;
}

bool AimTargets::build(const Scene& scene) {
  // The targets as points on a barycentric lattice of each triangle
  // (spacing at most half a finest cell), marking the finest grid; the
  // coarser levels are its OR.
  struct Tri3 {
    Vec3f a, b, c;
  };
  std::vector<Tri3> tris;
  Bounds3f bounds;
  for (size_t ii = 0; ii < scene.instances.size(); ++ii) {
    const Mesh& mesh = scene.meshes[size_t(scene.instances[ii].mesh)];
    for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const MeshPrimitive& prim = mesh.primitives[pi];
      if (!is_target(scene.material(prim.material))) continue;
      for (uint32_t t = 0; t < prim.triangle_count(); ++t) {
        Tri3 tr{surface_point(scene, int(ii), int(pi), t, 0, 0, false).p,
                surface_point(scene, int(ii), int(pi), t, 1, 0, false).p,
                surface_point(scene, int(ii), int(pi), t, 0, 1, false).p};
        if (!finite(tr.a) || !finite(tr.b) || !finite(tr.c)) continue;
        bounds.extend(tr.a), bounds.extend(tr.b), bounds.extend(tr.c);
        tris.push_back(tr);
      }
    }
  }
  if (bounds.empty()) return false;
  const Vec3f ext = bounds.diagonal();
  const float longest = std::max({ext.x, ext.y, ext.z});
  if (!(longest > 0) || !std::isfinite(longest)) return false;
  bounds_ = bounds;
  const float cell = longest / float(kCells);
  levels_.resize(kLevels + 1);
  for (int l = 0; l <= kLevels; ++l) {
    Level& L = levels_[size_t(l)];
    const int k = 1 << l;
    L.cell = cell / float(k);
    L.nx = std::clamp(int(std::ceil(ext.x / cell)), 1, kCells) * k;
    L.ny = std::clamp(int(std::ceil(ext.y / cell)), 1, kCells) * k;
    L.nz = std::clamp(int(std::ceil(ext.z / cell)), 1, kCells) * k;
    L.occupied.assign(size_t(L.nx) * size_t(L.ny) * size_t(L.nz), 0);
  }
  Level& fine = levels_.back();
  auto mark = [&](const Vec3f& q) {
    const Vec3f r = (q - bounds.lo) * (1.0f / fine.cell);
    const int x = std::clamp(int(r.x), 0, fine.nx - 1), y = std::clamp(int(r.y), 0, fine.ny - 1),
              z = std::clamp(int(r.z), 0, fine.nz - 1);
    fine.occupied[size_t((z * fine.ny + y) * fine.nx + x)] = 1;
  };
  for (const Tri3& tr : tris) {
    const float edge = std::max({length(tr.b - tr.a), length(tr.c - tr.a), length(tr.c - tr.b)});
    const int n = std::clamp(int(std::ceil(edge / (0.5f * fine.cell))), 1, 256);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const float u = float(i) / float(n), v = float(j) / float(n);
        mark(tr.a * (1 - u - v) + tr.b * u + tr.c * v);
      }
  }
  for (int l = kLevels - 1; l >= 0; --l) {
    Level& L = levels_[size_t(l)];
    const Level& F = levels_[size_t(l + 1)];
    for (int z = 0; z < F.nz; ++z)
      for (int y = 0; y < F.ny; ++y)
        for (int x = 0; x < F.nx; ++x)
          if (F.at(x, y, z)) L.occupied[size_t(((z / 2) * L.ny + y / 2) * L.nx + x / 2)] = 1;
  }
  const Level& C = levels_[0];
  for (int z = 0; z < C.nz; ++z)
    for (int y = 0; y < C.ny; ++y)
      for (int x = 0; x < C.nx; ++x)
        if (C.at(x, y, z)) coarse_.push_back({x, y, z});
  return !coarse_.empty();
}

Vec3f AimTargets::centre(int level, int x, int y, int z) const {
  return bounds_.lo + Vec3f{float(x) + 0.5f, float(y) + 0.5f, float(z) + 0.5f} * levels_[size_t(level)].cell;
}

void AimTargets::finish(Group& g) const {
  double total = 0;
  for (const Node& n : g.nodes)
    if (n.count == 0) total += double(n.weight);
  for (Node& n : g.nodes)
    if (n.count == 0) {
      n.weight = float(double(n.weight) / total);
      g.leaves.push_back({n.c, n.r, n.weight});
    }
  double acc = 0;
  for (const Leaf& l : g.leaves) g.cdf.push_back(float(acc += double(l.weight)));
  if (!g.cdf.empty()) g.cdf.back() = 1.0f;
}

int AimTargets::shared_group() {
  if (shared_ >= 0) return shared_;
  Group g;
  for (const Coarse& k : coarse_) {
    g.roots.push_back(int(g.nodes.size()));
    g.nodes.push_back({centre(0, k.x, k.y, k.z), radius(0), -1, 0, 1.0f});
  }
  finish(g);
  groups_.push_back(std::move(g));
  return shared_ = int(groups_.size() - 1);
}

int AimTargets::add_group(const Scene& scene, const RayTracer& tracer, const std::vector<Origin>& points) {
  if (points.empty() || int(groups_.size()) >= kMaxGroups || rays_ >= kRayBudget) return shared_group();
  const int per_point = std::max(1, kRaysPerCell / int(points.size()));
  const int K = std::max(1, int(std::lround(std::sqrt(double(per_point)))));
  // v of the cell (level, x, y, z): the share of emitted test rays whose
  // first hit is a target surface.
  struct Seen {
    float v = 0;         // the share of emitted test rays reaching a target
    bool occluded = false;  // at least kOccluded of them stopped before the cell
  };
  auto visibility = [&](int level, int x, int y, int z) {
    const Vec3f c = centre(level, x, y, z);
    const float r = radius(level);
    int emitted = 0, reached = 0, blocked = 0;
    for (const Origin& o : points)
      for (int a = 0; a < K; ++a)
        for (int b = 0; b < K; ++b) {
          Vec3f w;
          if (!cone_sample(c, r, o.p, (float(a) + 0.5f) / float(K), (float(b) + 0.5f) / float(K), w)) continue;
          if (!o.emits(w)) continue;
          ++emitted;
          ++rays_;
          float t = 0;
          const Material* m = first_hit(scene, tracer, o.p, o.ng, w, t);
          if (!m) continue;
          if (is_target(*m))
            ++reached;
          else if (t < length(c - o.p))
            ++blocked;
        }
      Seen seen;
    if (emitted) seen.v = float(reached) / float(emitted), seen.occluded = float(blocked) >= kOccluded * float(emitted);
    return seen;
  };
  Group g;
  // Splits a node (its cell at level, x, y, z with visibility v) into its
  // occupied octants with v > 0, contiguous in nodes, then each in turn.
  auto expand = [&](auto&& self, int node, int level, int x, int y, int z, Seen seen) -> void {
    const float volume = 1.0f / float(1 << (3 * level));
    g.nodes[size_t(node)].weight = seen.v * volume;
    if (!(seen.v < kSplitBelow) || !seen.occluded || level >= kLevels || int(g.nodes.size()) + 8 > kMaxNodes ||
        rays_ >= kRayBudget)
      return;
    struct Child {
      int x, y, z;
      Seen v;
    };
    Child kids[8];
    int n = 0;
    const Level& L = levels_[size_t(level + 1)];
    for (int dz = 0; dz < 2; ++dz)
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const int cx = 2 * x + dx, cy = 2 * y + dy, cz = 2 * z + dz;
          if (!L.at(cx, cy, cz)) continue;
          const Seen cv = visibility(level + 1, cx, cy, cz);
          if (cv.v > 0) kids[n++] = {cx, cy, cz, cv};
        }
    if (n == 0) return;  // stays a leaf
    const int first = int(g.nodes.size());
    for (int i = 0; i < n; ++i)
      g.nodes.push_back({centre(level + 1, kids[i].x, kids[i].y, kids[i].z), radius(level + 1), -1, 0, 0});
    g.nodes[size_t(node)].first = first;
    g.nodes[size_t(node)].count = n;
    g.nodes[size_t(node)].weight = 0;
    for (int i = 0; i < n; ++i) self(self, first + i, level + 1, kids[i].x, kids[i].y, kids[i].z, kids[i].v);
  };
  for (const Coarse& k : coarse_) {
    const Seen v = visibility(0, k.x, k.y, k.z);
    if (!(v.v > 0)) continue;
    const int node = int(g.nodes.size());
    g.roots.push_back(node);
    g.nodes.push_back({centre(0, k.x, k.y, k.z), radius(0), -1, 0, 0});
    expand(expand, node, 0, k.x, k.y, k.z, v);
  }
  if (g.roots.empty()) return -1;  // the light sees no target: it does not aim
  finish(g);
  groups_.push_back(std::move(g));
  return int(groups_.size() - 1);
}

float AimTargets::pdf(int group, const Vec3f& p, const Vec3f& w) const {
  const Group& g = groups_[size_t(group)];
  float sum = 0;
  int stack[64];
  for (int root : g.roots) {
    int top = 0;
    stack[top++] = root;
    while (top > 0) {
      const Node& n = g.nodes[size_t(stack[--top])];
      float density = 0;
      if (!in_cone(n.c, n.r, p, w, density)) continue;
      if (n.count == 0) {
        sum += n.weight * density;
        continue;
      }
      for (int i = 0; i < n.count && top < 64; ++i) stack[top++] = n.first + i;
    }
  }
  return sum;
}

bool AimTargets::sample(int group, const Vec3f& p, float u0, float u1, float u2, Vec3f& w) const {
  const Group& g = groups_[size_t(group)];
  if (g.leaves.empty()) return false;
  const size_t i = std::min(g.leaves.size() - 1, size_t(std::upper_bound(g.cdf.begin(), g.cdf.end(), u0) - g.cdf.begin()));
  return cone_sample(g.leaves[i].c, g.leaves[i].r, p, u1, u2, w);
}

}  // namespace prism::render
