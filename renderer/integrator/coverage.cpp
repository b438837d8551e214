#include "renderer/integrator/coverage.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "renderer/scene/camera.h"
#include "renderer/scene/ray_tracer.h"

namespace prism::render {

std::vector<unsigned char> camera_coverage(const RayTracer& tracer, const Camera& camera, int width, int height) {
  std::vector<unsigned char> mask(size_t(width) * size_t(height), 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, height, 4), [&](const tbb::blocked_range<int>& r) {
    for (int y = r.begin(); y != r.end(); ++y)
      for (int x = 0; x < width; ++x) {
        Hit hit;
        mask[size_t(y) * size_t(width) + size_t(x)] = tracer.intersect(camera.generate(float(x) + 0.5f, float(y) + 0.5f), hit);
      }
  });
  return mask;
}

}  // namespace prism::render
