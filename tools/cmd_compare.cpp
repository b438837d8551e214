// prism compare SCENE --illuminant D65,FL11,HP2 --channels truth,moment,sigmoid[,CUBE...] -o DIR
// Side-by-side renders of uplift channels under several illuminants, with
// CIEDE2000 maps against a reference channel and a table (paper Fig. 1, 6).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "common/error.h"
#include "renderer/job/compare_job.h"
#include "tools/commands.h"

namespace prism::cli {

void add_compare_command(CLI::App& app) {
  auto opt = std::make_shared<render::CompareOptions>();
  auto res = std::make_shared<std::string>("320x240");
  auto no_env = std::make_shared<bool>(false), no_white_balance = std::make_shared<bool>(false);
  render::RenderJob& base = opt->base;
  base.settings.spp = 64;
  base.settings.max_depth = 5;
  CLI::App* sub = app.add_subcommand(
      "compare", "Render channels (truth / moment / sigmoid / cube files) under several illuminants in one pass, "
                 "with ΔE00 maps, a contact sheet and a table");
  sub->add_option("scene", base.scene_path, "glTF scene")->required();
  sub->add_option("-o,--output", opt->output, "output folder (sheet.png, table.csv, table.json, EXRs)")->required();
  sub->add_option("--illuminant,-i", opt->illuminants, "comma-separated illuminants (rows)")->capture_default_str();
  sub->add_option("--channels", opt->channels,
                  "comma-separated: truth, moment, sigmoid, or cube files / builtin names (columns)")
      ->capture_default_str();
  sub->add_option("--truth", opt->truth_scene,
                  "render the truth channel from this scene (same geometry and camera, measured materials)");
  sub->add_option("--reference", opt->reference, "channel the ΔE maps compare against (default: truth, else the first)");
  sub->add_option("--max-de", opt->max_de, "ΔE00 at the top of the colour scale")->check(CLI::Range(0.01, 100.0))
      ->capture_default_str();
  sub->add_option("--spp", base.settings.spp, "samples per pixel")->check(CLI::Range(1, 1 << 20))->capture_default_str();
  sub->add_option("--res", *res, "resolution WxH of each image")->capture_default_str();
  sub->add_option("--max-depth", base.settings.max_depth, "maximum bounces")->check(CLI::Range(0, 1000))->capture_default_str();
  sub->add_option("--seed", base.settings.seed, "random seed")->capture_default_str();
  sub->add_option("--camera", base.camera, "glTF camera index");
  CLI::Option* env_opt = sub->add_option("--env-strength", base.env_strength,
                                         "luminance of the uniform environment (on by default only without lamps), "
                                         "or the multiplier of --env-map")
                              ->capture_default_str();
  sub->add_flag("--no-env", *no_env, "no environment light");
  sub->add_option("--env-map", base.env_map, "equirectangular environment map (.exr or .hdr), as for render");
  sub->add_option("--env-rotate", base.env_rotate, "rotation of the environment map about the up axis in degrees");
  sub->add_flag("--env-hidden", base.env_hidden, "the environment lights the scene but camera rays see black");
  sub->add_option("--light-sampler", base.light_sampler, "many-light selection: bvh | power")->capture_default_str();
  sub->add_option("--space", base.space, "RGB space of the scene: srgb | wrgb")
      ->check(CLI::IsMember({"srgb", "wrgb"}))->capture_default_str();
  sub->add_option("--exposure", opt->exposure, "exposure of the sheet's images in stops")->capture_default_str();
  sub->add_flag("--no-white-balance", *no_white_balance, "show the images without per-illuminant white balance");
  sub->add_option("--variant", base.variant, "KHR_materials_variants variant to apply, by name");
  sub->add_flag("--allow-outside-uris", base.allow_outside_uris, "let the scene reference files outside its folder");
  sub->add_option("--spectral", base.spectral,
                  "LO:HI:STEP (nm): also write each channel x illuminant's binned spectral radiance into its EXR "
                  "(S0.<nm>nm channels, OpenEXR spectral layout of Fichet et al. 2021)");
  sub->add_option("--max-film-memory", base.max_film_mb, "limit in MB for all spectral films together")
      ->capture_default_str();
  sub->add_flag("--html", opt->html,
                "also write DIR/index.html: one self-contained page with the grid, pixel readout, flip/swipe, "
                "sortable table and (for measured materials) spectra");
  sub->callback([opt, res, no_env, no_white_balance, env_opt] {
    int w = 0, h = 0;
    char x = 0;
    if (std::sscanf(res->c_str(), "%d%c%d", &w, &x, &h) != 3 || x != 'x' || w < 1 || h < 1 || w > 16384 || h > 16384)
      throw Error("--res: '" + *res + "' is not WxH (1..16384)");
    opt->base.settings.width = w, opt->base.settings.height = h;
    opt->base.environment = !*no_env;
    opt->base.force_environment = env_opt->count() > 0;
    opt->white_balance = !*no_white_balance;
    const render::CompareOutcome out = render::run_compare(*opt);
    std::fputs(out.table.c_str(), stdout);
    std::fputs(out.summary.c_str(), stdout);
  });
}

}  // namespace prism::cli
