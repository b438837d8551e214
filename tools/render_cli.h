#pragma once
// The options of `prism render`: their definitions on a CLI11 app and their
// conversion to a RenderJob, in one unit shared by the `prism` executable
// (cmd_render.cpp) and the Python module (python/render.cpp), so that both
// take the same options and refuse bad ones with the same one-line messages
// (docs/python.md, "prism.render").
#include <functional>
#include <string>
#include <vector>

#include "renderer/job/render_job.h"

namespace CLI {
class App;
}

namespace prism::cli {

// What the parsed options ask for: one image (job.output), or with
// --frames A:B the sequence of frames A..B-1 (each with its own output).
struct RenderRequest {
  render::RenderJob job;
  std::vector<render::FrameRequest> frames;  // --frames A:B or --turntable N
  int first_frame = 0;
  double fps = 24;
  std::string animated_webp;  // --animated-webp OUT.webp of the sequence's PNGs
};

// Defines every option of `prism render` on `sub` (-o required unless
// output_required is false). Call the returned function after parsing: it
// checks the options' syntax and returns the request (throws prism::Error).
std::function<RenderRequest()> add_render_options(CLI::App* sub, bool output_required = true);

}  // namespace prism::cli
