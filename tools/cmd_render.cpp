// prism render SCENE.gltf -o OUT.exr [options]
// Spectral path tracing of a glTF scene: RGB materials are uplifted at every
// hit, emitters get the chosen illuminant's spectrum, the film integrates
// the CIE observer. Writes OpenEXR plus a PNG preview beside it.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "common/progress.h"
#include "renderer/job/render_job.h"
#include "tools/commands.h"
#include "tools/shared_options.h"
#include "common/error.h"

namespace prism::cli {

void add_render_command(CLI::App& app) {
  auto job = std::make_shared<render::RenderJob>();
  auto no_png = std::make_shared<bool>(false);
  auto look_from = std::make_shared<std::string>(), look_at = std::make_shared<std::string>(),
       up = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand("render", "Spectral path tracing of a glTF 2.0 scene (OpenEXR + PNG preview)");
  sub->add_option("scene", job->scene_path, "glTF 2.0 scene (.gltf or .glb)")->required();
  sub->add_option("-o,--output", job->output,
                  "output OpenEXR file (a .png preview is written beside it), or OUT.png: the preview alone")
      ->required();
  const auto shared = add_shared_render_options(sub, *job);
  sub->add_option("--lighting-mode", job->lighting_mode,
                  "photometric | standard | unitless | raw: the glTF's lamp units (photometric: as glTF defines "
                  "them; the others: Blender exporter's Lighting Mode, to keep Cycles' lamp/world balance)")
      ->capture_default_str();
  sub->add_option("--look-from", *look_from, "a look-at camera at X,Y,Z (world space) instead of the scene's cameras");
  sub->add_option("--look-at", *look_at, "the point X,Y,Z the --look-from camera looks at (default: the scene's centre)");
  sub->add_option("--up", *up, "the up direction X,Y,Z of the --look-from camera (default 0,1,0)");
  sub->add_option("--scene", job->scene, "glTF scene index (default: the file's default scene)");
  sub->add_option("--illuminant,-i", job->illuminant, "spectrum of every emitter: CIE name (D65, A, FL11, ...) or CSV")
      ->capture_default_str();
  sub->add_option("--checkpoint", job->checkpoint, "rewrite the EXR and PNG every SECONDS while rendering");
  sub->add_option("--uplift", job->uplift, "moment | sigmoid (built-in cubes)")->capture_default_str();
  sub->add_option("--cube", job->cube, "uplifting cube file or builtin-* name (overrides --uplift)");
  sub->add_option("--interp", job->interp, "coeff | spectral: interpolation inside sigmoid cube voxels")
      ->capture_default_str();
  sub->add_flag("--half", job->half, "16-bit half float EXR instead of 32-bit float");
  sub->add_flag("--xyz", job->xyz, "write CIE XYZ instead of RGB to the EXR");
  sub->add_flag("--white-balance", job->white_balance,
                "Bradford-adapt the illuminant's white to the output white");
  sub->add_flag("--exposure-fixed", job->exposure_fixed,
                "no auto-exposure of the PNG preview: linear x 2^exposure");
  sub->add_flag("--no-png", *no_png, "do not write the PNG preview");
  sub->add_option("--aov", job->aov,
                  "extra EXR layers, comma-separated: albedo, normal, depth, position, uv, material, instance");
  auto samples = std::make_shared<std::string>(), frames = std::make_shared<std::string>();
  auto frame = std::make_shared<int>(-1);
  auto fps = std::make_shared<double>(24.0);
  sub->add_option("--samples", *samples,
                  "A:B: render only samples [A, B) of --spp into a partial EXR for `prism merge` (exact: the merge "
                  "equals the whole render bit for bit)");
  sub->add_option("--frame-time", job->frame_time, "pose the scene's animation at SECONDS");
  sub->add_option("--frame", *frame, "pose the animation at frame N / --fps");
  sub->add_option("--fps", *fps, "frames per second for --frame / --frames")->capture_default_str();
  sub->add_option("--frames", *frames, "A:B: render frames A..B-1 to OUT.####.exr (and .png)");
  sub->add_option("--animation", job->animation, "the animation to play, by name or index (default: the first)");
  sub->callback([sub, job, shared, no_png, look_from, look_at, up, samples, frames, frame, fps] {
    apply_shared_render_options(*shared, *job);
    if (sub->get_option("--exposure-fixed")->count()) job->given.insert("exposure_fixed");
    auto vec3 = [](const std::string& opt, const std::string& text) {
      float v[3];
      char tail = 0;
      if (std::sscanf(text.c_str(), "%f,%f,%f%c", &v[0], &v[1], &v[2], &tail) != 3)
        throw Error(opt + ": '" + text + "' is not X,Y,Z (e.g. 0,0,3.2)");
      return render::Vec3f{v[0], v[1], v[2]};
    };
    if (!look_from->empty()) job->look_from = vec3("--look-from", *look_from), job->look_from_set = true;
    if (!look_at->empty()) job->look_at = vec3("--look-at", *look_at), job->look_at_set = true;
    if (!up->empty()) job->up = vec3("--up", *up);
    char tail = 0;
    job->png = !*no_png;
    job->settings.progress = ProgressBar::stderr_is_terminal();
    // A time limit without --spp: as many samples as the budget allows.
    if (job->time_limit > 0 && !job->given.count("spp")) job->settings.spp = 1 << 20;
    job->handle_signals = true;
    if (!samples->empty()) {
      if (std::sscanf(samples->c_str(), "%d:%d%c", &job->sample_begin, &job->sample_end, &tail) != 2)
        throw Error("--samples: '" + *samples + "' is not A:B (e.g. 0:64)");
      if (job->sample_end <= 0) throw Error("--samples: '" + *samples + "' is an empty range");
    }
    if (!(*fps > 0) || !std::isfinite(*fps)) throw Error("--fps: must be positive");
    if (*frame >= 0) {
      if (!std::isnan(job->frame_time)) throw Error("--frame and --frame-time exclude each other");
      job->frame_time = *frame / *fps;
    }
    if (frames->empty()) {
      const render::RenderOutcome out = render::run_render_job(*job);
      std::fprintf(stderr, "prism: %s\n", out.summary.c_str());
      return;
    }
    // A sequence: OUT.exr becomes OUT.0000.exr, OUT.0001.exr, ...
    int a = 0, b = 0;
    if (std::sscanf(frames->c_str(), "%d:%d%c", &a, &b, &tail) != 2 || a < 0 || b <= a)
      throw Error("--frames: '" + *frames + "' is not A:B with 0 <= A < B");
    if (b - a > 1000000) throw Error("--frames: " + *frames + " is more than a million frames");
    if (*frame >= 0 || !std::isnan(job->frame_time)) throw Error("--frames excludes --frame and --frame-time");
    // One load for the whole sequence: each frame re-poses the scene.
    const std::filesystem::path out_path(job->output);
    std::vector<render::FrameRequest> sequence;
    for (int f = a; f < b; ++f) {
      char num[16];
      std::snprintf(num, sizeof num, ".%04d", f);
      sequence.push_back({f / *fps, (out_path.parent_path() / (out_path.stem().string() + num + out_path.extension().string())).string()});
    }
    render::run_render_sequence(*job, sequence, [a](size_t i, const render::RenderOutcome& out) {
      std::fprintf(stderr, "prism: frame %d: %s\n", a + int(i), out.summary.c_str());
    });
  });
}

}  // namespace prism::cli
