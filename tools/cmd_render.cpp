// prism render SCENE -o OUT.exr [options]
// Spectral path tracing of a glTF scene: RGB materials are uplifted at every
// hit, emitters get the chosen illuminant's spectrum, the film integrates
// the CIE observer. Writes OpenEXR plus a PNG preview beside it.
#include <CLI/CLI.hpp>
#include <stb_image.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "common/error.h"
#include "renderer/film/animated_webp.h"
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
    // The frames' PNGs into an animated WebP as they are written.
    std::unique_ptr<render::AnimatedWebp> anim;
    auto add_frame = [&](const std::string& exr) {
      if (request.animated_webp.empty()) return;
      const std::string png = std::filesystem::path(exr).replace_extension(".png").string();
      int w = 0, h = 0, n = 0;
      unsigned char* px = stbi_load(png.c_str(), &w, &h, &n, 4);
      if (!px) throw Error(png + ": cannot read the frame back for --animated-webp");
      std::vector<unsigned char> rgba(px, px + size_t(w) * size_t(h) * 4);
      stbi_image_free(px);
      if (!anim) anim = std::make_unique<render::AnimatedWebp>(request.animated_webp, w, h, request.fps);
      anim->add(rgba);
    };
    const int a = request.first_frame;
    render::run_render_sequence(request.job, request.frames, [&](size_t i, const render::RenderOutcome& out) {
      std::fprintf(stderr, "prism: frame %d: %s\n", a + int(i), out.summary.c_str());
      add_frame(request.frames[i].output);
    });
    if (anim) anim->finish();
  });
}

}  // namespace prism::cli
