#pragma once
// Settings a scene records for itself (issue 29; docs/scene-settings.md):
// the glTF asset's or scene's extras `"prism:render": {"max_depth": 16,
// ...}` stand in for the command-line options the scene needs (a deep
// glass of liquid, a dim environment, a fixed exposure), so a plain
// `prism render SCENE -o OUT.exr` renders it as intended. An option given
// on the command line wins over the scene's value; the scene's wins over
// the default. One table (scene_settings.cpp) lists every key.
#include <string>

#include "renderer/job/render_job.h"

namespace prism::render {

// Applies the scene's settings to `job` for every key whose option is not
// in job.given. Unknown keys are warnings (scene.warnings); a value of the
// wrong type or range is a prism::Error naming the file. Returns what was
// applied, "max_depth=16, env_strength=0.03" ("" : nothing).
std::string apply_scene_settings(RenderJob& job, Scene& scene);

// The keys of the table, "max_depth, spp, ..." (for messages and docs).
std::string scene_setting_keys();

}  // namespace prism::render
