#pragma once
// The in-process render job the animation tests (test_animation_pointer,
// test_skinning) run, set up in one place so they render alike.
#include <string>

#include "renderer/job/render_job.h"

namespace prism::test {

// width × height at spp samples per pixel, posed at frame_time seconds
// into the scene's animations, written to `output`; two threads (ctest
// runs two tests at a time), the test's uplifter (no cube to fit or
// read), and no PNG preview (nothing looks at it). Callers add what
// their case needs (animations, lighting mode, environment).
inline render::RenderJob animation_test_job(const std::string& scene, int width, int height, int spp,
                                            const Uplifter& up, double frame_time, const std::string& output) {
  render::RenderJob job;
  job.scene_path = scene;
  job.settings.width = width, job.settings.height = height;
  job.settings.spp = spp;
  job.settings.threads = 2;
  job.uplifter_override = &up;
  job.png = false;
  job.frame_time = frame_time;
  job.output = output;
  return job;
}

}  // namespace prism::test
