#include "renderer/film/splat_film.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <cstdint>

namespace prism::render {

SplatBuffer::SplatBuffer(int width, int height, int films, const double* xyz_to_rgb)
    : width_(width), height_(height), films_(films), squares_(xyz_to_rgb != nullptr) {
  if (squares_) std::copy(xyz_to_rgb, xyz_to_rgb + 9, m_);
}

void SplatBuffer::allocate() {
  const size_t pixels = size_t(width_) * size_t(height_);
  xyz_.assign(pixels * size_t(films_) * 3, 0);
  if (squares_) sq_.assign(pixels * size_t(films_) * 3, 0);
}

void SplatBuffer::close_subpath() {
  // A subpath splats at most once per light vertex (≤ max depth + 1):
  // group by pixel and film in place, in the order the splats came (the
  // same doubles for any thread).
  for (size_t i = 0; i < open_.size(); ++i) {
    if (open_[i].slot == SIZE_MAX) continue;
    double x[3] = {open_[i].xyz[0], open_[i].xyz[1], open_[i].xyz[2]};
    for (size_t j = i + 1; j < open_.size(); ++j)
      if (open_[j].slot == open_[i].slot) {
        for (int c = 0; c < 3; ++c) x[c] += open_[j].xyz[c];
        open_[j].slot = SIZE_MAX;
      }
    SampleSum* q = &sq_[open_[i].slot * 3];
    for (int r = 0; r < 3; ++r) {
      const double v = m_[r * 3] * x[0] + m_[r * 3 + 1] * x[1] + m_[r * 3 + 2] * x[2];
      q[r] += to_fixed(v * v);
    }
  }
  open_.clear();
}

struct SplatFilm::Threads {
  int width, height, films;
  bool squares;
  double m[9] = {};
  tbb::enumerable_thread_specific<SplatBuffer> buffers;
  Threads(int w, int h, int n, const double* xyz_to_rgb)
      : width(w), height(h), films(n), squares(xyz_to_rgb != nullptr),
        buffers([this] { return SplatBuffer(width, height, films, squares ? m : nullptr); }) {
    if (squares) std::copy(xyz_to_rgb, xyz_to_rgb + 9, m);
  }
};

SplatFilm::SplatFilm(int width, int height, int films, const double* xyz_to_rgb)
    : threads_(std::make_unique<Threads>(width, height, films, xyz_to_rgb)) {}
SplatFilm::~SplatFilm() = default;

SplatBuffer& SplatFilm::local() { return threads_->buffers.local(); }

void SplatFilm::flush_into(std::vector<SampleSum>& sum, std::vector<SampleSum>* squares) {
  // The same layout as the sums: one add per integer.
  const size_t pixels = size_t(threads_->width) * size_t(threads_->height);
  for (SplatBuffer& b : threads_->buffers) {
    if (b.empty()) continue;
    std::vector<SampleSum>& s = b.sums();
    for (size_t i = 0; i < s.size(); ++i) {
      sum[i] += s[i];
      s[i] = 0;
    }
    if (squares && threads_->squares) {
      std::vector<SampleSum>& q = b.squares();
      for (size_t i = 0; i < pixels * size_t(threads_->films) * 3; ++i) (*squares)[i] += q[i], q[i] = 0;
    }
  }
}

}  // namespace prism::render
