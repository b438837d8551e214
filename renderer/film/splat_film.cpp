#include "renderer/film/splat_film.h"

#include <tbb/enumerable_thread_specific.h>

namespace prism::render {

struct SplatFilm::Threads {
  int width, height, films;
  tbb::enumerable_thread_specific<SplatBuffer> buffers;
  Threads(int w, int h, int n) : width(w), height(h), films(n), buffers([w, h, n] { return SplatBuffer(w, h, n); }) {}
};

SplatFilm::SplatFilm(int width, int height, int films)
    : threads_(std::make_unique<Threads>(width, height, films)) {}
SplatFilm::~SplatFilm() = default;

SplatBuffer& SplatFilm::local() { return threads_->buffers.local(); }

void SplatFilm::flush_into(std::vector<SampleSum>& sum) {
  // The same layout as the sums: one add per integer.
  for (SplatBuffer& b : threads_->buffers) {
    if (b.empty()) continue;
    std::vector<SampleSum>& s = b.sums();
    for (size_t i = 0; i < s.size(); ++i) {
      sum[i] += s[i];
      s[i] = 0;
    }
  }
}

}  // namespace prism::render
