#pragma once
// Light tracing's splats (bidirectional path tracing, t = 1): contributions
// a sample of one pixel adds to another pixel. Each thread adds them,
// rounded to the film's 128-bit fixed point one by one (sample_sums.h),
// into a buffer of its own; between passes the buffers are added into the
// film's running sums and cleared. Integer addition commutes, so the sums
// are the same for any thread count, pass size or split of the sample
// range, and a partial render's sums (partial_exr.h) carry its splats.
#include <memory>
#include <vector>

#include "renderer/film/sample_sums.h"

namespace prism::render {

class SplatBuffer {
 public:
  // films: compare's channels × illuminants (one splat film each).
  SplatBuffer(int width, int height, int films = 1) : width_(width), height_(height), films_(films) {}
  // Continuous pixel coordinates (0,0 the top-left corner); outside: ignored.
  void add(float px, float py, const double xyz[3], int film = 0) {
    const int x = int(px), y = int(py);
    if (!(px >= 0) || !(py >= 0) || x >= width_ || y >= height_) return;
    if (xyz_.empty()) xyz_.assign(size_t(width_) * size_t(height_) * size_t(films_) * 3, 0);
    SampleSum* s = &xyz_[((size_t(y) * size_t(width_) + size_t(x)) * size_t(films_) + size_t(film)) * 3];
    for (int c = 0; c < 3; ++c) s[c] += to_fixed(xyz[c]);
  }
  bool empty() const { return xyz_.empty(); }
  // Pixel-major, then film, then XYZ (the render loop's running sums' layout).
  std::vector<SampleSum>& sums() { return xyz_; }

 private:
  int width_, height_, films_;
  std::vector<SampleSum> xyz_;  // allocated at the first splat
};

class SplatFilm {
 public:
  SplatFilm(int width, int height, int films = 1);
  ~SplatFilm();
  // The calling thread's buffer.
  SplatBuffer& local();
  // Adds every buffer into `sum` (pixel-major, the films of XYZ per pixel,
  // splat film i into film i) and clears them.
  void flush_into(std::vector<SampleSum>& sum);

 private:
  struct Threads;
  std::unique_ptr<Threads> threads_;
};

}  // namespace prism::render
