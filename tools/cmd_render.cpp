// prism render SCENE.gltf -o OUT.exr [options]
// Spectral path tracing of a glTF scene: RGB materials are uplifted at every
// hit, emitters get the chosen illuminant's spectrum, the film integrates
// the CIE observer. Writes OpenEXR plus a PNG preview beside it.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "renderer/job/render_job.h"
#include "tools/commands.h"
#include "tools/render_cli.h"

namespace prism::cli {

void add_render_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("render", "Spectral path tracing of a glTF 2.0 scene (OpenEXR + PNG preview)");
  // The options and their conversion to a RenderJob: tools/render_cli.cpp.
  auto parsed = add_render_options(sub);
  sub->callback([parsed] {
    const RenderRequest request = parsed();
    if (request.frames.empty()) {
      const render::RenderOutcome out = render::run_render_job(request.job);
      std::fprintf(stderr, "prism: %s\n", out.summary.c_str());
      return;
    }
    const int a = request.first_frame;
    render::run_render_sequence(request.job, request.frames, [a](size_t i, const render::RenderOutcome& out) {
      std::fprintf(stderr, "prism: frame %d: %s\n", a + int(i), out.summary.c_str());
    });
  });
}

}  // namespace prism::cli
