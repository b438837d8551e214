#pragma once
// Which pixels show the scene's geometry (issue 29): one camera ray through
// each pixel's centre, traced with the RayTracer's filters (alpha cut-outs,
// single-sided back faces). The PNG preview's auto-exposure keys on these
// pixels (film/tonemap.h), so the background (a hidden or black
// environment, nothing at all) does not set the exposure of the product in
// front of it. A pure function of the scene and camera: the same mask for
// any thread count.
#include <vector>

namespace prism::render {

class Camera;
class RayTracer;

// width*height bytes, row-major, top row first: 1 where the ray hit.
std::vector<unsigned char> camera_coverage(const RayTracer& tracer, const Camera& camera, int width, int height);

}  // namespace prism::render
