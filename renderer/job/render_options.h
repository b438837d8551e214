#pragma once
// What identifies an image (render_options.cpp): the canonical list of the
// options that change it and the hash of the files it was read from, which
// a partial render records and `prism merge` compares.
#include <string>

#include "renderer/job/render_job.h"

namespace prism::render {

// Every option of `job` that changes the image, as a canonical
// "key=value;..." string, and the job those options describe (for writing
// the merge).
std::string image_options(const RenderJob& job);
RenderJob job_from_image_options(const std::string& options);

// XXH64 (hex) over the bytes of every file the scene was loaded from.
std::string scene_hash(const Scene& scene);

}  // namespace prism::render
