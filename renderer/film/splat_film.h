#pragma once
// Light tracing's splats (bidirectional path tracing, t = 1): contributions
// a sample of one pixel adds to another pixel. Each thread adds them,
// rounded to the film's 128-bit fixed point one by one (sample_sums.h),
// into a buffer of its own; between passes the buffers are added into the
// film's running sums and cleared. Integer addition commutes, so the sums
// are the same for any thread count, pass size or split of the sample
// range, and a partial render's sums (partial_exr.h) carry its splats.
//
// Adaptive sampling (docs/adaptive-sampling.md, "Light tracing") also
// needs each pixel's Σ_i X_ij² over the light subpaths i, X_ij the sum of
// subpath i's splats into pixel j in linear sRGB: with squares on, add()
// also keeps the subpath's splats, and end_subpath() (after each sample)
// sums them per pixel and adds the squares, exact integers again.
//
// Compare's channels × illuminants (bdpt_lanes.h) splat into one film
// each: the buffer is pixel-major, then film, then XYZ, the running sums'
// layout, and the squares likewise (pixel, film, R², G², B²).
#include <memory>
#include <vector>

#include "renderer/film/sample_sums.h"

namespace prism::render {

class SplatBuffer {
 public:
  // films: compare's channels × illuminants (one splat film each).
  // xyz_to_rgb (row-major 3×3, copied): keep the squares (adaptive
  // sampling); null: not.
  SplatBuffer(int width, int height, int films = 1, const double* xyz_to_rgb = nullptr);
  // Continuous pixel coordinates (0,0 the top-left corner); outside: ignored.
  void add(float px, float py, const double xyz[3], int film = 0) {
    const int x = int(px), y = int(py);
    if (!(px >= 0) || !(py >= 0) || x >= width_ || y >= height_) return;
    if (xyz_.empty()) allocate();
    const size_t slot = (size_t(y) * size_t(width_) + size_t(x)) * size_t(films_) + size_t(film);
    SampleSum* s = &xyz_[slot * 3];
    for (int c = 0; c < 3; ++c) s[c] += to_fixed(xyz[c]);
    if (squares_) open_.push_back({slot, {xyz[0], xyz[1], xyz[2]}});
  }
  // Squares on: the current light subpath's splats, summed per pixel and
  // film, squared into squares().
  void end_subpath() {
    if (!open_.empty()) close_subpath();
  }
  bool empty() const { return xyz_.empty(); }
  // Pixel-major, then film, then XYZ (the render loop's running sums' layout).
  std::vector<SampleSum>& sums() { return xyz_; }
  std::vector<SampleSum>& squares() { return sq_; }  // per pixel and film R², G², B² (squares on)

 private:
  struct Open {
    size_t slot;  // pixel · films + film
    double xyz[3];
  };
  void allocate();
  void close_subpath();
  int width_, height_, films_;
  bool squares_ = false;
  double m_[9] = {};
  std::vector<SampleSum> xyz_;  // allocated at the first splat
  std::vector<SampleSum> sq_;   // squares on: likewise
  std::vector<Open> open_;      // the current subpath's splats
};

class SplatFilm {
 public:
  // films, xyz_to_rgb: as for SplatBuffer (squares for adaptive sampling), or null.
  SplatFilm(int width, int height, int films = 1, const double* xyz_to_rgb = nullptr);
  ~SplatFilm();
  // The calling thread's buffer.
  SplatBuffer& local();
  // Adds every buffer into `sum` (pixel-major, the films of XYZ per pixel,
  // splat film i into film i) and, with squares, into `squares` (the same
  // layout: R², G², B² per pixel and film), and clears them.
  void flush_into(std::vector<SampleSum>& sum, std::vector<SampleSum>* squares = nullptr);

 private:
  struct Threads;
  std::unique_ptr<Threads> threads_;
};

}  // namespace prism::render
