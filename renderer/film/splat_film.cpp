#include "renderer/film/splat_film.h"

#include <tbb/enumerable_thread_specific.h>

namespace prism::render {

struct SplatFilm::Threads {
  int width, height;
  tbb::enumerable_thread_specific<SplatBuffer> buffers;
  Threads(int w, int h) : width(w), height(h), buffers([w, h] { return SplatBuffer(w, h); }) {}
};

SplatFilm::SplatFilm(int width, int height) : threads_(std::make_unique<Threads>(width, height)) {}
SplatFilm::~SplatFilm() = default;

SplatBuffer& SplatFilm::local() { return threads_->buffers.local(); }

void SplatFilm::flush_into(std::vector<SampleSum>& sum, int films) {
  const size_t pixels = size_t(threads_->width) * size_t(threads_->height);
  for (SplatBuffer& b : threads_->buffers) {
    if (b.empty()) continue;
    std::vector<SampleSum>& s = b.sums();
    for (size_t p = 0; p < pixels; ++p)
      for (int c = 0; c < 3; ++c) {
        sum[p * size_t(films) * 3 + size_t(c)] += s[p * 3 + size_t(c)];
        s[p * 3 + size_t(c)] = 0;
      }
  }
}

}  // namespace prism::render
