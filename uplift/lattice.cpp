#include "uplift/lattice.h"

#include <algorithm>

namespace prism {

std::vector<size_t> Lattice::neighbours(size_t idx) const {
  const auto c = coords(idx);
  std::vector<size_t> out;
  out.reserve(26);
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if (!di && !dj && !dk) continue;
        const int i = c[0] + di, j = c[1] + dj, k = c[2] + dk;
        if (i < 0 || j < 0 || k < 0 || i >= res || j >= res || k >= res) continue;
        out.push_back(index(i, j, k));
      }
  return out;
}

std::vector<size_t> Lattice::centre_points() const {
  const int lo = (res - 1) / 2, hi = res / 2;
  std::vector<size_t> out;
  for (int k = lo; k <= hi; ++k)
    for (int j = lo; j <= hi; ++j)
      for (int i = lo; i <= hi; ++i) out.push_back(index(i, j, k));
  return out;
}

Propagation propagate_from(const Lattice& lattice, const std::vector<size_t>& seeds) {
  Propagation p;
  p.layer_of.assign(lattice.size(), -1);
  std::vector<size_t> current;
  for (size_t s : seeds)
    if (p.layer_of[s] < 0) {
      p.layer_of[s] = 0;
      current.push_back(s);
    }
  std::sort(current.begin(), current.end());
  while (!current.empty()) {
    const int layer = static_cast<int>(p.layers.size());
    std::vector<size_t> next;
    for (size_t idx : current)
      for (size_t n : lattice.neighbours(idx))
        if (p.layer_of[n] < 0) {
          p.layer_of[n] = layer + 1;
          next.push_back(n);
        }
    std::sort(next.begin(), next.end());
    p.layers.push_back(std::move(current));
    current = std::move(next);
  }
  return p;
}

std::vector<size_t> Propagation::priors(const Lattice& lattice, size_t idx) const {
  std::vector<size_t> out;
  const int want = layer_of[idx] - 1;
  if (want < 0) return out;
  for (size_t n : lattice.neighbours(idx))
    if (layer_of[n] == want) out.push_back(n);
  return out;
}

}  // namespace prism
